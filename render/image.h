#pragma once
/// An 8-bit RGBA raster image, rows stored top to bottom (row 0 is the top of the picture,
/// as in PNG; the GL read-back is flipped into this order by the context).

#include <cstdint>
#include <vector>

namespace shoal::render {

/// One pixel, 8 bits per channel, non-premultiplied sRGB values.
struct Rgba8 {
  uint8_t r = 0, g = 0, b = 0, a = 255;
  friend bool operator==(const Rgba8&, const Rgba8&) = default;
};

/// A width x height RGBA image; `pixels` holds width*height*4 bytes, row-major, top row first.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> pixels;

  /// Pixel at column x (0 = left) and row y (0 = top). Requires 0 <= x < width, 0 <= y < height.
  Rgba8 At(int x, int y) const;
  /// Sets the pixel at column x, row y (same bounds as At).
  void Set(int x, int y, Rgba8 value);
};

/// A blank image of the given size filled with `fill`. Throws InputError for sizes < 1 or
/// > 16384.
Image MakeImage(int width, int height, Rgba8 fill = {255, 255, 255, 255});

}  // namespace shoal::render
