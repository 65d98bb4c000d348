#pragma once
/// Online tracking of a period-two series: the two phase means of the last ~horizon ticks and
/// whether the motion is period two, from one sample per tick (causal, O(1) memory).
///
/// Even and odd ticks (by the tracker's own count) are averaged separately with exponential
/// forgetting lambda = 1 - 2/horizon per sample of that phase (so `horizon` ticks of memory in
/// all), giving means M_0, M_1 and spreads s_0, s_1 (exponentially weighted standard
/// deviations). The series reads as period two when
///   - each phase has at least `min_samples` samples,
///   - |M_0 - M_1| >= min_separation (not a fixed point),
///   - max(s_0, s_1) <= max_spread * |M_0 - M_1| (each phase repeats: not period 4, 8, chaos).
/// Cost per tick: 2 divisions, ~10 flops; state 72 B (6 doubles, 3 counters).

#include <cstdint>
#include <string_view>

#include "oscillators/perception/sync_orbit.h"

namespace shoal::osc::perception {

/// Settings of the tracker. Plain fields for sweeps.
struct PeriodTwoTrackerSpec {
  double horizon = 64.0;  ///< memory [ticks], >= 4
  int min_samples = 8;    ///< per phase before a verdict, >= 1
  /// Smallest |M_0 - M_1| [units of x] that counts as an oscillation: 1e-3 is 1% of the
  /// paper's period-two amplitude (0.087 - (-0.119) = 0.21 at alpha = 3.1).
  double min_separation = 1e-3;
  /// Largest phase spread relative to the separation: the chain's noise spreads each phase by
  /// ~1e-3 of the separation; a period-four orbit whose phases split by more than 2% is no
  /// longer read as period two (closer to its bifurcation it still is, and its ratio is then
  /// that of the mean orbit).
  double max_spread = 0.02;
  /// Throws shoal::InputError naming the field.
  void Validate(std::string_view where = "period_two_tracker") const;
};

/// State: per phase the weight, mean and weighted sum of squared deviations.
struct PeriodTwoTrackerState {
  int64_t samples = 0;  ///< samples seen
  double weight[2] = {0, 0};
  double mean[2] = {0, 0};
  double m2[2] = {0, 0};  ///< sum of weighted squared deviations
  int64_t count[2] = {0, 0};
};

/// What the tracker says now.
struct PeriodTwoReading {
  bool period_two = false;  ///< the tests of the file comment pass
  PeriodTwoPair orbit;      ///< high/low of the two phase means (set whenever samples exist)
  double spread = 0.0;      ///< max phase standard deviation
  /// Phase (0 or 1, by sample count parity) whose mean is `high`.
  int high_phase = 0;
};

/// Adds sample x (the next tick's value). Throws nothing; non-finite x is ignored.
void StepPeriodTwoTracker(const PeriodTwoTrackerSpec& spec, PeriodTwoTrackerState& state, double x);

/// The verdict and orbit now.
PeriodTwoReading ReadPeriodTwoTracker(const PeriodTwoTrackerSpec& spec,
                                      const PeriodTwoTrackerState& state);

}  // namespace shoal::osc::perception
