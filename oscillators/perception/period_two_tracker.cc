#include "oscillators/perception/period_two_tracker.h"

#include <algorithm>
#include <cmath>

#include "oscillators/internal/validate.h"

namespace shoal::osc::perception {

void PeriodTwoTrackerSpec::Validate(std::string_view where) const {
  osc::internal::CheckRange(where, "horizon", horizon, 4.0, 1e9);
  osc::internal::CheckIntRange(where, "min_samples", min_samples, 1, 1000000000);
  osc::internal::CheckNonNegative(where, "min_separation", min_separation);
  osc::internal::CheckPositive(where, "max_spread", max_spread);
}

void StepPeriodTwoTracker(const PeriodTwoTrackerSpec& spec, PeriodTwoTrackerState& s, double x) {
  if (!std::isfinite(x)) return;
  const int k = static_cast<int>(s.samples & 1);
  ++s.samples;
  // Exponentially weighted mean and variance (West 1979 update with forgetting).
  const double lambda = 1.0 - 2.0 / spec.horizon;
  s.weight[k] = lambda * s.weight[k] + 1.0;
  s.m2[k] *= lambda;
  const double delta = x - s.mean[k];
  s.mean[k] += delta / s.weight[k];
  s.m2[k] += delta * (x - s.mean[k]);
  ++s.count[k];
}

PeriodTwoReading ReadPeriodTwoTracker(const PeriodTwoTrackerSpec& spec,
                                      const PeriodTwoTrackerState& s) {
  PeriodTwoReading r;
  r.high_phase = s.mean[0] >= s.mean[1] ? 0 : 1;
  r.orbit.high = s.mean[r.high_phase];
  r.orbit.low = s.mean[1 - r.high_phase];
  for (int k = 0; k < 2; ++k) {
    if (s.weight[k] > 0)
      r.spread = std::max(r.spread, std::sqrt(std::max(0.0, s.m2[k] / s.weight[k])));
  }
  const double separation = r.orbit.high - r.orbit.low;
  r.period_two = s.count[0] >= spec.min_samples && s.count[1] >= spec.min_samples &&
                 separation >= spec.min_separation && r.spread <= spec.max_spread * separation;
  return r;
}

}  // namespace shoal::osc::perception
