#include "field/electrode.h"

#include <fmt/format.h>

#include <cmath>

namespace shoal::field {

void ValidateElectrode(const Electrode& e) {
  if (!e.p_W.allFinite()) {
    throw InputError(e.where, fmt::format("electrode '{}': position must be finite", e.name));
  }
  if (!std::isfinite(e.radius) || e.radius <= 0) {
    throw InputError(e.where, fmt::format("electrode '{}': radius = {} m; must be > 0 and finite",
                                          e.name, e.radius));
  }
  if (!std::isfinite(e.contact_resistance) || e.contact_resistance < 0) {
    throw InputError(
        e.where, fmt::format("electrode '{}': contact_resistance = {} ohm; must be >= 0", e.name,
                             e.contact_resistance));
  }
}

}  // namespace shoal::field
