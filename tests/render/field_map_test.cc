#include "render/field_map.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>

#include "common/error.h"
#include "render/png_io.h"
#include "tests/render/test_support.h"

namespace shoal::render {
namespace {

using ::testing::HasSubstr;
using testing::ChannelDiff;
using testing::FindPixels;
using testing::SharedRenderer;

// A tank of 1 x 0.5 m with an nx x ny grid whose cell values are f(u, v) at the cell centres.
template <typename F>
ScalarField2D Field(int nx, int ny, F f) {
  ScalarField2D s{nx, ny, 0.0, 0.0, 1.0 / nx, 0.5 / ny, {}};
  s.values.resize(static_cast<size_t>(nx * ny));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) s.at(i, j) = f((i + 0.5) * s.dx, (j + 0.5) * s.dy);
  return s;
}

SliceScene Tank() {
  SliceScene s;
  s.name = "test_tank";
  s.time = 0.5;
  s.tank_lo = {0, 0};
  s.tank_hi = {1, 0.5};
  return s;
}

FieldMapOptions Plain() {
  FieldMapOptions o;
  o.width = 640;
  o.height = 400;
  o.isolines = false;
  o.axes = false;
  o.scale_bar = false;
  o.smooth = false;
  return o;
}

// Colour-map colours are reproduced within 8-bit rounding of texture interpolation.
constexpr int kColorTol = 2;

TEST(FieldMap, KnownValuesGetTheColourMapColourAtTheirPixels) {
  // Three vertical bands 0, 1, 2 V/m on a linear 0..2 scale: viridis(0), viridis(0.5),
  // viridis(1) as published by matplotlib (#440154, #21918c, #fde725).
  const ScalarField2D f = Field(60, 30, [](double u, double) { return u < 1.0 / 3 ? 0.0 : u < 2.0 / 3 ? 1.0 : 2.0; });
  FieldMapOptions o = Plain();
  o.quantity = Quantity::kFieldMagnitude;
  o.scale = ScaleKind::kLinear;
  o.vmin = 0;
  o.vmax = 2;
  const Image img = RenderFieldMap(SharedRenderer(), f, Tank(), o);
  const Rgba8 low{0x44, 0x01, 0x54, 255}, mid{0x21, 0x91, 0x8c, 255}, high{0xfd, 0xe7, 0x25, 255};
  auto near = [](Rgba8 want) { return [want](Rgba8 c) { return ChannelDiff(c, want) <= 3; }; };
  // The colour bar also shows these colours: search left of it.
  const int bar = static_cast<int>(ComputeFieldMapLayout(f, o).bar_x0) - 1;
  const auto a = FindPixels(img, near(low), 0, 0, bar);
  const auto b = FindPixels(img, near(mid), 0, 0, bar);
  const auto c = FindPixels(img, near(high), 0, 0, bar);
  ASSERT_GT(a.count, 1000);
  ASSERT_GT(b.count, 1000);
  ASSERT_GT(c.count, 1000);
  // Bands side by side, each a third of the domain, the domain twice as wide as high.
  const double width = c.x1 - a.x0 + 1, height = a.y1 - a.y0 + 1;
  EXPECT_NEAR(width / height, 2.0, 0.03);
  EXPECT_NEAR(b.x0 - a.x0, width / 3, 2.0);
  EXPECT_NEAR(c.x0 - a.x0, 2 * width / 3, 2.0);
  // Band centres have exactly the colour-map colours.
  const int y = (a.y0 + a.y1) / 2;
  EXPECT_LE(ChannelDiff(img.At(static_cast<int>(a.x0 + width / 6), y), low), kColorTol);
  EXPECT_LE(ChannelDiff(img.At(static_cast<int>(a.x0 + width / 2), y), mid), kColorTol);
  EXPECT_LE(ChannelDiff(img.At(static_cast<int>(a.x0 + 5 * width / 6), y), high), kColorTol);
}

TEST(FieldMap, ElectrodeMarkersSitAtTheirWorldPositions) {
  const ScalarField2D f = Field(40, 20, [](double, double) { return 1.0; });
  FieldMapOptions o = Plain();
  o.quantity = Quantity::kFieldMagnitude;
  o.scale = ScaleKind::kLinear;
  o.vmin = 0;
  o.vmax = 2;
  SliceScene s = Tank();
  s.electrodes = {{{0.25, 0.125}, +1, "D1"}, {{0.8, 0.4}, -1, "D1"}};
  const Image img = RenderFieldMap(SharedRenderer(), f, s, o);
  // Domain = the uniform-colour region (minus the ~1 px the tank outline covers).
  const Rgba8 mid{0x21, 0x91, 0x8c, 255};
  const int bar = static_cast<int>(ComputeFieldMapLayout(f, o).bar_x0) - 1;  // search left of the bar
  const auto dom = FindPixels(img, [&](Rgba8 c) { return ChannelDiff(c, mid) <= 3; }, 0, 0, bar);
  ASSERT_GT(dom.count, 10000);
  const double x0 = dom.x0 - 1, x1 = dom.x1 + 2, y0 = dom.y0 - 1, y1 = dom.y1 + 2;  // pixel edges
  auto px = [&](double u, double v) { return std::pair{x0 + u * (x1 - x0), y1 - v / 0.5 * (y1 - y0)}; };
  const auto red = FindPixels(img, [](Rgba8 c) { return c.r > 150 && c.g < 90 && c.b < 90; }, 0, 0, bar);
  const auto blue = FindPixels(img, [](Rgba8 c) { return c.b > 130 && c.g < 100 && c.r < 60; }, 0, 0, bar);
  ASSERT_GT(red.count, 20);
  ASSERT_GT(blue.count, 20);
  constexpr double kPosTol = 1.5;  // px: outline estimate of the domain edge +-1 px
  const auto [rx, ry] = px(0.25, 0.125);
  EXPECT_NEAR(red.cx, rx, kPosTol);
  EXPECT_NEAR(red.cy, ry, kPosTol);
  const auto [bx, by] = px(0.8, 0.4);
  EXPECT_NEAR(blue.cx, bx, kPosTol);
  EXPECT_NEAR(blue.cy, by, kPosTol);
}

TEST(FieldMap, IsolinesPassWhereTheAnalyticFieldCrossesTheirLevel) {
  // phi = 0.2 + 0.6 (u + v): levels 0.3 ... 0.7 (linear 0..1 scale, step 0.1) are the lines
  // u + v = (L - 0.2) / 0.6.
  const ScalarField2D f = Field(100, 50, [](double u, double v) { return 0.2 + 0.6 * (u + v); });
  FieldMapOptions o = Plain();
  o.scale = ScaleKind::kLinear;
  o.vmin = 0;
  o.vmax = 1;
  o.colormap = ColormapKind::kViridis;
  o.smooth = true;
  const Image without = RenderFieldMap(SharedRenderer(), f, Tank(), o);
  o.isolines = true;
  const Image with = RenderFieldMap(SharedRenderer(), f, Tank(), o);
  const FieldMapLayout L = ComputeFieldMapLayout(f, o);
  // The layout's plot rectangle is where the field was painted (checked against pixels).
  {
    const int cx = static_cast<int>(L.plot_x0) + 8, cy = static_cast<int>(L.plot_y1) - 9;
    const double u = (cx + 0.5 - L.plot_x0) / (L.plot_x1 - L.plot_x0) * 1.0;
    const double v = (L.plot_y1 - cy - 0.5) / (L.plot_y1 - L.plot_y0) * 0.5;
    EXPECT_LE(ChannelDiff(without.At(cx, cy), MapColor(ColormapKind::kViridis, 0.2 + 0.6 * (u + v))), 3);
  }
  const std::vector<double> levels = {0.3, 0.4, 0.5, 0.6, 0.7};
  constexpr double kLineTol = 1.5;  // px: 0.9 px line, anti-aliased
  int checked = 0;
  for (int row = static_cast<int>(L.plot_y0) + 20; row < L.plot_y1 - 20; row += 37) {
    const double v = L.v1 - (row + 0.5 - L.plot_y0) / (L.plot_y1 - L.plot_y0) * (L.v1 - L.v0);
    // Darkened pixels along the row, grouped into runs.
    std::vector<double> centres;
    int run_start = -1;
    double wsum = 0, wx = 0;
    for (int x = static_cast<int>(L.plot_x0) + 3; x < L.plot_x1 - 3; ++x) {
      const int d = ChannelDiff(with.At(x, row), without.At(x, row));
      if (d > 20) {
        if (run_start < 0) run_start = x, wsum = 0, wx = 0;
        wsum += d;
        wx += d * (x + 0.5);
      } else if (run_start >= 0) {
        centres.push_back(wx / wsum);
        run_start = -1;
      }
    }
    for (double level : levels) {
      const double u = (level - 0.2) / 0.6 - v;
      if (u < 0.02 || u > 0.98) continue;
      const double want = L.ToPixel(u, v).x;
      double best = 1e9;
      for (double c : centres) best = std::min(best, std::fabs(c - want));
      EXPECT_LT(best, kLineTol) << "level " << level << " row " << row;
      ++checked;
    }
  }
  EXPECT_GE(checked, 10);
}

TEST(FieldMap, DifferenceMapCentresDivergingColoursAtZero) {
  // With obstacle minus without: left half -0.1 V, right half +0.4 V. The fitted scale is
  // symmetric, so the -0.1 side is light blue, +0.4 dark red, and a zero band is RdBu's white.
  const ScalarField2D with = Field(60, 30, [](double u, double) { return u < 0.4 ? -0.1 : u < 0.6 ? 0.0 : 0.4; });
  const ScalarField2D without = Field(60, 30, [](double, double) { return 0.0; });
  FieldMapOptions o = Plain();
  o.quantity = Quantity::kPotentialDiff;
  const Image img = RenderFieldMap(SharedRenderer(), Difference(with, without), Tank(), o);
  const FieldMapLayout L = ComputeFieldMapLayout(with, o);
  const int y = static_cast<int>(0.5 * (L.plot_y0 + L.plot_y1));
  auto at = [&](double u) { return img.At(static_cast<int>(L.ToPixel(u, 0.25).x), y); };
  EXPECT_LE(ChannelDiff(at(0.5), Rgba8{0xf7, 0xf7, 0xf7, 255}), kColorTol);
  const Rgba8 neg = at(0.2), pos = at(0.8);
  EXPECT_GT(neg.b, neg.r);
  EXPECT_GT(pos.r, pos.b);
  // Equal magnitudes would be equally far from white: |+0.4| > |-0.1| gives the darker colour.
  EXPECT_LT(pos.g, neg.g);
}

TEST(FieldMap, FieldLinesOfUniformFieldRunStraightDownTheGradient) {
  // phi = u: E = -x. Lines from the "+" electrode at (0.7, 0.25) run left, parallel to the
  // u axis; nothing is drawn right of the seed circle.
  const ScalarField2D f = Field(100, 50, [](double u, double) { return u; });
  FieldMapOptions o = Plain();
  o.scale = ScaleKind::kLinear;
  o.vmin = 0;
  o.vmax = 1;
  o.colormap = ColormapKind::kViridis;
  SliceScene s = Tank();
  s.electrodes = {{{0.7, 0.25}, +1, ""}};
  const Image without = RenderFieldMap(SharedRenderer(), f, s, o);
  o.field_lines = true;
  o.lines_per_electrode = 8;
  const Image with = RenderFieldMap(SharedRenderer(), f, s, o);
  const FieldMapLayout L = ComputeFieldMapLayout(f, o);
  const Vec2 e = L.ToPixel(0.7, 0.25);
  const double seed_px = 1.5 * 0.01 * (L.plot_x1 - L.plot_x0) + 14;  // seed circle + marker
  int left = 0, right = 0;
  for (int y = static_cast<int>(L.plot_y0) + 4; y < L.plot_y1 - 4; ++y) {
    for (int x = static_cast<int>(L.plot_x0) + 4; x < L.plot_x1 - 4; ++x) {
      if (ChannelDiff(with.At(x, y), without.At(x, y)) <= 40) continue;
      (x < e.x ? left : right) += 1;
      // Every changed pixel left of the electrode lies on one of the 8 seed rows (+-2 px).
      if (x < e.x - seed_px) {
        double best = 1e9;
        for (int k = 0; k < 8; ++k) {
          const double th = 2 * std::numbers::pi * (k + 0.5) / 8;
          best = std::min(best, std::fabs(y + 0.5 - L.ToPixel(0, 0.25 + 0.015 * std::sin(th)).y));
        }
        EXPECT_LT(best, 2.0) << "pixel " << x << "," << y;
      }
      if (x > e.x + seed_px) ADD_FAILURE() << "line right of the electrode at " << x << "," << y;
    }
  }
  EXPECT_GT(left, 500);
}

TEST(FieldMap, TitleAndColourBarLabelsAreNotEmpty) {
  const ScalarField2D f = Field(30, 15, [](double u, double) { return u - 0.5; });
  FieldMapOptions o = Plain();
  o.title = "Title under test";
  const Image img = RenderFieldMap(SharedRenderer(), f, Tank(), o);
  const FieldMapLayout L = ComputeFieldMapLayout(f, o);
  auto ink = [](Rgba8 c) { return c.r < 100 && c.g < 100 && c.b < 100; };
  const auto title = FindPixels(img, ink, 0, 0, img.width, static_cast<int>(L.plot_y0) - 2);
  ASSERT_GT(title.count, 150);
  const double measured = SharedRenderer().font().Measure(o.title, L.title_px).width;
  EXPECT_NEAR(title.x1 - title.x0 + 1, measured, 4.0);
  const auto labels = FindPixels(img, ink, static_cast<int>(L.bar_x1) + 2, static_cast<int>(L.bar_y0),
                                 img.width, static_cast<int>(L.bar_y1));
  EXPECT_GT(labels.count, 100);
}

TEST(FieldMap, RenderingTwiceGivesIdenticalBytes) {
  const ScalarField2D f = Field(50, 25, [](double u, double v) { return std::sin(6 * u) * std::cos(5 * v); });
  FieldMapOptions o;
  o.width = 400;
  o.height = 260;
  o.arrows = true;
  SliceScene s = Tank();
  s.electrodes = {{{0.3, 0.25}, +1, "D1"}, {{0.4, 0.25}, -1, "D1"}};
  s.bodies = {{"rock", BodyKind::kObstacle, {{0.6, 0.1}, {0.8, 0.1}, {0.8, 0.3}, {0.6, 0.3}}}};
  const std::string a = EncodePng(RenderFieldMap(SharedRenderer(), f, s, o), FieldMapMetadata(s, o));
  const std::string b = EncodePng(RenderFieldMap(SharedRenderer(), f, s, o), FieldMapMetadata(s, o));
  EXPECT_EQ(a, b);
  Renderer other;  // a fresh context renders the same bytes
  const std::string c = EncodePng(RenderFieldMap(other, f, s, o), FieldMapMetadata(s, o));
  EXPECT_EQ(a, c);
}

// The golden picture: a dipole with an AUV and a hatched obstacle, every layer on.
Image GoldenMap() {
  const ScalarField2D f = Field(64, 32, [](double u, double v) {
    auto r = [&](double x, double y) { return std::sqrt((u - x) * (u - x) + (v - y) * (v - y) + 4e-4); };
    return 0.01 * (1 / r(0.35, 0.25) - 1 / r(0.55, 0.25));
  });
  SliceScene s = Tank();
  s.name = "golden";
  s.electrodes = {{{0.35, 0.25}, +1, "D1"}, {{0.55, 0.25}, -1, "D1"}};
  s.bodies = {{"auv", BodyKind::kAuv, {{0.3, 0.23}, {0.6, 0.23}, {0.6, 0.27}, {0.3, 0.27}}},
              {"rock", BodyKind::kObstacle, {{0.75, 0.05}, {0.9, 0.1}, {0.85, 0.2}, {0.72, 0.15}}}};
  FieldMapOptions o;
  o.width = 360;
  o.height = 220;
  o.arrows = true;
  o.arrow_spacing = 24;
  return RenderFieldMap(SharedRenderer(), f, s, o);
}

TEST(FieldMap, SmallMapMatchesGoldenImage) {
  const std::filesystem::path golden = "tests/render/golden/field_map_small.png";
  const Image img = GoldenMap();
  if (std::getenv("SHOAL_UPDATE_GOLDEN") != nullptr) {
    WritePng(golden, img, {}, PngEncodeOptions{9});
    GTEST_SKIP() << "golden image regenerated: " << golden;
  }
  const Image want = ReadPng(golden).image;
  ASSERT_EQ(img.width, want.width);
  ASSERT_EQ(img.height, want.height);
  // Tolerance for Mesa/LLVM versions: anti-aliased edges may move by a sample.
  constexpr int kPixelTol = 24;           // per channel
  constexpr double kMaxBadFraction = 0.003;  // of all pixels
  int bad = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) bad += ChannelDiff(img.At(x, y), want.At(x, y)) > kPixelTol;
  EXPECT_LE(bad, kMaxBadFraction * img.width * img.height) << bad << " pixels differ";
}

