#include "oscillators/dac.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "common/error.h"
#include "oscillators/internal/validate.h"

namespace shoal::osc {

int DacMapping::Code(double x) const {
  if (std::isnan(x)) throw NumericalError("DAC: x is NaN; the orbit diverged before emission");
  const double c = std::clamp(std::round(x * k_dac), -static_cast<double>(max_code()),
                              static_cast<double>(max_code()));
  return static_cast<int>(c);
}

double DacMapping::Voltage(int code) const {
  return static_cast<double>(code) * full_scale_voltage / static_cast<double>(1 << (bits - 1));
}

double DacMapping::Quantise(double x) const { return static_cast<double>(Code(x)) / k_dac; }

void DacMapping::Validate(std::string_view where) const {
  internal::CheckPositive(where, "k_dac", k_dac);
  internal::CheckIntRange(where, "bits", bits, 2, 24);
  internal::CheckPositive(where, "full_scale_voltage", full_scale_voltage);
}

double KDacForOrbit(std::span<const double> orbit, int bits, double headroom) {
  internal::CheckIntRange("k_dac", "bits", bits, 2, 24);
  if (!(headroom > 0.0 && headroom <= 1.0)) {
    internal::Fail("k_dac", "headroom", fmt::format("{}", headroom), "in (0, 1]");
  }
  if (orbit.empty()) internal::Fail("k_dac", "orbit.size()", "0", ">= 1");
  double max_abs = 0.0;
  for (size_t i = 0; i < orbit.size(); ++i) {
    internal::CheckFinite("k_dac", fmt::format("orbit[{}]", i), orbit[i]);
    max_abs = std::max(max_abs, std::fabs(orbit[i]));
  }
  if (max_abs == 0.0) internal::Fail("k_dac", "orbit", "all zero", "non-zero somewhere");
  // |x| k_DAC <= headroom (2^(bits-1) - 1) < 2^(bits-1).
  return headroom * static_cast<double>((1 << (bits - 1)) - 1) / max_abs;
}

}  // namespace shoal::osc
