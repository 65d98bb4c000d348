#pragma once
// Helpers shared by the render tests: one Renderer per test binary, pixel utilities.
#include <functional>

#include "render/image.h"
#include "render/renderer.h"

namespace shoal::render::testing {

// One Renderer for the whole test binary (creating a GL context costs ~40 ms).
Renderer& SharedRenderer();

// Largest channel difference between two pixels.
int ChannelDiff(Rgba8 a, Rgba8 b);

// Bounding box and centroid of the pixels for which `pred` holds.
struct PixelRegion {
  int count = 0;
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
  double cx = 0, cy = 0;
};
PixelRegion FindPixels(const Image& img, const std::function<bool(Rgba8)>& pred, int x0 = 0,
                       int y0 = 0, int x1 = -1, int y1 = -1);

}  // namespace shoal::render::testing
