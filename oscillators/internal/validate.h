#pragma once
/// Parameter checks shared by the oscillators' Validate() methods. Each throws shoal::InputError
/// "<where>.<field> = <value>; must be <allowed>".

#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "common/error.h"

namespace shoal::osc::internal {

/// Throws InputError "<where>.<field> = <value>; must be <allowed>".
[[noreturn]] inline void Fail(std::string_view where, std::string_view field,
                              const std::string& value, std::string_view allowed) {
  throw InputError(fmt::format("{}.{} = {}; must be {}", where, field, value, allowed));
}
inline void CheckFinite(std::string_view where, std::string_view field, double v) {
  if (!std::isfinite(v)) Fail(where, field, fmt::format("{}", v), "finite");
}
inline void CheckPositive(std::string_view where, std::string_view field, double v) {
  if (!(std::isfinite(v) && v > 0.0)) Fail(where, field, fmt::format("{}", v), "finite and > 0");
}
inline void CheckNonNegative(std::string_view where, std::string_view field, double v) {
  if (!(std::isfinite(v) && v >= 0.0)) Fail(where, field, fmt::format("{}", v), "finite and >= 0");
}
inline void CheckRange(std::string_view where, std::string_view field, double v, double lo,
                       double hi) {
  if (!(v >= lo && v <= hi)) Fail(where, field, fmt::format("{}", v), fmt::format("in [{}, {}]", lo, hi));
}
inline void CheckIntRange(std::string_view where, std::string_view field, int64_t v, int64_t lo,
                          int64_t hi) {
  if (v < lo || v > hi) Fail(where, field, fmt::format("{}", v), fmt::format("an integer in [{}, {}]", lo, hi));
}

}  // namespace shoal::osc::internal
