#include "render/image.h"

#include <string>

#include "common/error.h"

namespace shoal::render {

Rgba8 Image::At(int x, int y) const {
  SHOAL_CHECK(x >= 0 && x < width && y >= 0 && y < height) << "pixel " << x << "," << y;
  const size_t i = (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) * 4;
  return {pixels[i], pixels[i + 1], pixels[i + 2], pixels[i + 3]};
}

void Image::Set(int x, int y, Rgba8 v) {
  SHOAL_CHECK(x >= 0 && x < width && y >= 0 && y < height) << "pixel " << x << "," << y;
  const size_t i = (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) * 4;
  pixels[i] = v.r;
  pixels[i + 1] = v.g;
  pixels[i + 2] = v.b;
  pixels[i + 3] = v.a;
}

Image MakeImage(int width, int height, Rgba8 fill) {
  constexpr int kMaxSide = 16384;  // GL_MAX_RENDERBUFFER_SIZE of llvmpipe
  if (width < 1 || height < 1 || width > kMaxSide || height > kMaxSide) {
    throw InputError("image size " + std::to_string(width) + "x" + std::to_string(height) +
                     ": each side must be in [1, " + std::to_string(kMaxSide) + "] pixels");
  }
  Image img;
  img.width = width;
  img.height = height;
  img.pixels.resize(static_cast<size_t>(width) * static_cast<size_t>(height) * 4);
  for (size_t i = 0; i < img.pixels.size(); i += 4) {
    img.pixels[i] = fill.r;
    img.pixels[i + 1] = fill.g;
    img.pixels[i + 2] = fill.b;
    img.pixels[i + 3] = fill.a;
  }
  return img;
}

}  // namespace shoal::render
