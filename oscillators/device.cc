#include "oscillators/device.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "oscillators/internal/enum_names.h"
#include "oscillators/internal/validate.h"

namespace shoal::osc {

std::string_view ToString(K1Strategy strategy) {
  switch (strategy) {
    case K1Strategy::kConstant:
      return "constant";
    case K1Strategy::kSignDependent:
      return "sign";
    case K1Strategy::kLookupTable:
      return "table";
  }
  return "?";
}

K1Strategy ParseK1Strategy(std::string_view name) {
  static constexpr K1Strategy kAll[] = {K1Strategy::kConstant, K1Strategy::kSignDependent,
                                        K1Strategy::kLookupTable};
  return internal::ParseEnum("k1.strategy", name, kAll, &ToString);
}

double K1Compensation::Evaluate(double emitted) const {
  switch (strategy) {
    case K1Strategy::kConstant:
      return k1;
    case K1Strategy::kSignDependent:
      return emitted >= 0.0 ? k1_positive : k1_negative;
    case K1Strategy::kLookupTable: {
      if (emitted <= table_emitted.front()) return table_k1.front();
      if (emitted >= table_emitted.back()) return table_k1.back();
      const auto it = std::upper_bound(table_emitted.begin(), table_emitted.end(), emitted);
      const size_t hi = static_cast<size_t>(it - table_emitted.begin());
      const size_t lo = hi - 1;
      const double t = (emitted - table_emitted[lo]) / (table_emitted[hi] - table_emitted[lo]);
      return table_k1[lo] + t * (table_k1[hi] - table_k1[lo]);
    }
  }
  return 0.0;
}

void K1Compensation::Validate(std::string_view where) const {
  internal::CheckFinite(where, "k1", k1);
  internal::CheckFinite(where, "k1_positive", k1_positive);
  internal::CheckFinite(where, "k1_negative", k1_negative);
  if (strategy == K1Strategy::kLookupTable) {
    if (table_emitted.empty() || table_emitted.size() != table_k1.size()) {
      internal::Fail(where, "table_emitted.size()", fmt::format("{}", table_emitted.size()),
                     fmt::format(">= 1 and equal to table_k1.size() = {}", table_k1.size()));
    }
    for (size_t i = 0; i < table_emitted.size(); ++i) {
      internal::CheckFinite(where, fmt::format("table_emitted[{}]", i), table_emitted[i]);
      internal::CheckFinite(where, fmt::format("table_k1[{}]", i), table_k1[i]);
      if (i > 0 && !(table_emitted[i] > table_emitted[i - 1])) {
        internal::Fail(where, fmt::format("table_emitted[{}]", i), fmt::format("{}", table_emitted[i]),
                       fmt::format("> table_emitted[{}] = {} (strictly increasing)", i - 1,
                                   table_emitted[i - 1]));
      }
    }
  }
  if (std::isnan(working_lo) || std::isnan(working_hi) || !(working_lo < working_hi)) {
    internal::Fail(where, "working_lo", fmt::format("{}", working_lo),
                   fmt::format("< working_hi = {}", working_hi));
  }
}

void DeviceSpec::Validate(std::string_view where) const {
  internal::CheckFinite(where, "alpha", alpha);
  internal::CheckFinite(where, "k2", k2);
  k1.Validate(fmt::format("{}.k1", where));
}

double DeviceUpdate(const DeviceSpec& device, double x, double received) {
  return DeviceUpdate(device, x, DeviceEmission(device, x), received);
}

double DeviceUpdate(const DeviceSpec& device, double x, double emitted, double received) {
  // eq:gen3: x_{n+1} = f(x_n) + k2 (xi^w_n - k1 xi^o_n).
  const double fx = EvalMap(device.map, device.alpha, x);
  const double next = fx + device.k2 * (received - device.k1.Evaluate(emitted) * emitted);
  return std::clamp(next, device.k1.working_lo, device.k1.working_hi);
}

}  // namespace shoal::osc
