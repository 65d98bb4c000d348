#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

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


// ---- Dense signals: min/max envelope per pixel column ----

// Pixels of the lane's colour in column x (rows y0..y1).
std::pair<int, int> ColouredSpan(const Image& img, int x, Rgba8 colour) {
  int lo = 1 << 30, hi = -1;
  for (int y = 0; y < img.height; ++y) {
    if (ChannelDiff(img.At(x, y), colour) <= 12) {
      lo = std::min(lo, y);
      hi = std::max(hi, y);
    }
  }
  return {lo, hi};
}

TEST(TimeSeriesPlot, DenseSignalIsDrawnAsItsMinMaxEnvelope) {
  // 40000 samples of a fast oscillation whose amplitude grows linearly from 0.2 to 1 over
  // 10 s, in ~500 pixel columns: every column is filled from its samples' min to max, so the
  // band's height at t is 2 A(t) in the lane's y scale. Two spikes (+3 then -3) at t = 7 s
  // pin the scale and must show too.
  TimeSeries s{"D1", {}, {}};
  const int n = 40000;
  for (int i = 0; i < n; ++i) {
    const double t = 10.0 * i / (n - 1);
    s.t.push_back(t);
    s.y.push_back((0.2 + 0.08 * t) * std::sin(2.3 * i));
  }
  s.y[28000] = 3;
  s.y[28001] = -3;
  TimeSeriesPlotOptions o;
  o.frame.width = 600;
  o.frame.height = 300;
  o.markers = false;
  const Image img = RenderTimeSeriesPlot(SharedRenderer(), {s}, {}, o);
  const auto all = FindPixels(img, Is(kBlue), 60);  // right of the lane label
  ASSERT_GT(all.count, 1000);
  // The spikes span the lane's full data range [-3, 3] (padded 5 %: 3.3 each side).
  const double px_per_unit = (all.y1 - all.y0 + 1) / 6.0;
  const double mid = 0.5 * (all.y0 + all.y1);
  for (double frac : {0.25, 0.5, 0.9}) {
    const int x = static_cast<int>(all.x0 + frac * (all.x1 - all.x0));
    const double t = 10.0 * (x - all.x0 + 0.5) / (all.x1 - all.x0 + 1);
    const auto [lo, hi] = ColouredSpan(img, x, kBlue);
    // The band reaches +-A(t) (within 2 px: column width, line width, anti-aliasing) ...
    constexpr double kBandTol = 2.5;
    EXPECT_NEAR(mid - lo, (0.2 + 0.08 * t) * px_per_unit, kBandTol) << "t = " << t;
    EXPECT_NEAR(hi - mid, (0.2 + 0.08 * t) * px_per_unit, kBandTol) << "t = " << t;
    // ... and is filled in between.
    int filled = 0;
    for (int y = lo; y <= hi; ++y) filled += ChannelDiff(img.At(x, y), kBlue) <= 12;
    EXPECT_GE(filled, (hi - lo + 1) * 0.95) << "t = " << t;
  }
}

TEST(TimeSeriesPlot, SparseSignalStaysALineInAutoMode) {
  // 100 samples of a slow sine in ~500 columns: a thin line, not a band.
  TimeSeries s = Ramp("D1", 10);
  s.t.resize(100);
  s.y.resize(100);
  TimeSeriesPlotOptions o;
  o.frame.width = 600;
  o.frame.height = 300;
  o.markers = false;
  const Image img = RenderTimeSeriesPlot(SharedRenderer(), {s}, {}, o);
  const auto all = FindPixels(img, Is(kBlue), 60);
  // Near the sine's crest the line is horizontal: only a few coloured pixels in the column.
  const int x = static_cast<int>(all.x0 + (all.x1 - all.x0) * (std::numbers::pi / 2 / 0.1) / 99.0);
  const auto [lo, hi] = ColouredSpan(img, x, kBlue);
  EXPECT_LE(hi - lo, 6);
  o.envelope = EnvelopeMode::kOn;  // forced envelope of the same sparse signal: still thin there
  const Image env = RenderTimeSeriesPlot(SharedRenderer(), {s}, {}, o);
  EXPECT_LE(ColouredSpan(env, x, kBlue).second - ColouredSpan(env, x, kBlue).first, 6);
}

// ---- Extreme values: no abort, the values are drawn ----

TEST(Plots, ValuesNearTheLargestDoubleAreDrawn) {
  // y spans [-1.7e308, 1.7e308]: hi - lo overflows a double. Every plot draws it.
  constexpr double kBig = 1.7e308;
  TimeSeries s{"D1", {0, 1, 2, 3, 4}, {-1e308, 1e308, -kBig, kBig, 5e-324}};
  TimeSeriesPlotOptions to;
  to.frame.width = 500;
  to.frame.height = 300;
  const Image lanes = RenderTimeSeriesPlot(SharedRenderer(), {s}, {}, to);
  const auto line = FindPixels(lanes, Is(kBlue), 60);
  ASSERT_GT(line.count, 100);
  EXPECT_GT(line.y1 - line.y0, 150);  // from the lane's top to its bottom
  LinePlotOptions lo;
  lo.frame.width = 500;
  lo.frame.height = 300;
  const Image curve = RenderLinePlot(SharedRenderer(), {{"a", s.t, s.y}}, {}, lo);
  EXPECT_GT(FindPixels(curve, Is(kBlue), 60).count, 100);
  // Extreme times and a single instant.
  TimeSeries t{"D2", {-kBig, kBig}, {1, 2}};
  EXPECT_GT(FindPixels(RenderTimeSeriesPlot(SharedRenderer(), {t}, {}, to), Is(kBlue), 60).count, 50);
  TimeSeries one{"D3", {1e308, 1e308}, {kBig, kBig}};
  EXPECT_NO_THROW(RenderTimeSeriesPlot(SharedRenderer(), {one}, {}, to));
  BifurcationPlotOptions bo;
  bo.frame.width = 400;
  bo.frame.height = 300;
  EXPECT_NO_THROW(RenderBifurcationPlot(SharedRenderer(), {-kBig, 0, kBig}, {kBig, 0, -kBig}, bo));
}

// ---- Axis labels stay inside the picture ----

TEST(LinePlot, YLabelIsWhollyInsideThePictureWithWideTickLabels) {
  // Impedance around 123456.7 Ohm in 0.01 steps: tick labels like "1.2345672×10⁵" are wide.
  LineSeries s{"dipole 1", {}, {}};
  for (int i = 0; i <= 100; ++i) {
    s.x.push_back(i * 0.01);
    s.y.push_back(123456.7 + 0.001 * i);
  }
  LinePlotOptions o = ImpedancePlotOptions();
  o.frame.width = 500;
  o.frame.height = 360;
  const Image img = RenderLinePlot(SharedRenderer(), {s}, {}, o);
  auto dark = [](Rgba8 c) { return c.r < 110 && c.g < 110 && c.b < 110; };
  const auto ink = FindPixels(img, dark, 0, 40, 200, img.height - 60);
  ASSERT_GT(ink.count, 100);
  EXPECT_GE(ink.x0, 2);  // nothing touches the left edge
  // The leftmost band holds the rotated label: its length is the label's measured width.
  const int label_px = 12;  // Style at 500 x 360: max(12, 17 * 360 / 768)
  const auto label = FindPixels(img, dark, ink.x0, 0, ink.x0 + 15, img.height);
  const double want = SharedRenderer().font().Measure(o.y_label, label_px).width;
  EXPECT_NEAR(label.y1 - label.y0 + 1, want, 3.0);
}

}  // namespace
}  // namespace shoal::render
