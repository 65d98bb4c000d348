#include "render/field_map.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>

#include "common/error.h"
#include "render/color_range.h"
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
  o.legend = false;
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
  const int bar = static_cast<int>(ComputeFieldMapLayout(SharedRenderer(), f, Tank(), o).bar_x0) - 1;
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
  const int bar = static_cast<int>(ComputeFieldMapLayout(SharedRenderer(), f, Tank(), o).bar_x0) - 1;  // search left of the bar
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
  const FieldMapLayout L = ComputeFieldMapLayout(SharedRenderer(), f, Tank(), o);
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
  const FieldMapLayout L = ComputeFieldMapLayout(SharedRenderer(), with, Tank(), o);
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
  const FieldMapLayout L = ComputeFieldMapLayout(SharedRenderer(), f, s, o);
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
  const FieldMapLayout L = ComputeFieldMapLayout(SharedRenderer(), f, Tank(), o);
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


// ---- Layout: the map fills the picture ----

// Rows (or columns) of the picture in which every pixel is background white.
int BlankRows(const Image& img) {
  int n = 0;
  for (int y = 0; y < img.height; ++y) {
    bool blank = true;
    for (int x = 0; x < img.width && blank; ++x) blank = ChannelDiff(img.At(x, y), {255, 255, 255, 255}) <= 2;
    n += blank;
  }
  return n;
}
int BlankColumns(const Image& img) {
  int n = 0;
  for (int x = 0; x < img.width; ++x) {
    bool blank = true;
    for (int y = 0; y < img.height && blank; ++y) blank = ChannelDiff(img.At(x, y), {255, 255, 255, 255}) <= 2;
    n += blank;
  }
  return n;
}

// A tank `w` x `h` m with a smooth signed field and two emitter electrodes.
ScalarField2D TankField(double w, double h) {
  const int nx = static_cast<int>(std::lround(80 * w)), ny = static_cast<int>(std::lround(80 * h));
  ScalarField2D f{nx, ny, 0.0, 0.0, w / nx, h / ny, {}};
  f.values.resize(static_cast<size_t>(nx * ny));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) f.at(i, j) = std::sin(7 * (i + 0.5) / nx) * std::cos(3 * (j + 0.5) / ny) - 0.3;
  return f;
}
SliceScene TankScene(double w, double h) {
  SliceScene s = Tank();
  s.tank_hi = {w, h};
  s.electrodes = {{{0.3 * w, 0.5 * h}, +1, "D1"}, {{0.6 * w, 0.5 * h}, -1, "D1"}};
  return s;
}

// Fixed gaps of the automatic layout: picture edges, title and axis-label spacing (~35 px at
// 800 px wide); everything else is map, text or colour bar.
constexpr int kMaxBlankLines = 45;

TEST(FieldMap, AutomaticHeightLeavesNoBlankMargin) {
  for (double aspect : {1.0, 2.0, 4.0}) {
    const ScalarField2D f = TankField(0.5 * aspect, 0.5);
    FieldMapOptions o;
    o.width = 800;
    const Image img = RenderFieldMap(SharedRenderer(), f, TankScene(0.5 * aspect, 0.5), o);
    EXPECT_EQ(img.width, 800) << "aspect " << aspect;
    EXPECT_LE(BlankRows(img), kMaxBlankLines) << "aspect " << aspect << ", height " << img.height;
    // The plot keeps the tank's aspect.
    const FieldMapLayout L = ComputeFieldMapLayout(SharedRenderer(), f, TankScene(0.5 * aspect, 0.5), o);
    EXPECT_EQ(L.height, img.height);
    EXPECT_NEAR((L.plot_x1 - L.plot_x0) / (L.plot_y1 - L.plot_y0), aspect, 0.01 * aspect);
  }
  // The same 2:1 map in a fixed 800 x 600 picture has a blank band: the check can fail.
  FieldMapOptions fixed;
  fixed.width = 800;
  fixed.height = 600;
  const Image img = RenderFieldMap(SharedRenderer(), TankField(1, 0.5), TankScene(1, 0.5), fixed);
  EXPECT_EQ(img.height, 600);
  EXPECT_GT(BlankRows(img), 3 * kMaxBlankLines);
}

