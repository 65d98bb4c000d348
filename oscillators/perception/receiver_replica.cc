#include "oscillators/perception/receiver_replica.h"

#include <cmath>

#include "oscillators/internal/validate.h"

namespace shoal::osc::perception {

void ReceiverReplicaSpec::Validate(std::string_view where) const {
  osc::internal::CheckPositive(where, "period", period);
  osc::internal::CheckPositive(where, "pulse_duration", pulse_duration);
  if (!(read_delay >= 0.0 && read_delay < period)) {
    osc::internal::Fail(where, "read_delay", std::to_string(read_delay),
                        "in [0, period = " + std::to_string(period) + ")");
  }
  osc::internal::CheckNonNegative(where, "highpass_cutoff", highpass_cutoff);
  osc::internal::CheckPositive(where, "gain_positive", gain_positive);
  osc::internal::CheckPositive(where, "gain_negative", gain_negative);
  if (!(saturation > 0.0)) {
    osc::internal::Fail(where, "saturation", std::to_string(saturation), "> 0 (inf: none)");
  }
}

ReceiverReplicaModel::ReceiverReplicaModel(const ReceiverReplicaSpec& spec) : spec_(spec) {
  spec_.Validate();
  tau_ = spec_.highpass_cutoff > 0.0 ? 1.0 / (2.0 * M_PI * spec_.highpass_cutoff)
                                     : std::numeric_limits<double>::infinity();
  const double mean = 0.5 * (spec_.gain_positive + spec_.gain_negative);
  gain_positive_factor_ = spec_.gain_positive / mean;
  gain_negative_factor_ = spec_.gain_negative / mean;
}

bool ReceiverReplicaModel::Saturated(double received) const {
  return std::abs(received) >= 0.999 * spec_.saturation;
}

double ReceiverReplicaModel::Decay(double dt) const {
  return std::isfinite(tau_) ? std::exp(-dt / tau_) : 1.0;
}

namespace {

// Moves the high-pass output to time t (t >= s.t).
void AdvanceTo(const ReceiverReplicaModel& m, ReceiverReplicaState& s, double t) {
  if (std::isfinite(s.t) && t > s.t) s.y *= m.Decay(t - s.t);
  s.t = t;
}

// The input jumps to u at time t.
void Jump(const ReceiverReplicaModel& m, ReceiverReplicaState& s, double t, double u) {
  AdvanceTo(m, s, t);
  s.y += u - s.u;
  s.u = u;
}

}  // namespace

double StepReceiverReplica(const ReceiverReplicaModel& m,
                           ReceiverReplicaState& s,
                           double tick_time,
                           double emitted) {
  // The previous pulse returned to zero if it ended before this tick (the engine decides
  // "pulse_duration < time to the next tick" at the tick; a jittered late tick thus sees a
  // short gap even for pulse_duration = period).
  if (s.pulse_end < tick_time) Jump(m, s, s.pulse_end, 0.0);
  Jump(m, s, tick_time, emitted);  // the DAC is written: the pulse starts
  const ReceiverReplicaSpec& spec = m.spec();
  const double read = tick_time + spec.read_delay;
  s.pulse_end = tick_time + spec.pulse_duration;
  // A pulse no longer than the read delay ends before the ADC reads (equal times: pulse end
  // first, the engine's event order); the next tick is never before the read.
  if (s.pulse_end <= read) {
    Jump(m, s, s.pulse_end, 0.0);
    s.pulse_end = std::numeric_limits<double>::infinity();
  }
  AdvanceTo(m, s, read);
  return s.y;
}

double PeriodTwoResponse(const ReceiverReplicaModel& m, double lag) {
  const ReceiverReplicaSpec& spec = m.spec();
  // Enough periods for the high-pass to forget its start (exp(-40) ~ 4e-18), at least 4.
  const double tau = m.tau();
  const int64_t ticks =
      std::isfinite(tau)
          ? std::max<int64_t>(4, 2 * static_cast<int64_t>(std::ceil(20.0 * tau / spec.period)))
          : 4;
  ReceiverReplicaState s;
  double sum = 0.0;
  for (int64_t k = 0; k < ticks; ++k) {
    const double t = static_cast<double>(k) * spec.period;
    const double e = (k % 2 == 0) ? 1.0 : -1.0;
    if (s.pulse_end < t) Jump(m, s, s.pulse_end, 0.0);
    Jump(m, s, t, e);
    s.pulse_end = t + spec.pulse_duration;
    if (k >= ticks - 2) {
      // Read a copy `lag` after this tick.
      ReceiverReplicaState r = s;
      if (r.pulse_end <= t + lag) Jump(m, r, r.pulse_end, 0.0);
      AdvanceTo(m, r, t + lag);
      sum += e * r.y;  // signed: the response in the direction of the emitted sign
    }
  }
  return sum / 2.0;
}

double PartnerLagFactor(const ReceiverReplicaModel& m, double lag) {
  return PeriodTwoResponse(m, lag) / PeriodTwoResponse(m, m.spec().read_delay);
}

double UniformLagFactor(const ReceiverReplicaModel& m) {
  // Midpoint rule over 64 lags in [0, period): the response is smooth between pulse edges
  // (exp decay), so 64 points give the mean to ~1e-4 of the 18% droop at 2 ms / 16 Hz.
  constexpr int kLags = 64;
  double sum = 0.0;
  for (int k = 0; k < kLags; ++k) {
    sum += PeriodTwoResponse(m, (k + 0.5) / kLags * m.spec().period);
  }
  return sum / kLags / PeriodTwoResponse(m, m.spec().read_delay);
}

}  // namespace shoal::osc::perception
