#pragma once
/// Detection of a change of the device's total gain T = g_ii + kappa G_i (an obstacle
/// entering the sensing area, a device moving or appearing) with a designed false-alarm rate:
/// a two-sided CUSUM (Page 1954) of the log-likelihood ratio on the model of the
/// coupling-sum estimator (coupling_estimator.h),
///   xi^w_n = T u_n + b + eps_n,   eps_n ~ N(0, sigma^2).
///
/// Training: the first `training` usable ticks fit T0, b0 and sigma0 by least squares and the
/// mean square U^2 of u. Armed: with the design shift Delta = relative_shift |T0|, per tick
///   e_n  = w_n - T0 u_n - b0,
///   l+-  = (+-Delta u_n e_n - Delta^2 u_n^2 / 2) / sigma0^2,
///   S+-  = max(0, S+- + l+-),
/// and an alarm when S+ or S- exceeds h. h is set from the target mean time between false
/// alarms `false_alarm_interval` (ticks, both sides together) by Siegmund's approximation for
/// Gaussian CUSUMs with standardised shift delta = Delta U / sigma0 (DesignCusumThreshold):
///   ARL0(h) = (exp(h + 1.166 delta) - h - 1.166 delta - 1) / (delta^2 / 2) per side.
/// After an alarm the detector re-trains (the alarm is `active` meanwhile) and reports the
/// relative change of T between the two training fits.
/// Assumptions: white Gaussian eps (the chain's noise; correlated model errors raise the
/// false-alarm rate, measured in docs/perception.md), T0 != 0.
/// Cost per tick: ~15 flops armed, ~12 training; Read is free. State 176 B (perception_study
/// cost).

#include <cstdint>
#include <string_view>

namespace shoal::osc::perception {

/// Settings. Plain fields for sweeps.
struct ChangeDetectorSpec {
  double relative_shift = 0.01;       ///< design change |Delta T| / |T0|, > 0
  double false_alarm_interval = 1e5;  ///< target ticks between false alarms, > 1
  int training = 256;                 ///< ticks of each (re-)training fit, >= 8
  /// Lower bound of sigma0 [map units] (e.g. the ADC's lsb/sqrt(12)), so that a noise-free
  /// model does not make the detector infinitely sensitive; >= 0.
  double sigma_floor = 0.0;
  /// Throws shoal::InputError naming the field.
  void Validate(std::string_view where = "change_detector") const;
};

/// The threshold h on the log-likelihood scale that gives a two-sided CUSUM with
/// standardised shift `delta` (> 0) a mean run length `interval` (> 1) between false alarms
/// (see file comment). Throws InputError for bad arguments.
double DesignCusumThreshold(double delta, double interval);
/// Siegmund's ARL0 of one side at threshold h.
double SiegmundArl0(double delta, double h);

enum class ChangePhase { kTraining, kArmed };

struct ChangeDetectorState {
  ChangePhase phase = ChangePhase::kTraining;
  // Training sums (unweighted).
  int64_t n = 0;
  double su = 0, suu = 0, sw = 0, suw = 0, sww = 0;
  // Baseline.
  bool baseline = false;       ///< a baseline was fitted at least once
  double baseline_time = 0.0;  ///< [s] when the last training fit completed
  double t0 = 0, b0 = 0, sigma0 = 0, u_rms = 0, delta = 0, threshold = 0, shift = 0;
  double s_plus = 0, s_minus = 0;
  // Alarms.
  int64_t alarms = 0;
  bool active = false;       ///< an alarm was raised and the detector is re-training
  double alarm_time = 0.0;   ///< [s] of the last alarm
  int alarm_sign = 0;        ///< +1: T grew, -1: T fell
  double last_change = 0.0;  ///< relative change of T between the last two training fits
};

/// Feeds one usable tick: regressor u and received w (from the coupling estimator's replica)
/// at time t. Samples the estimator did not use (warm-up, saturated) must not be fed.
void StepChangeDetector(
    const ChangeDetectorSpec& spec, ChangeDetectorState& state, double t, double u, double w);

}  // namespace shoal::osc::perception
