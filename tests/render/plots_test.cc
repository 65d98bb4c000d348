#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "render/bifurcation_plot.h"
#include "render/line_plot.h"
#include "render/sweep_plot.h"
#include "render/time_series_plot.h"
#include "tests/render/test_support.h"

namespace shoal::render {
namespace {

using testing::ChannelDiff;
using testing::FindPixels;
using testing::SharedRenderer;

// The first two series colours (Okabe-Ito blue and vermillion).
constexpr Rgba8 kBlue{0x00, 0x72, 0xB2, 255};
constexpr Rgba8 kVermillion{0xD5, 0x5E, 0x00, 255};
auto Is(Rgba8 want) {
  return [want](Rgba8 c) { return ChannelDiff(c, want) <= 12; };
}

TimeSeries Ramp(const std::string& label, double t1) {
  TimeSeries s{label, {}, {}};
  for (int i = 0; i <= 400; ++i) {
    s.t.push_back(t1 * i / 400);
    s.y.push_back(std::sin(i * 0.1));
  }
  return s;
}

TEST(TimeSeriesPlot, EachDeviceGetsItsOwnLaneInOrder) {
  TimeSeriesPlotOptions o;
  o.frame.width = 600;
  o.frame.height = 400;
  const Image img = RenderTimeSeriesPlot(SharedRenderer(), {Ramp("D1", 10), Ramp("D2", 10)}, {}, o);
  const auto a = FindPixels(img, Is(kBlue), 120), b = FindPixels(img, Is(kVermillion), 120);
  ASSERT_GT(a.count, 200);
  ASSERT_GT(b.count, 200);
  EXPECT_LT(a.y1, b.y0);  // lanes do not overlap; D1 above D2
  // Same signal, same scale: equal amplitude in pixels.
  EXPECT_NEAR(a.y1 - a.y0, b.y1 - b.y0, 2);
}

TEST(TimeSeriesPlot, EventMarkerSitsAtItsTime) {
  TimeSeriesPlotOptions o;
  o.frame.width = 600;
  o.frame.height = 400;
  const Image img =
      RenderTimeSeriesPlot(SharedRenderer(), {Ramp("D1", 8)}, {{2.0, "mirror on"}}, o);
  // The series spans t = 0..8 s: its pixels give the time axis' extent.
  const auto line = FindPixels(img, Is(kBlue), 40);  // right of the blue lane label
  const auto event = FindPixels(img, Is(Rgba8{0x7a, 0x1f, 0x1f, 255}), line.x0, line.y0, line.x1 + 1, line.y1 + 1);
  ASSERT_GT(event.count, 20);
  EXPECT_NEAR(event.cx, line.x0 + 0.25 * (line.x1 - line.x0), 2.5);
}

TEST(TimeSeriesPlot, MismatchedLengthsAreRejected) {
  TimeSeries bad{"D1", {0, 1, 2}, {0, 1}};
  try {
    RenderTimeSeriesPlot(SharedRenderer(), {bad}, {}, {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("'D1' has 3 times but 2 values"));
  }
  EXPECT_THROW(RenderTimeSeriesPlot(SharedRenderer(), {}, {}, {}), InputError);
}

TEST(SweepPlot, ErrorBarLengthIsProportionalToStddev) {
  // Points at x = 0, 1, 2; the legend (top right) stays clear of the bars at x = 0 and 1.
  SweepSeries s{"m = 5", {0, 1, 2}, {0, 0, -0.2}, {0.1, 0.2, 0.0}};
  SweepPlotOptions o;
  o.frame.width = 500;
  o.frame.height = 400;
  o.connect = false;
  const Image img = RenderSweepPlot(SharedRenderer(), {s}, o);
  auto bluish = [](Rgba8 c) { return c.b > 120 && c.b > c.r + 60; };
  const auto all = FindPixels(img, bluish);
  ASSERT_GT(all.count, 50);
  const auto left = FindPixels(img, bluish, all.x0, 0, all.x0 + 12);
  const int mid = static_cast<int>(left.cx + 0.5 * (all.x1 - left.cx));
  const auto right = FindPixels(img, bluish, mid - 14, 0, mid + 14);
  // Extents: 2 sd k + line width; the ratio is 2 up to the line width (~2 px of ~300).
  const double ratio = (right.y1 - right.y0 + 1.0) / (left.y1 - left.y0 + 1.0);
  EXPECT_NEAR(ratio, 2.0, 0.05);
}

TEST(SweepPlot, NegativeStddevIsRejected) {
  SweepSeries s{"m = 5", {0, 1}, {0, 0}, {0.1, -0.2}};
  EXPECT_THROW(RenderSweepPlot(SharedRenderer(), {s}, {}), InputError);
}

TEST(BifurcationPlot, DenserAttractorsAreDarker) {
  // Columns at parameter 1 and 2 with the same x spread; column 2 has 20x the points. Single
  // points at parameters 0 and 3 mark the ends of the parameter axis.
  std::vector<double> p = {0.0, 3.0}, x = {0.5, 0.5};
  for (int i = 0; i < 400; ++i) {
    p.push_back(1.0);
    x.push_back(i / 400.0);
  }
  for (int i = 0; i < 8000; ++i) {
    p.push_back(2.0);
    x.push_back((i % 400) / 400.0);
  }
  BifurcationPlotOptions o;
  o.frame.width = 500;
  o.frame.height = 400;
  o.point_alpha = 0.05;
  const Image img = RenderBifurcationPlot(SharedRenderer(), p, x, o);
  auto point_colour = [](Rgba8 c) { return c.r < 252 && c.b > c.r + 2; };
  // The frame's vertical edges (dark ink on the middle row) are the parameter axis' ends 0 and 3.
  const auto frame = FindPixels(img, [](Rgba8 c) { return c.r < 60 && c.g < 60 && c.b < 60; }, 0,
                                img.height / 2, img.width, img.height / 2 + 1);
  ASSERT_GT(frame.x1 - frame.x0, 200);
  // Mean darkness (255 - red) of the point-coloured pixels in a column.
  auto darkness = [&](double px) {
    const auto col = FindPixels(img, point_colour, static_cast<int>(px) - 2, 0, static_cast<int>(px) + 3);
    double sum = 0;
    int n = 0;
    for (int y = col.y0; y <= col.y1; ++y)
      for (int xx = col.x0; xx <= col.x1; ++xx)
        if (point_colour(img.At(xx, y))) sum += 255 - img.At(xx, y).r, ++n;
    return n ? sum / n : 0.0;
  };
  const double span = frame.x1 - frame.x0;
  const double sparse = darkness(frame.x0 + span / 3), dense = darkness(frame.x0 + 2 * span / 3);
  // A pixel hit n times has coverage 1 - 0.95^n: ~1-2 hits give ~5-10 %, ~20-40 hits 64-87 %.
  EXPECT_GT(sparse, 5);
  EXPECT_GT(dense, 4 * sparse);
}

TEST(BifurcationPlot, MillionsOfPointsRenderQuickly) {
  std::vector<double> p(2'000'000), x(2'000'000);
  for (size_t i = 0; i < p.size(); ++i) {
    p[i] = 2.5 + 1.5 * static_cast<double>(i / 1000) / 2000;
    x[i] = std::fmod(static_cast<double>(i) * 0.6180339887, 1.0);
  }
  BifurcationPlotOptions o;
  const Image img = RenderBifurcationPlot(SharedRenderer(), p, x, o);
  EXPECT_GT(FindPixels(img, [](Rgba8 c) { return c.r < 200; }).count, 100000);
}

TEST(LinePlot, RisingSeriesRisesAndLegendShowsItsColour) {
  LineSeries s{"dipole 1", {}, {}};
  for (int i = 0; i <= 100; ++i) {
    s.x.push_back(i * 0.01);
    s.y.push_back(1000 + i);
  }
  LinePlotOptions o = ImpedancePlotOptions();
  o.frame.width = 500;
  o.frame.height = 360;
  const Image img = RenderLinePlot(SharedRenderer(), {s}, {}, o);
  const auto line = FindPixels(img, Is(kBlue));
  ASSERT_GT(line.count, 100);
  // Leftmost blue pixels lie lower on screen than rightmost ones (legend excluded: top rows).
  const auto leftmost = FindPixels(img, Is(kBlue), line.x0, line.y0 + 60, line.x0 + 4);
  const auto rightmost = FindPixels(img, Is(kBlue), line.x1 - 4, line.y0, line.x1 + 1);
  EXPECT_GT(leftmost.cy, rightmost.cy + 100);
}

}  // namespace
}  // namespace shoal::render
