#include "oscillators/perception/impedance_monitor.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "oscillators/internal/validate.h"
#include "oscillators/perception/change_detector.h"

namespace shoal::osc::perception {

void ImpedanceMonitorSpec::Validate(std::string_view where) const {
  osc::internal::CheckPositive(where, "frequency", frequency);
  osc::internal::CheckIntRange(where, "samples_per_window", samples_per_window, 8, 1000000000);
  osc::internal::CheckIntRange(where, "training", training, 4, 1000000000);
  osc::internal::CheckPositive(where, "relative_shift", relative_shift);
  if (!(false_alarm_interval > 1.0 && std::isfinite(false_alarm_interval))) {
    osc::internal::Fail(where, "false_alarm_interval", fmt::format("{}", false_alarm_interval),
                        "finite and > 1 window");
  }
  osc::internal::CheckNonNegative(where, "dipole_level", dipole_level);
  osc::internal::CheckPositive(where, "noise_floor", noise_floor);
}

std::string_view ToString(ImpedanceEvent e) {
  switch (e) {
    case ImpedanceEvent::kNone:
      return "none";
    case ImpedanceEvent::kObject:
      return "object";
    case ImpedanceEvent::kDipole:
      return "dipole";
  }
  return "?";
}

namespace {

// Upper-tail normal quantile z with P(Z > z) = p (Acklam's rational approximation, |rel
// error| < 1.2e-9), for the interference test.
double NormalUpperQuantile(double p) {
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double q = std::clamp(p, 1e-300, 0.5);
  if (q < 0.02425) {
    const double r = std::sqrt(-2.0 * std::log(q));
    return -(((((c[0] * r + c[1]) * r + c[2]) * r + c[3]) * r + c[4]) * r + c[5]) /
           ((((d[0] * r + d[1]) * r + d[2]) * r + d[3]) * r + 1.0);
  }
  const double x = q - 0.5, r = x * x;
  return -(((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * x /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
}

void ResetTraining(ImpedanceMonitorState& s) {
  s.trained = false;
  s.n_train = 0;
  s.sum_lz = s.sum_lz2 = s.sum_q2 = s.sum_q4 = 0;
  s.s_plus = s.s_minus = 0;
}

void CloseWindow(const ImpedanceMonitorSpec& spec, ImpedanceMonitorState& s, double t) {
  s.z_rms = s.si2 > 0 ? std::sqrt(s.sv2 / s.si2) : 0.0;
  // Least-squares tone fits x ~ a cos + b sin: [cc cs; cs ss] [a; b] = [xc; xs].
  const double det = s.cc * s.ss - s.cs * s.cs;
  double va = 0, vb = 0, ia = 0, ib = 0;
  if (det > 0) {
    va = (s.vc * s.ss - s.vs * s.cs) / det;
    vb = (s.vs * s.cc - s.vc * s.cs) / det;
    ia = (s.ic * s.ss - s.is * s.cs) / det;
    ib = (s.is * s.cc - s.ic * s.cs) / det;
  }
  const double v_amp = std::hypot(va, vb), i_amp = std::hypot(ia, ib);
  s.z_own = i_amp > 0 ? v_amp / i_amp : 0.0;
  // Energy of the fitted own tone: sum (ia cos + ib sin)^2 = ia^2 cc + 2 ia ib cs + ib^2 ss.
  const double e_own = ia * ia * s.cc + 2 * ia * ib * s.cs + ib * ib * s.ss;
  s.q = s.si2 > 0 ? std::sqrt(std::max(0.0, 1.0 - e_own / s.si2)) : 0.0;
  s.window_ready = true;
  ++s.windows;
  if (!(s.z_own > 0)) return;
  const double lz = std::log(s.z_own), q2 = s.q * s.q;
  if (!s.trained) {
    ++s.n_train;
    s.sum_lz += lz;
    s.sum_lz2 += lz * lz;
    s.sum_q2 += q2;
    s.sum_q4 += q2 * q2;
    if (s.n_train >= spec.training) {
      const double k = s.n_train;
      s.mean_lz = s.sum_lz / k;
      s.sd_lz =
          std::max(spec.noise_floor,
                   std::sqrt(std::max(0.0, (s.sum_lz2 - k * s.mean_lz * s.mean_lz) / (k - 1))));
      s.mean_q2 = s.sum_q2 / k;
      s.sd_q2 =
          std::max(spec.noise_floor,
                   std::sqrt(std::max(0.0, (s.sum_q4 - k * s.mean_q2 * s.mean_q2) / (k - 1))));
      s.baseline_z = std::exp(s.mean_lz);
      s.delta = std::log1p(spec.relative_shift) / s.sd_lz;
      s.threshold = DesignCusumThreshold(s.delta, spec.false_alarm_interval);
      // Same false-alarm interval for the one-sided interference test.
      s.z_q = NormalUpperQuantile(1.0 / spec.false_alarm_interval);
      s.trained = true;
      s.active = false;
    }
    return;
  }
  // Standardised log-impedance: CUSUM with increments delta (z -+ delta/2).
  const double z = (lz - s.mean_lz) / s.sd_lz;
  s.s_plus = std::max(0.0, s.s_plus + s.delta * (z - 0.5 * s.delta));
  s.s_minus = std::max(0.0, s.s_minus + s.delta * (-z - 0.5 * s.delta));
  const bool interference = q2 > s.mean_q2 + s.z_q * s.sd_q2;
  if (s.s_plus > s.threshold || s.s_minus > s.threshold || interference) {
    ++s.alarms;
    s.active = true;
    s.alarm_time = t;
    s.last_change = s.z_own / s.baseline_z - 1.0;
    s.last_interference = interference;
    s.last_event = (interference || std::abs(s.last_change) >= spec.dipole_level)
                       ? ImpedanceEvent::kDipole
                       : ImpedanceEvent::kObject;
    ResetTraining(s);
  }
}

}  // namespace

void StepImpedanceMonitor(
    const ImpedanceMonitorSpec& spec, ImpedanceMonitorState& s, double t, double v, double i) {
  s.window_ready = false;
  if (!std::isfinite(t) || !std::isfinite(v) || !std::isfinite(i)) return;
  if (s.count == 0) s.t_first = t;
  // The own tone's phase at t (absolute time: phases stay consistent across windows).
  const double w = 2.0 * M_PI * spec.frequency * t;
  const double co = std::cos(w), si = std::sin(w);
  s.sv2 += v * v;
  s.si2 += i * i;
  s.cc += co * co;
  s.ss += si * si;
  s.cs += co * si;
  s.vc += v * co;
  s.vs += v * si;
  s.ic += i * co;
  s.is += i * si;
  if (++s.count < spec.samples_per_window) return;
  CloseWindow(spec, s, t);
  s.count = 0;
  s.sv2 = s.si2 = s.cc = s.ss = s.cs = s.vc = s.vs = s.ic = s.is = 0;
}

}  // namespace shoal::osc::perception
