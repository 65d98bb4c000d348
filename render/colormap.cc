#include "render/colormap.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "render/internal/colormap_tables.h"

namespace shoal::render {
namespace {

uint8_t ToByte(double v) {
  return static_cast<uint8_t>(std::clamp(std::lround(v * 255.0), 0L, 255L));
}

std::array<Rgba8, 256> BuildViridis() {
  std::array<Rgba8, 256> t{};
  for (size_t i = 0; i < 256; ++i) {
    const auto& c = internal::kViridisTable[i];
    t[i] = {ToByte(c[0]), ToByte(c[1]), ToByte(c[2]), 255};
  }
  return t;
}

// ColorBrewer RdBu, 11 classes (Brewer 2002, colorbrewer2.org), listed blue -> red so that
// negative values are blue; the middle entry #f7f7f7 sits at t = 0.5.
std::array<Rgba8, 256> BuildDiverging() {
  static constexpr uint32_t kAnchors[11] = {0x053061, 0x2166ac, 0x4393c3, 0x92c5de,
                                            0xd1e5f0, 0xf7f7f7, 0xfddbc7, 0xf4a582,
                                            0xd6604d, 0xb2182b, 0x67001f};
  std::array<Rgba8, 256> t{};
  for (size_t i = 0; i < 256; ++i) {
    const double s = static_cast<double>(i) / 255.0 * 10.0;
    const int k = std::min(static_cast<int>(s), 9);
    const double f = s - k;
    auto ch = [&](int shift) {
      const double a = (kAnchors[k] >> shift) & 0xff;
      const double b = (kAnchors[k + 1] >> shift) & 0xff;
      return static_cast<uint8_t>(std::lround(a + (b - a) * f));
    };
    t[i] = {ch(16), ch(8), ch(0), 255};
  }
  return t;
}

}  // namespace

std::string ToString(ColormapKind kind) {
  return kind == ColormapKind::kViridis ? "viridis" : "diverging";
}

ColormapKind ParseColormapKind(std::string_view name) {
  if (name == "viridis") return ColormapKind::kViridis;
  if (name == "diverging") return ColormapKind::kDiverging;
  throw InputError("colour map '" + std::string(name) + "': unknown; allowed: viridis, diverging");
}

const std::array<Rgba8, 256>& ColormapTable(ColormapKind kind) {
  static const std::array<Rgba8, 256> viridis = BuildViridis();
  static const std::array<Rgba8, 256> diverging = BuildDiverging();
  return kind == ColormapKind::kViridis ? viridis : diverging;
}

Rgba8 MapColor(ColormapKind kind, double t) {
  if (!(t >= 0.0)) t = 0.0;  // also catches NaN
  if (t > 1.0) t = 1.0;
  const auto& table = ColormapTable(kind);
  const double s = t * 255.0;
  const int i = std::min(static_cast<int>(s), 254);
  const double f = s - i;
  auto lerp = [f](uint8_t a, uint8_t b) {
    return static_cast<uint8_t>(std::lround(a + (static_cast<double>(b) - a) * f));
  };
  const Rgba8 a = table[static_cast<size_t>(i)], b = table[static_cast<size_t>(i) + 1];
  return {lerp(a.r, b.r), lerp(a.g, b.g), lerp(a.b, b.b), 255};
}

}  // namespace shoal::render
