#pragma once
/// Telling period-4 motion (an electrical mirror is present, Sec. II-C) from period-2 motion
/// (coupled oscillators only).
///
/// The detector measures on a steady-state series
///   d1 = mean |x_{n+1} - x_n|,  d2 = mean |x_{n+2} - x_n|,  d4 = mean |x_{n+4} - x_n|.
/// Period 2: d2 ~ 0 < d1. Period 4: d4 ~ 0 while d2 / d1 > `period4_threshold`.

#include <span>
#include <string_view>

namespace shoal::osc {

/// Verdict of the detector.
enum class MirrorVerdict {
  kPeriodTwo,   ///< coupled oscillators, no mirror
  kPeriodFour,  ///< period-4 motion: a mirror reflects the swarm's signal
  kOther,       ///< neither (fixed point, chaos, other period)
};
/// "period-2" / "period-4" / "other".
std::string_view ToString(MirrorVerdict verdict);

/// Options of the detector.
struct MirrorDetectorOptions {
  /// d_p / d1 below this counts as "repeats with period p": 1e-6 accepts converged cycles
  /// (relative repetition ~1e-12) and rejects the O(1e-2) splitting of a genuine period-4.
  double repeat_threshold = 1e-6;
  /// d2 / d1 above this counts as a genuine period-4 split (not a tiny perturbation).
  double period4_threshold = 1e-3;
  /// Throws shoal::InputError naming the field.
  void Validate(std::string_view where = "mirror_detector") const;
};

/// Result with the measured ratios.
struct MirrorDetection {
  MirrorVerdict verdict = MirrorVerdict::kOther;
  double d2_over_d1 = 0.0;  ///< 0 for period 2
  double d4_over_d1 = 0.0;  ///< 0 for period 2 and 4
};

/// Classifies a steady-state series (>= 8 samples; throws shoal::InputError otherwise).
MirrorDetection DetectMirror(std::span<const double> series,
                             const MirrorDetectorOptions& options = {});

}  // namespace shoal::osc
