#include "render/quantity.h"

#include <array>

#include "common/error.h"

namespace shoal::render {
namespace {

const std::array<QuantityInfo, 6>& Table() {
  static const std::array<QuantityInfo, 6> table = {{
      {"phi", "φ", "V", "potential", true, ScaleKind::kSymLog, ColormapKind::kDiverging},
      {"E", "|E|", "V/m", "field magnitude", false, ScaleKind::kLog, ColormapKind::kViridis},
      {"J", "|J|", "A/m²", "current density", false, ScaleKind::kLog, ColormapKind::kViridis},
      {"dphi", "Δφ", "V", "potential change (obstacle − none)", true, ScaleKind::kSymLog,
       ColormapKind::kDiverging},
      {"dE", "Δ|E|", "V/m", "field change (obstacle − none)", true, ScaleKind::kSymLog,
       ColormapKind::kDiverging},
      {"dJ", "Δ|J|", "A/m²", "current density change (obstacle − none)", true,
       ScaleKind::kSymLog, ColormapKind::kDiverging},
  }};
  return table;
}

}  // namespace

const QuantityInfo& Info(Quantity q) { return Table()[static_cast<size_t>(q)]; }

std::string ToString(Quantity q) { return Info(q).name; }

Quantity ParseQuantity(std::string_view name) {
  std::string allowed;
  for (size_t i = 0; i < Table().size(); ++i) {
    if (Table()[i].name == name) return static_cast<Quantity>(i);
    allowed += (i ? ", " : "") + Table()[i].name;
  }
  throw InputError("quantity '" + std::string(name) + "': unknown; allowed: " + allowed);
}

}  // namespace shoal::render
