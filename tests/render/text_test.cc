#include <gtest/gtest.h>

#include "render/canvas.h"
#include "tests/render/test_support.h"

namespace shoal::render {
namespace {

using testing::FindPixels;
using testing::SharedRenderer;

auto Ink() {
  return [](Rgba8 c) { return c.r < 128; };
}

TEST(Text, InkCoversTheMeasuredExtent) {
  Canvas c(SharedRenderer(), 300, 80);
  c.Text(20, 50, "Hello, shoal", 24, {0, 0, 0, 1});
  const Image img = c.Finish();
  const auto ink = FindPixels(img, Ink());
  ASSERT_GT(ink.count, 200);
  const TextExtent e = SharedRenderer().font().Measure("Hello, shoal", 24);
  // Ink spans the advance width minus the side bearings of 'H' and 'l' (a few px).
  EXPECT_NEAR(ink.x1 - ink.x0 + 1, e.width, 5.0);
  EXPECT_GE(ink.x0, 20);
  EXPECT_LE(ink.y1, 50 + e.descent + 1);  // nothing below the descender
  EXPECT_GE(ink.y0, 50 - e.ascent - 1);   // nothing above the ascender
}

TEST(Text, EmptyStringDrawsNothing) {
  Canvas c(SharedRenderer(), 100, 40);
  c.Text(10, 30, "", 20, {0, 0, 0, 1});
  EXPECT_EQ(FindPixels(c.Finish(), Ink()).count, 0);
}

TEST(Text, RotatedTextRunsUpwards) {
  Canvas c(SharedRenderer(), 80, 300);
  c.Text(40, 150, "vertical label", 20, {0, 0, 0, 1}, HAlign::kCenter, VAlign::kMiddle, true);
  const auto ink = FindPixels(c.Finish(), Ink());
  ASSERT_GT(ink.count, 100);
  const double w = SharedRenderer().font().Measure("vertical label", 20).width;
  EXPECT_NEAR(ink.y1 - ink.y0 + 1, w, 5.0);
  EXPECT_LT(ink.x1 - ink.x0 + 1, 26);
  EXPECT_NEAR(ink.cy, 150, 6.0);  // centred on the anchor
}

TEST(Text, GreekAndSuperscriptGlyphsHaveInk) {
  for (const char* s : {"φ", "Δ", "²", "⁻", "Ω", "μ"}) {
    Canvas c(SharedRenderer(), 60, 60);
    c.Text(10, 40, s, 28, {0, 0, 0, 1});
    EXPECT_GT(FindPixels(c.Finish(), Ink()).count, 5) << s;
  }
}

}  // namespace
}  // namespace shoal::render
