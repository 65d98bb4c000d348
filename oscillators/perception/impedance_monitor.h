#pragma once
/// Current mode (paper Part 5, fig:collectiveEIS): one dipole drives a sine at its own
/// frequency and senses its own current; the monitor watches its impedance window by window,
/// detects a change with a designed false-alarm rate and classifies it as a dielectric
/// object (group-external) or another dipole (group-internal).
///
/// Per window of `samples_per_window` samples (the engine's RMS window) it computes
/// - the RMS impedance Z_rms = V_rms / I_rms (the engine's `impedance` output);
/// - the own-frequency impedance |Z_own| = |V^| / |I^| from least-squares fits of
///   a cos(w t) + b sin(w t) to v and i at the own angular frequency w (exact for any window
///   length, no leakage of the own tone);
/// - the interference fraction q = sqrt(1 - E_own / E_i) of the current energy not at the own
///   frequency (other dipoles' frequencies, noise).
/// A dielectric object changes the port's own resistance: |Z_own| moves, q does not. Another
/// dipole drives current through the water into this port at its own frequency: q grows in
/// first order of the mutual admittance (and Z_rms beats from window to window when the
/// frequencies differ: fig:collectiveEIS1), while |Z_own| moves only in second order; a
/// dipole at the same frequency adds coherently and moves |Z_own| in first order.
///
/// Training: the first `training` windows give the mean and spread of log|Z_own| and of q^2.
/// Armed: a two-sided CUSUM on the standardised log|Z_own| (design shift relative_shift,
/// threshold from false_alarm_interval by Siegmund's approximation, change_detector.h) and a
/// one-sided test q^2 > mean + z sd with z for the same per-window false-alarm probability.
/// Classification at an alarm: "dipole" when q rose or |dZ/Z| >= dipole_level (the paper:
/// dipoles change the impedance more than dielectric objects), else "object". After an alarm
/// the monitor re-trains.
/// Cost per sample: 1 sin/cos pair (or a rotation), ~20 flops; per window ~40 flops; state
/// 288 B.

#include <cstdint>
#include <string_view>

namespace shoal::osc::perception {

struct ImpedanceMonitorSpec {
  double frequency = 100.0;           ///< own drive frequency [Hz], > 0
  int samples_per_window = 1000;      ///< >= 8
  int training = 20;                  ///< windows of each (re-)training, >= 4
  double relative_shift = 2e-3;       ///< design change of |Z_own|, > 0
  double false_alarm_interval = 1e4;  ///< windows between false alarms (each test), > 1
  /// |dZ/Z| at or above which a change without interference is still called a dipole (the
  /// paper's level separation); 0.05 by default, a scene-dependent choice.
  double dipole_level = 0.05;
  /// Lower bound of the spread of log|Z_own| and of q^2 (a noise-free model would otherwise
  /// make the tests infinitely sensitive), > 0.
  double noise_floor = 1e-6;
  void Validate(std::string_view where = "impedance_monitor") const;
};

/// What a window concluded.
enum class ImpedanceEvent { kNone, kObject, kDipole };
std::string_view ToString(ImpedanceEvent e);  ///< "none" / "object" / "dipole"

struct ImpedanceMonitorState {
  // Current window.
  int count = 0;
  double t_first = 0.0;
  double sv2 = 0, si2 = 0;                // sums of v^2, i^2
  double cc = 0, ss = 0, cs = 0;          // sums of cos^2, sin^2, cos sin
  double vc = 0, vs = 0, ic = 0, is = 0;  // projections
  // Last window.
  int64_t windows = 0;
  double z_rms = 0, z_own = 0, q = 0;
  bool window_ready = false;  ///< a window closed at the last sample
  // Training.
  bool trained = false;
  int n_train = 0;
  double sum_lz = 0, sum_lz2 = 0, sum_q2 = 0, sum_q4 = 0;
  double mean_lz = 0, sd_lz = 0, mean_q2 = 0, sd_q2 = 0, delta = 0, threshold = 0, z_q = 0;
  double baseline_z = 0;
  double s_plus = 0, s_minus = 0;
  // Alarms.
  int64_t alarms = 0;
  bool active = false;  ///< re-training after an alarm
  double alarm_time = 0.0;
  ImpedanceEvent last_event = ImpedanceEvent::kNone;
  double last_change = 0.0;  ///< |Z_own| / baseline - 1 at the alarm
  bool last_interference = false;
};

/// Feeds one sample: time t [s], own drive voltage v [V], own current i [A].
void StepImpedanceMonitor(
    const ImpedanceMonitorSpec& spec, ImpedanceMonitorState& state, double t, double v, double i);

}  // namespace shoal::osc::perception
