#include "oscillators/perception/ratio_estimator.h"

#include <cmath>

#include "oscillators/internal/validate.h"

namespace shoal::osc::perception {

void RatioEstimatorSpec::Validate(std::string_view where) const {
  osc::internal::CheckFinite(where, "alpha", alpha);
  osc::internal::CheckFinite(where, "k2", k2);
  if (form == SyncCouplingForm::kEmission && k2 == 0.0) {
    osc::internal::Fail(where, "k2", "0", "non-zero for the emission form (G = c / k2)");
  }
  if (form == SyncCouplingForm::kEmission && !(alpha > 2.0)) {
    osc::internal::Fail(where, "alpha", std::to_string(alpha), "> 2 for the emission form");
  }
  tracker.Validate(std::string(where) + ".tracker");
}

void StepRatioEstimator(const RatioEstimatorSpec& spec, RatioEstimatorState& state, double x) {
  StepPeriodTwoTracker(spec.tracker, state.tracker, x);
}

RatioEstimate ReadRatioEstimator(const RatioEstimatorSpec& spec, const RatioEstimatorState& state) {
  RatioEstimate e;
  const PeriodTwoReading r = ReadPeriodTwoTracker(spec.tracker, state.tracker);
  e.alpha = spec.alpha;
  if (!r.period_two || r.orbit.low == 0.0 || r.orbit.high == 0.0) return e;
  e.ratio = r.orbit.ratio();
  if (spec.joint_alpha) {
    const AlphaAndCoupling ac = AlphaAndCouplingFromOrbit(spec.form, r.orbit);
    e.alpha = ac.alpha;
    e.coupling = ac.c;
  } else {
    e.coupling = CouplingFromRatio(spec.form, spec.alpha, e.ratio);
  }
  e.coupling_sum = spec.form == SyncCouplingForm::kEmission ? e.coupling / spec.k2 : e.coupling;
  const bool alpha_ok = spec.form == SyncCouplingForm::kState || e.alpha > 2.0;
  e.valid = alpha_ok && std::isfinite(e.coupling) &&
            StablePeriodTwoCouplings(spec.form, e.alpha).Contains(e.coupling);
  return e;
}

}  // namespace shoal::osc::perception
