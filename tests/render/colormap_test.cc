#include "render/colormap.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.h"

namespace shoal::render {
namespace {

// matplotlib's published viridis colours (matplotlib.cm.viridis(x), as hex): independent of
// our table loading and interpolation.
constexpr int kHexTol = 1;  // 8-bit rounding of the float table

void ExpectColor(Rgba8 c, uint32_t hex, int tol) {
  EXPECT_NEAR(c.r, (hex >> 16) & 0xff, tol);
  EXPECT_NEAR(c.g, (hex >> 8) & 0xff, tol);
  EXPECT_NEAR(c.b, hex & 0xff, tol);
}

TEST(Colormap, ViridisEndsMatchMatplotlib) {
  ExpectColor(MapColor(ColormapKind::kViridis, 0.0), 0x440154, kHexTol);
  ExpectColor(MapColor(ColormapKind::kViridis, 1.0), 0xfde725, kHexTol);
}

TEST(Colormap, ViridisMiddleMatchesMatplotlib) {
  // matplotlib viridis(0.5) = #21918c (entry 128); our 0.5 lies between entries 127 and 128.
  ExpectColor(MapColor(ColormapKind::kViridis, 0.5), 0x21918c, 1);
}

TEST(Colormap, ViridisLuminanceIncreasesMonotonically) {
  double prev = -1;
  for (int i = 0; i <= 100; ++i) {
    const Rgba8 c = MapColor(ColormapKind::kViridis, i / 100.0);
    const double y = 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;  // Rec. 709 luma
    EXPECT_GT(y, prev - 0.5) << "at t = " << i / 100.0;
    prev = y;
  }
}

TEST(Colormap, DivergingIsWhiteAtCentreBlueBelowRedAbove) {
  ExpectColor(MapColor(ColormapKind::kDiverging, 0.5), 0xf7f7f7, 1);  // ColorBrewer RdBu middle
  ExpectColor(MapColor(ColormapKind::kDiverging, 0.0), 0x053061, 1);
  ExpectColor(MapColor(ColormapKind::kDiverging, 1.0), 0x67001f, 1);
  const Rgba8 low = MapColor(ColormapKind::kDiverging, 0.25);
  const Rgba8 high = MapColor(ColormapKind::kDiverging, 0.75);
  EXPECT_GT(low.b, low.r);
  EXPECT_GT(high.r, high.b);
}

TEST(Colormap, ClampsOutOfRangeAndNaN) {
  EXPECT_EQ(MapColor(ColormapKind::kViridis, -3.0), MapColor(ColormapKind::kViridis, 0.0));
  EXPECT_EQ(MapColor(ColormapKind::kViridis, 7.0), MapColor(ColormapKind::kViridis, 1.0));
  EXPECT_EQ(MapColor(ColormapKind::kViridis, std::nan("")), MapColor(ColormapKind::kViridis, 0.0));
}

TEST(Colormap, UnknownNameIsRejectedWithAllowedNames) {
  try {
    ParseColormapKind("jet");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("'jet'"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("viridis, diverging"));
  }
}

}  // namespace
}  // namespace shoal::render
