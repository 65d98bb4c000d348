#include "oscillators/sweep.h"

#include <cmath>

#include <fmt/format.h>

#include "oscillators/internal/enum_names.h"
#include "oscillators/internal/validate.h"

namespace shoal::osc {

std::string_view ToString(SweepParameter parameter) {
  switch (parameter) {
    case SweepParameter::kAlpha:
      return "alpha";
    case SweepParameter::kK2:
      return "k2";
    case SweepParameter::kK3:
      return "k3";
    case SweepParameter::kK4:
      return "k4";
    case SweepParameter::kE:
      return "e";
    case SweepParameter::kM:
      return "m";
    case SweepParameter::kGamma:
      return "gamma";
    case SweepParameter::kMirrorGain:
      return "mirror-gain";
    case SweepParameter::kGain:
      return "gain";
  }
  return "?";
}

SweepParameter ParseSweepParameter(std::string_view name) {
  static constexpr SweepParameter kAll[] = {
      SweepParameter::kAlpha, SweepParameter::kK2,    SweepParameter::kK3,
      SweepParameter::kK4,    SweepParameter::kE,     SweepParameter::kM,
      SweepParameter::kGamma, SweepParameter::kMirrorGain, SweepParameter::kGain};
  return internal::ParseEnum("parameter", name, kAll, &ToString);
}

namespace {
int64_t RequireInteger(std::string_view field, double value, int64_t lo) {
  const double r = std::round(value);
  if (!std::isfinite(value) || std::fabs(value - r) > 1e-9 * std::max(1.0, std::fabs(value)) || r < lo) {
    internal::Fail("sweep", field, fmt::format("{}", value), fmt::format("an integer >= {}", lo));
  }
  return static_cast<int64_t>(r);
}
}  // namespace

void SetParameter(NetworkSpec& spec, SweepParameter parameter, double value) {
  switch (parameter) {
    case SweepParameter::kAlpha:
      internal::CheckFinite("sweep", "alpha", value);
      spec.alpha = value;
      spec.alpha_per_device.clear();
      return;
    case SweepParameter::kK2:
      internal::CheckFinite("sweep", "k2", value);
      spec.k2 = value;
      return;
    case SweepParameter::kK3:
      internal::CheckFinite("sweep", "k3", value);
      spec.k3 = value;
      return;
    case SweepParameter::kK4:
      internal::CheckFinite("sweep", "k4", value);
      spec.k4 = value;
      return;
    case SweepParameter::kE:
      internal::CheckFinite("sweep", "e", value);
      spec.gain_e = value;
      spec.random_gains = true;
      return;
    case SweepParameter::kM: {
      const int64_t m = RequireInteger("m", value, 1);
      internal::CheckIntRange("sweep", "m", m, 1, 1000000);
      spec.num_devices = static_cast<int>(m);
      return;
    }
    case SweepParameter::kGamma: {
      const int64_t g = RequireInteger("gamma", value, 0);
      internal::CheckIntRange("sweep", "gamma", g, 0, 1000000);
      spec.mirror.delay = static_cast<int>(g);
      return;
    }
    case SweepParameter::kMirrorGain:
      internal::CheckFinite("sweep", "mirror-gain", value);
      spec.mirror.gain = value;
      return;
    case SweepParameter::kGain:
      internal::CheckFinite("sweep", "gain", value);
      spec.random_gains = false;
      spec.gains.assign(static_cast<size_t>(spec.num_devices), value);
      return;
  }
}

}  // namespace shoal::osc