TEST(FieldMap, PngCarriesSceneTimeQuantityAndVersion) {
  const ScalarField2D f = Field(20, 10, [](double u, double) { return u; });
  FieldMapOptions o = Plain();
  o.quantity = Quantity::kCurrentDensity;
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "shoal_render_meta.png";
  WriteFieldMapPng(SharedRenderer(), path, f, Tank(), o);
  const DecodedPng png = ReadPng(path);
  EXPECT_EQ(png.metadata.at("scene"), "test_tank");
  EXPECT_EQ(png.metadata.at("time"), "0.5 s");
  EXPECT_EQ(png.metadata.at("quantity"), "J");
  EXPECT_FALSE(png.metadata.at("shoal-version").empty());
  EXPECT_EQ(png.image.width, 640);
  std::filesystem::remove(path);
}

TEST(FieldMap, UnknownQuantityNamesTheAllowedOnes) {
  try {
    ParseQuantity("psi");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("quantity 'psi': unknown; allowed: phi, E, J, dphi, dE, dJ"));
  }
}

TEST(FieldMap, UnwritableOutputPathIsReported) {
  const ScalarField2D f = Field(20, 10, [](double u, double) { return u; });
  try {
    WriteFieldMapPng(SharedRenderer(), "/proc/shoal/none/map.png", f, Tank(), Plain());
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/proc/shoal/none/map.png"));
  }
}

TEST(FieldMap, MissingFontNamesTheDebianPackage) {
  try {
    Renderer r(RendererOptions{"/nonexistent/fonts/DejaVuSans.ttf", 4});
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/fonts/DejaVuSans.ttf"));
    EXPECT_THAT(e.what(), HasSubstr("fonts-dejavu-core"));
  }
}

TEST(FieldMap, BadOptionsAreRejected) {
  const ScalarField2D f = Field(20, 10, [](double u, double) { return u; });
  FieldMapOptions o = Plain();
  o.vmin = 1;  // without vmax
  EXPECT_THROW(RenderFieldMap(SharedRenderer(), f, Tank(), o), InputError);
  FieldMapOptions tiny = Plain();
  tiny.width = 50;
  EXPECT_THROW(RenderFieldMap(SharedRenderer(), f, Tank(), tiny), InputError);
  FieldMapOptions arrows = Plain();
  arrows.quantity = Quantity::kFieldMagnitude;
  arrows.arrows = true;  // |E| cannot derive E itself
  EXPECT_THROW(RenderFieldMap(SharedRenderer(), f, Tank(), arrows), InputError);
}

}  // namespace
}  // namespace shoal::render
