#include "tests/render/test_support.h"

#include <algorithm>
#include <cstdlib>

namespace shoal::render::testing {

Renderer& SharedRenderer() {
  static Renderer* renderer = new Renderer();  // lives until exit (GL teardown order)
  return *renderer;
}

int ChannelDiff(Rgba8 a, Rgba8 b) {
  return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
}

PixelRegion FindPixels(const Image& img, const std::function<bool(Rgba8)>& pred, int x0, int y0,
                       int x1, int y1) {
  if (x1 < 0) x1 = img.width;
  if (y1 < 0) y1 = img.height;
  PixelRegion r;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      if (!pred(img.At(x, y))) continue;
      ++r.count;
      r.x0 = std::min(r.x0, x);
      r.y0 = std::min(r.y0, y);
      r.x1 = std::max(r.x1, x);
      r.y1 = std::max(r.y1, y);
      r.cx += x + 0.5;
      r.cy += y + 0.5;
    }
  }
  if (r.count > 0) {
    r.cx /= r.count;
    r.cy /= r.count;
  }
  return r;
}

}  // namespace shoal::render::testing
