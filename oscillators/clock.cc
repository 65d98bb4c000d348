#include "oscillators/clock.h"

#include <cmath>

#include <fmt/format.h>

#include "oscillators/internal/enum_names.h"
#include "oscillators/internal/validate.h"

namespace shoal::osc {

std::string_view ToString(PulseShape shape) {
  return shape == PulseShape::kReturnToZero ? "rz" : "hold";
}

PulseShape ParsePulseShape(std::string_view name) {
  static constexpr PulseShape kAll[] = {PulseShape::kReturnToZero, PulseShape::kHold};
  return internal::ParseEnum("pulse_shape", name, kAll, &ToString);
}

void ClockSpec::Validate(std::string_view where) const {
  internal::CheckPositive(where, "period", period);
  internal::CheckFinite(where, "frequency_offset", frequency_offset);
  if (!(1.0 / period + frequency_offset > 0.0)) {
    internal::Fail(where, "frequency_offset", fmt::format("{}", frequency_offset),
                   fmt::format("> -1/period = {} Hz", -1.0 / period));
  }
  internal::CheckFinite(where, "drift", drift);
  internal::CheckNonNegative(where, "start_time", start_time);
  internal::CheckPositive(where, "pulse_duration", pulse_duration);
}

Clock::Clock(const ClockSpec& spec) : spec_(spec) {
  spec_.Validate();
  f0_ = 1.0 / spec_.period + spec_.frequency_offset;
}

double Clock::TickTime(int64_t k) const {
  const double kk = static_cast<double>(k);
  if (spec_.drift == 0.0) return spec_.start_time + kk / f0_;
  // Phase f0 tau + drift tau^2 / 2 = k, solved in the cancellation-free form.
  const double disc = f0_ * f0_ + 2.0 * spec_.drift * kk;
  if (disc < 0.0) return std::numeric_limits<double>::infinity();
  const double den = f0_ + std::sqrt(disc);
  if (!(den > 0.0)) return std::numeric_limits<double>::infinity();
  return spec_.start_time + 2.0 * kk / den;
}

double TickBeatPeriod(double period1, double period2) {
  internal::CheckPositive("beat", "period1", period1);
  internal::CheckPositive("beat", "period2", period2);
  if (period1 == period2) return std::numeric_limits<double>::infinity();
  return period1 * period2 / std::fabs(period2 - period1);
}

double PeriodTwoBeatPeriod(double period1, double period2) {
  return 2.0 * TickBeatPeriod(period1, period2);
}

}  // namespace shoal::osc
