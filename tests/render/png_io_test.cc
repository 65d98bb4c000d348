#include "render/png_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.h"
#include "common/version.h"

namespace shoal::render {
namespace {

Image Pattern(int w, int h, bool transparent) {
  Image img = MakeImage(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      img.Set(x, y, {static_cast<uint8_t>(x * 7), static_cast<uint8_t>(y * 11),
                     static_cast<uint8_t>((x + y) * 3), static_cast<uint8_t>(transparent ? x * 5 : 255)});
  return img;
}

TEST(Png, RoundTripKeepsPixelsAndMetadata) {
  for (bool transparent : {false, true}) {
    const Image img = Pattern(37, 21, transparent);
    const PngMetadata meta = MakePngMetadata("mirror", 1.5, "phi");
    const DecodedPng back = DecodePng(EncodePng(img, meta));
    EXPECT_EQ(back.image.width, 37);
    EXPECT_EQ(back.image.height, 21);
    EXPECT_EQ(back.image.pixels, img.pixels);
    EXPECT_EQ(back.metadata.at("scene"), "mirror");
    EXPECT_EQ(back.metadata.at("time"), "1.5 s");
    EXPECT_EQ(back.metadata.at("quantity"), "phi");
    EXPECT_EQ(back.metadata.at("shoal-version"), kVersion);
  }
}

TEST(Png, RowZeroIsTheTopOfThePicture) {
  // The PNG's first row is our row 0: a red top row stays on top after a round trip.
  Image img = MakeImage(4, 3, {0, 0, 255, 255});
  for (int x = 0; x < 4; ++x) img.Set(x, 0, {255, 0, 0, 255});
  const Image back = DecodePng(EncodePng(img)).image;
  EXPECT_EQ(back.At(2, 0), (Rgba8{255, 0, 0, 255}));
  EXPECT_EQ(back.At(2, 2), (Rgba8{0, 0, 255, 255}));
}

TEST(Png, UnwritablePathIsReportedWithPath) {
  const Image img = MakeImage(2, 2);
  try {
    WritePng("/proc/shoal-no-such-dir/map.png", img);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("/proc/shoal-no-such-dir/map.png"));
  }
}

TEST(Png, GarbageIsNotDecoded) {
  EXPECT_THROW(DecodePng("definitely not a png"), InputError);
  std::string truncated = EncodePng(Pattern(8, 8, false));
  truncated.resize(truncated.size() / 2);
  EXPECT_THROW(DecodePng(truncated), InputError);
}

TEST(Png, BadCompressionLevelIsRejected) {
  EXPECT_THROW(EncodePng(MakeImage(2, 2), {}, PngEncodeOptions{12}), InputError);
}

}  // namespace
}  // namespace shoal::render
