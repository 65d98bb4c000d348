#pragma once
/// Colour maps: viridis (perceptually uniform, for magnitudes) and a diverging blue-white-red
/// map centred at t = 0.5 (for signed quantities: phi and differences).

#include <array>
#include <string>
#include <string_view>

#include "render/image.h"

namespace shoal::render {

/// Which colour map.
enum class ColormapKind {
  kViridis,    ///< matplotlib's viridis (van der Walt & Smith 2015), 256 entries
  kDiverging,  ///< ColorBrewer RdBu (reversed: blue < 0.5 < red), white-ish at 0.5
};

/// "viridis" / "diverging".
std::string ToString(ColormapKind kind);
/// Parses "viridis" or "diverging"; throws InputError naming the value and the allowed names.
ColormapKind ParseColormapKind(std::string_view name);

/// The 256-entry lookup table of a colour map (8-bit sRGB, alpha 255). Entry i is the colour
/// at t = i / 255.
const std::array<Rgba8, 256>& ColormapTable(ColormapKind kind);

/// Colour at t in [0, 1] (clamped; NaN maps to 0), interpolated linearly between table entries
/// exactly as the GPU samples the table texture.
Rgba8 MapColor(ColormapKind kind, double t);

}  // namespace shoal::render
