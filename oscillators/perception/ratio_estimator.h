#pragma once
/// The paper's estimator (Sec. II-B, fig:Coll1/Coll2): the total coupling a device receives,
/// read from the ratio x_{n-1}/x_n of its own period-two motion, x only.
///
/// The device tracks the two phase means of x (period_two_tracker.h) and, when the motion is
/// period two, inverts the synchronised orbit (sync_orbit.h):
///   R = high/low,  c = CouplingFromRatio(form, alpha, R),
///   coupling_sum G = c (kState) or c / k2 (kEmission, c = k2 G).
/// With `joint_alpha` it uses both orbit values instead (AlphaAndCouplingFromOrbit), which
/// needs no alpha but is sensitive to a scale error of x.
///
/// Assumptions (docs/perception.md, "Ratio estimator"): all devices synchronised in phase
/// with equal amplitudes (equal row sums of the gain matrix), an ideal receiver chain (no
/// high-pass droop, symmetric gain), and c inside StablePeriodTwoCouplings. The ratio is
/// scale-free: a gain error on x does not matter in the ratio-only form.
/// Cost per tick: the tracker's (~10 flops, 2 divisions) plus one division for R; state 72 B.

#include <string_view>

#include "oscillators/perception/period_two_tracker.h"
#include "oscillators/perception/sync_orbit.h"

namespace shoal::osc::perception {

/// Settings.
struct RatioEstimatorSpec {
  SyncCouplingForm form = SyncCouplingForm::kEmission;
  double alpha = 3.1;        ///< the device's own map parameter (finite)
  double k2 = 0.0;           ///< kEmission: the device's k2 (non-zero); unused for kState
  bool joint_alpha = false;  ///< estimate alpha from the amplitudes too
  PeriodTwoTrackerSpec tracker;
  /// Throws shoal::InputError naming the field.
  void Validate(std::string_view where = "ratio_estimator") const;
};

struct RatioEstimatorState {
  PeriodTwoTrackerState tracker;
};

/// The estimate now.
struct RatioEstimate {
  /// Period two detected and the inverted coupling inside the stable period-two range.
  bool valid = false;
  double ratio = 0.0;         ///< high/low of the tracked orbit
  double coupling = 0.0;      ///< c of the synchronised map
  double coupling_sum = 0.0;  ///< G (see file comment)
  double alpha = 0.0;         ///< alpha used (the spec's, or the joint estimate)
};

/// Feeds x_n (the state after tick n).
void StepRatioEstimator(const RatioEstimatorSpec& spec, RatioEstimatorState& state, double x);
/// The estimate from the samples so far.
RatioEstimate ReadRatioEstimator(const RatioEstimatorSpec& spec, const RatioEstimatorState& state);

}  // namespace shoal::osc::perception