TEST(FieldMap, TallSliceNarrowsThePictureInstead) {
  const ScalarField2D f = TankField(0.25, 0.5);
  FieldMapOptions o;
  o.width = 800;
  const Image img = RenderFieldMap(SharedRenderer(), f, TankScene(0.25, 0.5), o);
  EXPECT_LE(img.height, 800);
  EXPECT_LT(img.width, 800);
  EXPECT_LE(BlankColumns(img), kMaxBlankLines);
  EXPECT_LE(BlankRows(img), kMaxBlankLines);
}

TEST(FieldMap, GivenSizeIsKeptExactly) {
  FieldMapOptions o;
  o.width = 640;
  o.height = 400;
  const Image img = RenderFieldMap(SharedRenderer(), TankField(1, 0.5), TankScene(1, 0.5), o);
  EXPECT_EQ(img.width, 640);
  EXPECT_EQ(img.height, 400);
}

// The axis-label font size of a map `width` px wide with automatic height (render's Style:
// 17 px at 1024 px, scaled, at least 12).
int LabelPx(int width) { return std::clamp(static_cast<int>(std::lround(17 * width / 1024.0)), 12, 68); }

// Dark ink (text, frame) pixels.
bool Dark(Rgba8 c) { return c.r < 110 && c.g < 110 && c.b < 110; }

TEST(FieldMap, YAxisLabelIsWhollyInsideThePicture) {
  // The leftmost ink is the rotated label "y [m]": its vertical extent is the text's measured
  // width, and it does not touch the left edge.
  FieldMapOptions o;
  o.width = 700;
  const ScalarField2D f = TankField(1, 0.5);
  const Image img = RenderFieldMap(SharedRenderer(), f, TankScene(1, 0.5), o);
  const FieldMapLayout L = ComputeFieldMapLayout(SharedRenderer(), f, TankScene(1, 0.5), o);
  const auto ink = FindPixels(img, Dark, 0, static_cast<int>(L.plot_y0), static_cast<int>(L.plot_x0) - 2,
                              static_cast<int>(L.plot_y1));
  ASSERT_GT(ink.count, 50);
  EXPECT_GE(ink.x0, 2);
  const int line = static_cast<int>(std::ceil(1.2 * L.font_px));  // the label's line height
  const auto label = FindPixels(img, Dark, ink.x0, static_cast<int>(L.plot_y0), ink.x0 + line,
                                static_cast<int>(L.plot_y1));
  const double want = SharedRenderer().font().Measure("y [m]", LabelPx(o.width)).width;
  EXPECT_NEAR(label.y1 - label.y0 + 1, want, 3.0);
}


// ---- Scale bar, markers, legend ----

// An AUV section: a w x h m rectangle centred at (u, v).
BodySection Auv(const std::string& name, double u, double v, double w, double h) {
  return {name, BodyKind::kAuv,
          {{u - w / 2, v - h / 2}, {u + w / 2, v - h / 2}, {u + w / 2, v + h / 2}, {u - w / 2, v + h / 2}}};
}

// Pixels where the picture with the scale bar differs from the one without (which is shorter
// when the bar needs a row below the map: rows beyond it compare with white).
testing::PixelRegion ScaleBarPixels(const ScalarField2D& f, const SliceScene& s, FieldMapOptions o) {
  o.scale_bar = true;
  const Image with = RenderFieldMap(SharedRenderer(), f, s, o);
  o.scale_bar = false;
  const Image without = RenderFieldMap(SharedRenderer(), f, s, o);
  EXPECT_EQ(with.width, without.width);
  EXPECT_GE(with.height, without.height);
  testing::PixelRegion r;
  for (int y = 0; y < with.height; ++y)
    for (int x = 0; x < with.width; ++x)
      if (ChannelDiff(with.At(x, y), y < without.height ? without.At(x, y) : Rgba8{255, 255, 255, 255}) > 8) {
        ++r.count;
        r.x0 = std::min(r.x0, x), r.x1 = std::max(r.x1, x), r.y0 = std::min(r.y0, y), r.y1 = std::max(r.y1, y);
      }
  return r;
}

