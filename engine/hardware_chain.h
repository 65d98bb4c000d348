#pragma once
/// The electronics between a device's map value and the water, and between the water and the
/// value the device reads (paper Sec. III, IV Part 1-2), potential mode:
///
///   x --k_DAC--> 12-bit signed DAC code --> +-5 V across E+/E- (each output 0..5 V)
///     --> drive current I = V / (R_self + R_contact)      (R_self: the pair's own resistance)
///     --> receiver input u_i = sum_j R_ij I_j             (R_ij: transfer resistance, field/)
///     --> first-order high-pass (16 Hz), exact for piecewise-constant input
///     --> instrumentation amplifier, gain G+ for positive and G- for negative inputs
///     --> + offset (bias) + noise (level depends on the distance to the nearest wall)
///     --> saturation at +-10 V --> ADC (quantisation) --> xi^w in map units.
///
/// Map units: the receiver divides volts by the DAC's volts per map unit, V_u = 5 V k_DAC / 2048,
/// so an ideal unit-gain loop returns the emitted value.

#include <cstdint>
#include <string>

#include "common/random.h"

namespace shoal::engine {

/// Digital-to-analog converter of the emitter.
struct DacModel {
  int bits = 12;             ///< resolution; signed codes in [-2^(bits-1), 2^(bits-1) - 1]
  double output_max = 5.0;   ///< each output spans 0..output_max [V]; the pair spans +-output_max
  double k_dac = 12000.0;    ///< map value -> code factor; paper: |x| k_DAC < 2048 (2000*6 in Fig. 9a)
};

/// Receiver noise: Gaussian with a standard deviation that blends from `sigma_wall` at a wall to
/// `sigma_mid` at `mid_distance` or further (linear in between). Paper Part 1: peaks of
/// +0.03/-0.05 V near a wall and +0.01/-0.02 V mid-tank; sigma = peak-to-peak / 6.
struct NoiseModel {
  double sigma_wall = 0.08 / 6.0;  ///< [V]
  double sigma_mid = 0.03 / 6.0;   ///< [V]
  double mid_distance = 0.15;      ///< distance from the wall where mid-tank noise is reached [m]
};

/// Analog front end and ADC of a receiver pair.
struct ReceiverModel {
  double highpass_cutoff = 16.0;  ///< f_c [Hz]; tau = 1 / (2 pi f_c); 0 = no filter
  double gain = 10.0;             ///< amplifier gain [V/V]
  /// Multipliers of `gain` for positive / negative amplifier inputs (asymmetric OpAmp). The
  /// paper's k1^h / k1^l = 0.13 / 0.03 (Part 2) corresponds to gain_positive / gain_negative
  /// = 4.33 for a symmetric emission.
  double gain_positive = 1.0;
  double gain_negative = 1.0;
  double offset = -0.007;         ///< bias added after the amplifier [V] (paper Part 1)
  NoiseModel noise;
  double input_range = 10.0;      ///< amplifier saturates at +-input_range [V]
  int adc_bits = 12;              ///< ADC resolution over +-adc_range; 0 = ideal (no quantisation)
  double adc_range = 10.0;        ///< [V]
};

/// The whole chain of one device. The electrodes' contact resistance is part of the field's
/// self-resistance of the emitting pair (field::Electrode::contact_resistance).
struct HardwareModel {
  DacModel dac;
  ReceiverModel receiver;
  /// Volts per map unit of xi^w; 0 = the DAC's VoltsPerUnit (xi^w / xi^o is a voltage ratio).
  double receive_scale = 0.0;
};

/// Throws InputError ("<where>: <key> = <value>; must be ...") for an out-of-range value.
void ValidateHardware(const HardwareModel& model, const std::string& where);

/// Signed DAC code for map value x: round(k_DAC x), clamped to the code range; `*clipped` is set
/// when the condition |x| k_DAC < 2^(bits-1) was violated.
int DacCode(const DacModel& dac, double x, bool* clipped);
/// Differential voltage across E+/E- for a code [V]: code / 2^(bits-1) * output_max.
double DacVoltage(const DacModel& dac, int code);
/// Volts per map unit, V_u = output_max k_DAC / 2^(bits-1).
double VoltsPerUnit(const DacModel& dac);
/// Noise standard deviation [V] for a receiver at `wall_distance` [m] from the nearest wall.
double NoiseSigma(const NoiseModel& noise, double wall_distance);

/// First-order RC high-pass y' = u' - y / tau, integrated exactly for piecewise-constant input:
/// a jump of u passes to y unchanged, and between jumps y decays as exp(-dt / tau).
class HighPassFilter {
 public:
  /// `cutoff` [Hz] > 0; 0 makes a pass-through (tau = infinity).
  explicit HighPassFilter(double cutoff);
  /// The input becomes `u` at time `t` (>= the last time seen).
  void SetInput(double t, double u);
  /// Output at time `t` (>= the last time seen).
  double Output(double t);
  double tau() const { return tau_; }

 private:
  void AdvanceTo(double t);
  double tau_;
  double y_ = 0.0, u_ = 0.0, t_ = 0.0;
};

/// What one ADC sample saw.
struct ReceiverSample {
  double value = 0.0;      ///< xi^w [map units]
  double volts = 0.0;      ///< quantised ADC voltage [V]
  bool saturated = false;  ///< the amplifier clipped
};

/// One receiver pair's front end with its own noise stream.
class Receiver {
 public:
  /// `seed`: e.g. StreamSeed(run_seed, {device_index, stream}).
  Receiver(const ReceiverModel& model, double volts_per_unit, uint64_t seed);
  /// The differential voltage at R+/R- becomes `volts` at time `t`.
  void SetInput(double t, double volts);
  /// ADC sample at time `t`, with noise of standard deviation `noise_sigma` [V].
  ReceiverSample Sample(double t, double noise_sigma);
  const ReceiverModel& model() const { return model_; }
  /// Changes the chain's parameters (a `set` event) keeping the filter and noise state.
  void SetModel(const ReceiverModel& model, double volts_per_unit);

 private:
  ReceiverModel model_;
  double volts_per_unit_;
  HighPassFilter filter_;
  double input_ = 0.0;  // unfiltered input (used when highpass_cutoff = 0)
  Rng rng_;
};

}  // namespace shoal::engine
