#pragma once
// Raw colour-map tables (floats in [0, 1]).
#include <array>

namespace shoal::render::internal {
/// matplotlib's viridis, 256 sRGB entries (CC0).
extern const std::array<std::array<float, 3>, 256> kViridisTable;
}  // namespace shoal::render::internal