// Bounding box [px] of a body's outline.
PixelBox BodyBox(const FieldMapLayout& L, const BodySection& b) {
  PixelBox box{1e9, 1e9, -1e9, -1e9};
  for (const auto& p : b.outline) {
    const Vec2 q = L.ToPixel(p[0], p[1]);
    box = {std::min(box.x0, q.x), std::min(box.y0, q.y), std::max(box.x1, q.x), std::max(box.y1, q.y)};
  }
  return box;
}

TEST(FieldMap, ScaleBarCoversNoBodyOrElectrode) {
  // AUVs in the bottom-left, bottom-right and top-left corners (where the scale bar used to
  // sit): the bar must land in the free top-right corner, clear of every body and marker.
  const ScalarField2D f = TankField(1, 0.5);
  SliceScene s = TankScene(1, 0.5);
  s.bodies = {Auv("a", 0.15, 0.06, 0.3, 0.08), Auv("b", 0.85, 0.06, 0.3, 0.08), Auv("c", 0.15, 0.44, 0.3, 0.08)};
  s.electrodes.push_back({{0.1, 0.06}, +1, "a"});
  FieldMapOptions o;
  o.width = 700;
  o.isolines = false;
  const FieldMapLayout L = ComputeFieldMapLayout(SharedRenderer(), f, s, o);
  const auto bar = ScaleBarPixels(f, s, o);
  ASSERT_GT(bar.count, 100);
  const PixelBox drawn{static_cast<double>(bar.x0), static_cast<double>(bar.y0), bar.x1 + 1.0, bar.y1 + 1.0};
  for (const BodySection& b : s.bodies) EXPECT_FALSE(drawn.Intersects(BodyBox(L, b))) << b.name;
  for (const ElectrodeMark& e : s.electrodes) {
    const Vec2 p = L.ToPixel(e.position[0], e.position[1]);
    EXPECT_FALSE(drawn.Intersects({p.x - 8, p.y - 8, p.x + 8, p.y + 8}));
  }
  EXPECT_TRUE(L.scale_bar_inside);
  EXPECT_GT(bar.x0, 0.5 * (L.plot_x0 + L.plot_x1));  // right half
  EXPECT_LT(bar.y1, 0.5 * (L.plot_y0 + L.plot_y1));  // top half
}

TEST(FieldMap, ScaleBarGoesBelowTheMapWhenEveryCornerIsTaken) {
  const ScalarField2D f = TankField(1, 0.5);
  SliceScene s = TankScene(1, 0.5);
  s.bodies = {Auv("a", 0.15, 0.06, 0.3, 0.1), Auv("b", 0.85, 0.06, 0.3, 0.1),
              Auv("c", 0.15, 0.44, 0.3, 0.1), Auv("d", 0.85, 0.44, 0.3, 0.1)};
  FieldMapOptions o;
  o.width = 700;
  o.isolines = false;
  const FieldMapLayout L = ComputeFieldMapLayout(SharedRenderer(), f, s, o);
  const auto bar = ScaleBarPixels(f, s, o);
  ASSERT_GT(bar.count, 100);
  EXPECT_FALSE(L.scale_bar_inside);
  EXPECT_GT(bar.y0, L.plot_y1);      // below the map
  EXPECT_LT(bar.y1, L.height - 1);  // and inside the picture
}

