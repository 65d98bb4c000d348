#pragma once
/// Device clocks of the hardware experiments (Part 3): each device steps on its own clock,
/// emits a pulse after each tick, and two clocks a little apart drift in phase.
///
/// Clock: frequency f(t) = 1/period + frequency_offset + drift (t - start_time) [Hz]; tick k
/// (k = 0, 1, ...) is at the time where the phase integral of f from start_time reaches k:
///   t_k = start_time + 2k / (f0 + sqrt(f0^2 + 2 drift k)),  f0 = 1/period + frequency_offset
/// (= start_time + k/f0 without drift). Ticks after f(t) would reach 0 never happen (+inf).
///
/// Pulse: the value v set at tick t_k is emitted for pulse_duration after t_k; in
/// [t_k + pulse_duration, t_{k+1}) the emitter outputs 0 (kReturnToZero, the paper's pulses)
/// or keeps v (kHold).
///
/// Beat of two clocks with periods T1 != T2: the offset between nearest ticks changes by
/// |T2 - T1| per step and repeats after T1 T2 / |T2 - T1| = 1/|f1 - f2| (TickBeatPeriod: the
/// pulse-overlap pattern of the timing alone). Period-2 signals (+ - + - ...) flip sign every
/// step, so their sum returns to the same in-phase pattern only after the offset grew by two
/// periods: 2 T1 T2 / |T2 - T1| (PeriodTwoBeatPeriod); in between, at half of it, the two
/// signals are in inverse phase (fig:Desynchro2). Paper: 500 Hz and 500.2 Hz -> 5 s and 10 s.

#include <cstdint>
#include <limits>
#include <string_view>

namespace shoal::osc {

/// What an emitter outputs between the end of its pulse and its next tick.
enum class PulseShape { kReturnToZero, kHold };
std::string_view ToString(PulseShape shape);        ///< "rz" / "hold"
PulseShape ParsePulseShape(std::string_view name);  ///< throws shoal::InputError

/// One device's clock and pulse.
struct ClockSpec {
  double period = 2e-3;            ///< nominal step period [s], > 0
  double frequency_offset = 0.0;   ///< [Hz] added to 1/period; 1/period + offset > 0
  double drift = 0.0;              ///< [Hz/s] linear change of frequency
  double start_time = 0.0;         ///< time of tick 0 [s] (start phase), >= 0
  double pulse_duration = 2e-3;    ///< [s], > 0
  PulseShape shape = PulseShape::kReturnToZero;
  /// Throws shoal::InputError naming the field.
  void Validate(std::string_view where = "clock") const;
};

/// Tick times of a validated ClockSpec.
class Clock {
 public:
  /// Validates (throws shoal::InputError).
  explicit Clock(const ClockSpec& spec);
  const ClockSpec& spec() const { return spec_; }
  /// f0 = 1/period + frequency_offset [Hz].
  double base_frequency() const { return f0_; }
  /// Time of tick k >= 0 [s]; +inf if the drifting frequency reaches 0 before.
  double TickTime(int64_t k) const;
  /// True while the pulse set at tick time `tick_time` is on at time t >= tick_time.
  bool PulseOn(double tick_time, double t) const { return t - tick_time < spec_.pulse_duration; }
  /// Output at time t of a value v set at tick_time (t in [tick_time, next tick)).
  double Output(double value, double tick_time, double t) const {
    return (PulseOn(tick_time, t) || spec_.shape == PulseShape::kHold) ? value : 0.0;
  }

 private:
  ClockSpec spec_;
  double f0_ = 0.0;
};

/// T1 T2 / |T2 - T1| [s]; +inf when T1 == T2. Throws shoal::InputError unless T1, T2 > 0.
double TickBeatPeriod(double period1, double period2);
/// 2 T1 T2 / |T2 - T1| [s]: beat of the summed period-2 signals.
double PeriodTwoBeatPeriod(double period1, double period2);

}  // namespace shoal::osc
