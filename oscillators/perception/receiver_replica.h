#pragma once
/// The device's digital replica of its own receiver chain (what its microcontroller knows of
/// its electronics), used to predict how its own emission, and a partner's in-phase emission,
/// appear in the received samples xi^w.
///
/// The analog chain it mirrors (engine/hardware_chain.h, paper Sec. III): the emitter holds
/// the DAC value e_n from the tick t_n for `pulse_duration` (then 0 until the next tick if
/// that comes later), the receiver passes the input through a first-order high-pass (cut-off
/// f_c, tau = 1/(2 pi f_c)) and an amplifier whose gain is gain_positive or
/// gain_negative times its mean for positive or negative inputs, and the ADC samples
/// read_delay after the tick. For piecewise-constant input the high-pass is exact: a jump of
/// the input passes unchanged, between jumps the output decays as exp(-dt/tau).
///
/// StepReceiverReplica feeds the own emission e_n at its tick time t_n and returns
///   h_n = HP[e](t_n + read_delay)          [map units of e]
/// the high-passed own emission at the ADC instant. In a group that moves in phase with
/// equal amplitudes (docs/perception.md), the received sample is
///   xi^w_n = gamma(sign(T h_n)) T h_n + b + noise,   T = g_ii + kappa G_i,
/// gamma(+-) = gain_+-/mean(gain_+, gain_-), b the offset in map units, and kappa the
/// partners' lag factor (PartnerLagFactor): the high-pass response of a partner's transition
/// `lag` before the read relative to the own one.
/// Cost per tick: <= 3 exp, ~10 flops; state 4 numbers (32 B).

#include <limits>
#include <string_view>

namespace shoal::osc::perception {

/// What the device knows of its own chain. Plain fields for sweeps.
struct ReceiverReplicaSpec {
  double period = 2e-3;           ///< nominal tick period [s], > 0
  double pulse_duration = 2e-3;   ///< [s], > 0; >= period: held until the next tick
  double read_delay = 1e-4;       ///< ADC instant after the tick [s], in [0, period)
  double highpass_cutoff = 16.0;  ///< [Hz], >= 0; 0 = no high-pass
  double gain_positive = 1.0;     ///< amplifier gain multiplier for positive input, > 0
  double gain_negative = 1.0;     ///< for negative input, > 0
  /// |xi^w| [map units] at which the amplifier or ADC clips; samples at or beyond
  /// 0.999 x saturation are not used. input_range / receive_scale in the engine's terms.
  double saturation = std::numeric_limits<double>::infinity();
  /// Throws shoal::InputError naming the field.
  void Validate(std::string_view where = "receiver_replica") const;
};

/// Validated replica with derived constants.
class ReceiverReplicaModel {
 public:
  /// Validates (throws shoal::InputError).
  explicit ReceiverReplicaModel(const ReceiverReplicaSpec& spec);
  const ReceiverReplicaSpec& spec() const { return spec_; }
  /// tau = 1/(2 pi f_c) [s]; +inf without high-pass.
  double tau() const { return tau_; }
  /// gamma for an amplifier input of sign `positive`: gain_+-/mean(gain_+, gain_-).
  double GainFactor(bool positive) const {
    return positive ? gain_positive_factor_ : gain_negative_factor_;
  }
  /// True when |received| is within 0.1% of the saturation level (sample unusable).
  bool Saturated(double received) const;
  /// exp(-dt/tau) (1 without high-pass).
  double Decay(double dt) const;

 private:
  ReceiverReplicaSpec spec_;
  double tau_;
  double gain_positive_factor_, gain_negative_factor_;
};

/// The replica's high-pass state.
struct ReceiverReplicaState {
  double y = 0.0;                                       ///< high-pass output at time t [map units]
  double u = 0.0;                                       ///< input level since the last jump
  double t = -std::numeric_limits<double>::infinity();  ///< time of y; -inf: at rest
  /// End of the last pulse; applied at the next tick if it comes later, else never.
  double pulse_end = std::numeric_limits<double>::infinity();
};

/// Feeds the own emission `emitted` written at `tick_time` (non-decreasing) and returns the
/// high-passed own emission at the ADC instant tick_time + read_delay; the state is then at
/// that instant.
double StepReceiverReplica(const ReceiverReplicaModel& model,
                           ReceiverReplicaState& state,
                           double tick_time,
                           double emitted);

/// Steady-state high-pass output for a period-two emission +1, -1, +1, ... (ticks at the
/// nominal period), read `lag` after a tick (0 <= lag < period), as the mean magnitude over
/// the two phases [per unit emission amplitude].
double PeriodTwoResponse(const ReceiverReplicaModel& model, double lag);

/// kappa(lag) = PeriodTwoResponse(lag) / PeriodTwoResponse(read_delay): how much weaker a
/// partner's in-phase period-two signal reads when its ticks come `lag` before the read
/// instead of read_delay (hold pulses: exp(-(lag - read_delay)/tau)).
double PartnerLagFactor(const ReceiverReplicaModel& model, double lag);

/// The mean of kappa over lags uniform in [0, period): partners with unknown clock phase.
double UniformLagFactor(const ReceiverReplicaModel& model);

}  // namespace shoal::osc::perception