TEST(FieldMap, EmitterAndReceiverMarkersDifferInShapeAndColourWithALegend) {
  // An emitter "+" and a receiver "+" on a uniform field (a big picture: 8 px markers). Inside
  // the marker, off the glyph, the colours differ; along the diagonal the receiver's square
  // is still filled at 0.85 r while the emitter's disc (with its 1.5 px rim) has ended at r.
  const ScalarField2D f = Field(40, 20, [](double, double) { return 1.0; });
  FieldMapOptions o = Plain();
  o.width = 1600;
  o.height = 800;
  o.quantity = Quantity::kFieldMagnitude;
  o.scale = ScaleKind::kLinear;
  o.vmin = 0;
  o.vmax = 2;
  o.legend = true;
  SliceScene s = Tank();
  s.electrodes = {{{0.3, 0.25}, +1, "", ElectrodeRole::kEmitter},
                  {{0.7, 0.25}, +1, "", ElectrodeRole::kReceiver}};
  const Image img = RenderFieldMap(SharedRenderer(), f, s, o);
  const FieldMapLayout L = ComputeFieldMapLayout(SharedRenderer(), f, s, o);
  const Vec2 e = L.ToPixel(0.3, 0.25), r = L.ToPixel(0.7, 0.25);
  const double rad = std::max(5.0, L.font_px * 0.5);
  ASSERT_GE(rad, 8.0);
  auto at = [&](Vec2 p, double d) {
    return img.At(static_cast<int>(std::floor(p.x + d)), static_cast<int>(std::floor(p.y + d)));
  };
  const Rgba8 field = MapColor(ColormapKind::kViridis, 0.5);
  const Rgba8 emitter = at(e, 0.6 * rad), receiver = at(r, 0.6 * rad);
  EXPECT_GT(ChannelDiff(emitter, receiver), 100);
  EXPECT_GT(ChannelDiff(emitter, field), 60);
  EXPECT_GT(ChannelDiff(receiver, field), 60);
  EXPECT_LE(ChannelDiff(at(r, 0.85 * rad), receiver), 20);  // square: filled towards its corner
  EXPECT_LE(ChannelDiff(at(e, 1.0 * rad), field), 20);      // disc: already outside
  // The legend below the map shows both markers.
  ASSERT_TRUE(L.legend.has_value());
  EXPECT_GT(L.legend->y0, L.plot_y1);
  auto near = [](Rgba8 want) { return [want](Rgba8 c) { return ChannelDiff(c, want) <= 12; }; };
  const int below = static_cast<int>(L.plot_y1) + 2;
  EXPECT_GT(FindPixels(img, near(emitter), 0, below).count, 20);
  EXPECT_GT(FindPixels(img, near(receiver), 0, below).count, 20);
}

// ---- Colour ranges ----

TEST(FieldMap, CommonScaleGivesEqualColoursForEqualValuesAcrossMaps) {
  // |E| maps: A is 0.2 | 0.8 (left | right half), B is 0.8 | 3.0. On one common linear scale
  // 0.8 V/m has one colour in both; fitted separately it has two.
  const ScalarField2D a = Field(40, 20, [](double u, double) { return u < 0.5 ? 0.2 : 0.8; });
  const ScalarField2D b = Field(40, 20, [](double u, double) { return u < 0.5 ? 0.8 : 3.0; });
  FieldMapOptions o = Plain();
  o.quantity = Quantity::kFieldMagnitude;
  o.scale = ScaleKind::kLinear;
  CommonRangeOptions range;
  range.scale = ScaleKind::kLinear;
  range.percentile = 100;
  o.color_scale = CommonMapColorScale({&a, &b}, Quantity::kFieldMagnitude, range);
  EXPECT_DOUBLE_EQ(o.color_scale->vmin(), 0.0);
  EXPECT_DOUBLE_EQ(o.color_scale->vmax(), 3.0);
  const FieldMapLayout L = ComputeFieldMapLayout(SharedRenderer(), a, Tank(), o);
  const int y = static_cast<int>(0.5 * (L.plot_y0 + L.plot_y1));
  const int right = static_cast<int>(L.ToPixel(0.75, 0).x), left = static_cast<int>(L.ToPixel(0.25, 0).x);
  const Image ia = RenderFieldMap(SharedRenderer(), a, Tank(), o);
  const Image ib = RenderFieldMap(SharedRenderer(), b, Tank(), o);
  const Rgba8 want = MapColor(ColormapKind::kViridis, 0.8 / 3.0);
  EXPECT_LE(ChannelDiff(ia.At(right, y), want), kColorTol);
  EXPECT_LE(ChannelDiff(ib.At(left, y), want), kColorTol);
  o.color_scale.reset();
  const Image fa = RenderFieldMap(SharedRenderer(), a, Tank(), o);
  const Image fb = RenderFieldMap(SharedRenderer(), b, Tank(), o);
  EXPECT_GT(ChannelDiff(fa.At(right, y), fb.At(left, y)), 40);
}

