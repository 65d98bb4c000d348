#pragma once
/// The field quantities a map can show, with their symbols, units and default scales.

#include <string>
#include <string_view>

#include "render/color_scale.h"
#include "render/colormap.h"

namespace shoal::render {

/// What a field map shows. The difference quantities are "with obstacle minus without".
enum class Quantity {
  kPotential,          ///< phi [V]
  kFieldMagnitude,     ///< |E| [V/m]
  kCurrentDensity,     ///< |J| [A/m^2]
  kPotentialDiff,      ///< delta phi [V]
  kFieldMagnitudeDiff, ///< delta |E| [V/m]
  kCurrentDensityDiff, ///< delta |J| [A/m^2]
};

/// Display facts of a quantity.
struct QuantityInfo {
  std::string name;     ///< command-line name: phi, E, J, dphi, dE, dJ
  std::string symbol;   ///< "φ", "|E|", "|J|", "Δφ", ...
  std::string unit;     ///< "V", "V/m", "A/m²"
  std::string title;    ///< "potential", "field magnitude", ...
  bool is_signed;       ///< diverging colour map centred at 0
  ScaleKind default_scale;
  ColormapKind colormap;
};

/// The facts of `q`.
const QuantityInfo& Info(Quantity q);
/// The command-line name of `q` (Info(q).name).
std::string ToString(Quantity q);
/// Parses phi, E, J, dphi, dE, dJ; throws InputError naming the value and the allowed names.
Quantity ParseQuantity(std::string_view name);

}  // namespace shoal::render
