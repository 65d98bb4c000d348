#include "oscillators/perception/change_detector.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "oscillators/internal/validate.h"

namespace shoal::osc::perception {

void ChangeDetectorSpec::Validate(std::string_view where) const {
  osc::internal::CheckPositive(where, "relative_shift", relative_shift);
  if (!(false_alarm_interval > 1.0 && std::isfinite(false_alarm_interval))) {
    osc::internal::Fail(where, "false_alarm_interval", fmt::format("{}", false_alarm_interval),
                        "finite and > 1 tick");
  }
  osc::internal::CheckIntRange(where, "training", training, 8, 1000000000);
  osc::internal::CheckNonNegative(where, "sigma_floor", sigma_floor);
}

double SiegmundArl0(double delta, double h) {
  // Siegmund (1985): one-sided CUSUM of N(0,1) data with reference k = delta/2 and threshold
  // H = h/delta: ARL0 = (exp(2 k b) - 2 k b - 1) / (2 k^2), b = H + 1.166.
  const double x = h + 1.166 * delta;
  return (std::exp(x) - x - 1.0) / (0.5 * delta * delta);
}

double DesignCusumThreshold(double delta, double interval) {
  osc::internal::CheckPositive("change_detector", "delta", delta);
  if (!(interval > 1.0)) {
    osc::internal::Fail("change_detector", "interval", fmt::format("{}", interval), "> 1");
  }
  // Two sides: 1/ARL = 2/ARL_one, so each side needs 2 x interval. ARL0 grows monotonically
  // in h: bisection on [0, 700].
  const double target = 2.0 * interval;
  double lo = 0.0, hi = 700.0;
  if (SiegmundArl0(delta, lo) >= target) return 0.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (SiegmundArl0(delta, mid) < target ? lo : hi) = mid;
  }
  return hi;
}

namespace {

void ResetTraining(ChangeDetectorState& s) {
  s.phase = ChangePhase::kTraining;
  s.n = 0;
  s.su = s.suu = s.sw = s.suw = s.sww = 0;
  s.s_plus = s.s_minus = 0;
}

// Least-squares baseline from the training sums; false if u has no spread.
bool FitBaseline(const ChangeDetectorSpec& spec, ChangeDetectorState& s) {
  const double n = static_cast<double>(s.n);
  const double cuu = s.suu - s.su * s.su / n;
  if (!(cuu > 0)) return false;
  const double cuw = s.suw - s.su * s.sw / n;
  const double cww = std::max(0.0, s.sww - s.sw * s.sw / n);
  const double t0 = cuw / cuu;
  const double b0 = (s.sw - t0 * s.su) / n;
  const double sigma = std::sqrt(std::max(0.0, cww - t0 * cuw) / (n - 2.0));
  if (s.baseline && s.t0 != 0.0) s.last_change = t0 / s.t0 - 1.0;
  s.t0 = t0;
  s.b0 = b0;
  s.sigma0 = std::max(sigma, spec.sigma_floor);
  s.u_rms = std::sqrt(s.suu / n);
  s.shift = spec.relative_shift * std::abs(t0);
  if (!(s.sigma0 > 0) || !(s.shift > 0)) return false;
  s.delta = s.shift * s.u_rms / s.sigma0;
  s.threshold = DesignCusumThreshold(s.delta, spec.false_alarm_interval);
  s.baseline = true;
  return true;
}

}  // namespace

void StepChangeDetector(
    const ChangeDetectorSpec& spec, ChangeDetectorState& s, double t, double u, double w) {
  if (!std::isfinite(u) || !std::isfinite(w)) return;
  if (s.phase == ChangePhase::kTraining) {
    ++s.n;
    s.su += u;
    s.suu += u * u;
    s.sw += w;
    s.suw += u * w;
    s.sww += w * w;
    if (s.n >= spec.training) {
      if (FitBaseline(spec, s)) {
        s.phase = ChangePhase::kArmed;
        s.baseline_time = t;
        s.active = false;
      } else {
        ResetTraining(s);
      }
    }
    return;
  }
  // Log-likelihood ratio of T0 + Delta (and T0 - Delta) against T0 for this sample.
  const double e = w - s.t0 * u - s.b0;
  const double inv_var = 1.0 / (s.sigma0 * s.sigma0);
  const double a = s.shift * u * e * inv_var;
  const double q = 0.5 * s.shift * s.shift * u * u * inv_var;
  s.s_plus = std::max(0.0, s.s_plus + a - q);
  s.s_minus = std::max(0.0, s.s_minus - a - q);
  if (s.s_plus > s.threshold || s.s_minus > s.threshold) {
    ++s.alarms;
    s.active = true;
    s.alarm_time = t;
    s.alarm_sign = s.s_plus > s.threshold ? 1 : -1;
    ResetTraining(s);
  }
}

}  // namespace shoal::osc::perception