TEST(FieldMap, ColourBarShowsAnArrowWhereDataExceedTheRange) {
  // A linear 0..1 scale over data up to 2: the top of the bar is an arrow (white at its
  // corners), the bottom is square (coloured at its corners).
  const ScalarField2D f = Field(40, 20, [](double u, double) { return 2 * u; });
  FieldMapOptions o = Plain();
  o.quantity = Quantity::kFieldMagnitude;
  o.scale = ScaleKind::kLinear;
  o.vmin = 0;
  o.vmax = 1;
  const Image over = RenderFieldMap(SharedRenderer(), f, Tank(), o);
  const FieldMapLayout L = ComputeFieldMapLayout(SharedRenderer(), f, Tank(), o);
  const int x = static_cast<int>(L.bar_x0) + 2;
  const Rgba8 white{255, 255, 255, 255};
  EXPECT_LE(ChannelDiff(over.At(x, static_cast<int>(L.bar_y0) + 2), white), 10);
  EXPECT_GT(ChannelDiff(over.At(x, static_cast<int>(L.bar_y1) - 3), white), 100);
  o.vmax = 2;  // all data inside: no arrow
  const Image inside = RenderFieldMap(SharedRenderer(), f, Tank(), o);
  EXPECT_GT(ChannelDiff(inside.At(x, static_cast<int>(L.bar_y0) + 2), white), 100);
}

// ---- What the map shows: title, caption, unit current ----

TEST(FieldMap, DefaultTitleNamesQuantityUnitAndTime) {
  FieldMapOptions o;
  o.quantity = Quantity::kFieldMagnitude;
  EXPECT_EQ(DefaultFieldMapTitle(Tank(), o), "test_tank — field magnitude |E| [V/m], t = 0.500 s");
}

// Rows of text above the plot (over its width, clear of the tick labels at its top corners):
// runs of rows holding dark pixels.
int TextLinesAbove(const Image& img, const FieldMapLayout& L) {
  int lines = 0;
  bool in = false;
  for (int y = 0; y < L.plot_y0 - L.font_px; ++y) {
    bool ink = false;
    for (int x = static_cast<int>(L.plot_x0) + 1; x < L.plot_x1 - 1 && !ink; ++x) {
      ink = ChannelDiff(img.At(x, y), {255, 255, 255, 255}) > 60;
    }
    lines += ink && !in;
    in = ink;
  }
  return lines;
}

TEST(FieldMap, CaptionAndUnitCurrentNoteAreLinesUnderTheTitle) {
  const ScalarField2D f = TankField(1, 0.5);
  FieldMapOptions o;
  o.width = 700;
  o.subtitle = "slice z = 0.150 m";
  const FieldMapLayout L0 = ComputeFieldMapLayout(SharedRenderer(), f, Tank(), o);
  EXPECT_EQ(TextLinesAbove(RenderFieldMap(SharedRenderer(), f, Tank(), o), L0), 2);
  o.caption = "drive: D1 at 10 mA";
  o.unit_current = true;
  const FieldMapLayout L = ComputeFieldMapLayout(SharedRenderer(), f, Tank(), o);
  const Image img = RenderFieldMap(SharedRenderer(), f, Tank(), o);
  EXPECT_EQ(TextLinesAbove(img, L), 4);
  EXPECT_GT(L.height, L0.height);  // the picture grows by the two lines, the map does not shrink
  EXPECT_EQ(L.plot_x1 - L.plot_x0, L0.plot_x1 - L0.plot_x0);
}

}  // namespace
}  // namespace shoal::render
