#pragma once
/// Parsing enum names with an error that lists the allowed names.

#include <string>
#include <string_view>
#include <utility>

#include <fmt/format.h>

#include "common/error.h"

namespace shoal::osc::internal {

/// Returns the enum whose ToString equals `name`, else throws InputError naming the value and
/// the allowed names. `what` names the parameter ("map", "coupling", ...).
template <typename E, size_t N>
E ParseEnum(std::string_view what, std::string_view name, const E (&all)[N],
            std::string_view (*to_string)(E)) {
  std::string allowed;
  for (E e : all) {
    if (to_string(e) == name) return e;
    if (!allowed.empty()) allowed += ", ";
    allowed += std::string(to_string(e));
  }
  throw InputError(fmt::format("{} = '{}'; must be one of: {}", what, name, allowed));
}

}  // namespace shoal::osc::internal
