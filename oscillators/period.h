#pragma once
/// Classifying an orbit: fixed point, period p, quasi-periodic, chaotic, diverged.
///
/// A recorded steady-state series (after the transient) has period p when
///   max_n |x_{n+p} - x_n| <= abs_tolerance + rel_tolerance * max_n |x_n|
/// over the whole window; the smallest such p in 1..max_period is reported (p = 1: fixed
/// point). For multi-device series the condition must hold for every device. A series that is
/// not periodic is chaotic when its largest Lyapunov exponent exceeds `chaos_threshold`,
/// quasi-periodic when the exponent is within +-chaos_threshold of 0, and kAperiodic otherwise
/// (exponent below -chaos_threshold: still converging, or a period > max_period) or when no
/// exponent is given. For ClassifySeries only the tolerances and max_period apply (periods up
/// to half the series length are tested).

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "oscillators/network.h"
#include "oscillators/status.h"

namespace shoal::osc {

/// Kind of long-term motion.
enum class OrbitKind { kFixedPoint, kPeriodic, kQuasiPeriodic, kChaotic, kAperiodic, kDiverged };
/// "fixed-point" / "periodic" / "quasi-periodic" / "chaotic" / "aperiodic" / "diverged".
std::string_view ToString(OrbitKind kind);

/// Named tolerances of the period detector.
struct PeriodOptions {
  int64_t transient = 2000;     ///< steps discarded before recording (>= 0)
  int64_t window = 256;         ///< recorded steps compared (>= 2 * max_period)
  int max_period = 64;          ///< largest period tested (>= 1); 64 = 2^6
  /// Absolute part of the tolerance: the map is iterated in double precision, a converged
  /// cycle repeats to ~1e-15; 1e-9 also accepts cycles still converging at rate 0.99/step
  /// after the default transient.
  double abs_tolerance = 1e-9;
  double rel_tolerance = 1e-9;  ///< relative part (times max |x| of the window)
  double chaos_threshold = 1e-3;  ///< |lambda| below this is "zero" (quasi-periodic)
  int64_t lyapunov_steps = 20000;  ///< steps of the exponent estimate (network classifier)
  /// Throws shoal::InputError naming the field.
  void Validate(std::string_view where = "period") const;
};

/// Result of a classification.
struct OrbitClass {
  OrbitKind kind = OrbitKind::kAperiodic;
  int period = 0;                  ///< p for kFixedPoint (1) / kPeriodic; 0 otherwise
  std::optional<double> lyapunov;  ///< largest exponent when it was computed
  RunOutcome outcome;              ///< kDiverged with the step for kDiverged
};

/// Smallest period of a single series (see file comment); 0 when none up to max_period.
int DetectPeriod(std::span<const double> series, const PeriodOptions& options);
/// Smallest common period of all columns of `series` (rows = time).
int DetectPeriod(const Eigen::MatrixXd& series, const PeriodOptions& options);

/// Classifies a recorded steady-state series; `lyapunov` separates chaotic from
/// quasi-periodic (without it non-periodic series are kAperiodic).
OrbitClass ClassifySeries(std::span<const double> series, const PeriodOptions& options,
                          std::optional<double> lyapunov = std::nullopt);

/// Runs the network from `initial` for options.transient steps, records options.window steps
/// and classifies them; for non-periodic motion also estimates the largest Lyapunov exponent
/// (lyapunov.h). Divergence during any part gives kDiverged with the step.
OrbitClass ClassifyNetworkOrbit(const NetworkModel& model, const NetworkState& initial,
                                const PeriodOptions& options);

}  // namespace shoal::osc
