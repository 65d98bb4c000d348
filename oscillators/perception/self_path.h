#pragma once
/// The device's own path g_ii and receiver offset b, recovered from its k1 self-calibration
/// (paper Part 2) through the receiver replica: what the coupling estimator must subtract.
///
/// The self-calibration (engine/self_calibration.h) iterates the lone device x' = f(x) from x0
/// for `steps` ticks (k2 = 0, emission DAC-quantised, high-pass starting at rest), drops the
/// first `discard` and fits k1 = sum(e w)/sum(e^2) over the positive and the negative
/// emitted values e. The received samples of a lone device are w_n = gamma_n g_ii h_n + b +
/// noise (receiver_replica.h), so with u_n = gamma_n h_n
///   k1_+ = g_ii sum_+(e u)/sum_+(e^2) + b sum_+(e)/sum_+(e^2),   and the same for k1_-:
/// two linear equations in (g_ii, b), solved exactly here by replaying the calibration orbit
/// through the replica (same x0, steps, discard, DAC and timing). A single k1 (one equation)
/// needs the offset b given. The replay costs `steps` replica steps once, at calibration.

#include <string_view>

#include "oscillators/map.h"
#include "oscillators/perception/receiver_replica.h"

namespace shoal::osc::perception {

/// How the device calibrated (the engine's [device.calibration] and DAC). Plain fields.
struct SelfCalibrationReplay {
  MapKind map = MapKind::kTransformed;
  double alpha = 3.1;  ///< finite
  double x0 = 0.1;     ///< start of the calibration orbit
  int steps = 64;      ///< calibration ticks (engine default)
  int discard = 16;    ///< transient ticks dropped (engine default)
  double k_dac = 0.0;  ///< DAC codes per unit x; 0 = no quantisation
  int dac_bits = 12;   ///< 2..24
  ReceiverReplicaSpec receiver;
  /// Throws shoal::InputError naming the field.
  void Validate(std::string_view where = "self_calibration_replay") const;
};

/// g_ii and b [map units], with the standard error the calibration noise leaves in them.
struct SelfPath {
  double self_gain = 0.0;
  double offset = 0.0;
  /// se(g_ii) from the calibration's residual rms sigma_c: var(k1_+-) = sigma_c^2 /
  /// sum_+-(e^2), propagated through the 2 x 2 inversion (0 when sigma_c = 0).
  double self_gain_std_error = 0.0;
};

/// From the sign-dependent k1 fitted over e > 0 and over e < 0, and the calibration's
/// residual rms (engine SelfCalibrationResult::residual_rms; 0: no error estimate). Throws
/// InputError if the replayed orbit has no positive or no negative emission, NumericalError
/// if the two equations are (near) dependent.
SelfPath SelfPathFromSignK1(const SelfCalibrationReplay& replay,
                            double k1_positive,
                            double k1_negative,
                            double residual_rms = 0.0);

/// From a single k1 fitted over all non-zero emissions, with the offset b known.
SelfPath SelfPathFromSingleK1(const SelfCalibrationReplay& replay,
                              double k1,
                              double offset,
                              double residual_rms = 0.0);

}  // namespace shoal::osc::perception
