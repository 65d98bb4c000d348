#include "render/time_series_plot.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.h"
#include "render/canvas.h"
#include "render/internal/axes.h"
#include "render/ticks.h"

namespace shoal::render {
namespace {

void MinMax(const std::vector<double>& v, double* lo, double* hi) {
  for (double y : v) {
    if (!std::isfinite(y)) continue;
    *lo = std::min(*lo, y);
    *hi = std::max(*hi, y);
  }
}

}  // namespace

Image RenderTimeSeriesPlot(Renderer& renderer, const std::vector<TimeSeries>& series,
                           const std::vector<PlotEvent>& events,
                           const TimeSeriesPlotOptions& o) {
  ValidatePlotFrame(o.frame);
  if (series.empty()) throw InputError("time-series plot: no series to draw");
  double tlo = std::numeric_limits<double>::infinity(), thi = -tlo;
  for (const TimeSeries& s : series) {
    if (s.t.size() != s.y.size()) {
      throw InputError("time-series plot: series '" + s.label + "' has " +
                       std::to_string(s.t.size()) + " times but " + std::to_string(s.y.size()) +
                       " values");
    }
    for (size_t i = 1; i < s.t.size(); ++i) {
      if (s.t[i] < s.t[i - 1]) {
        throw InputError("time-series plot: series '" + s.label + "': time decreases at sample " +
                         std::to_string(i));
      }
    }
    MinMax(s.t, &tlo, &thi);
  }
  if (!(tlo <= thi)) throw InputError("time-series plot: no finite time values");
  if (tlo == thi) internal::PadRange(&tlo, &thi, 0);  // one instant: a range around it
  const internal::Style st = internal::Style::ForSize(o.frame.width, o.frame.height);
  Canvas c(renderer, o.frame.width, o.frame.height);
  const size_t n = series.size();

  // Each lane's y range (shared or its own), padded.
  double glo = std::numeric_limits<double>::infinity(), ghi = -glo;
  for (const TimeSeries& s : series) MinMax(s.y, &glo, &ghi);
  std::vector<std::pair<double, double>> ranges(n);
  for (size_t k = 0; k < n; ++k) {
    double lo = glo, hi = ghi;
    if (!o.shared_scale) {
      lo = std::numeric_limits<double>::infinity();
      hi = -lo;
      MinMax(series[k].y, &lo, &hi);
    }
    internal::PadRange(&lo, &hi, 0.05);
    ranges[k] = {lo, hi};
  }

  // Layout: device names and lane ticks on the left (measured), events above, time axis below.
  const double top = st.edge() + internal::TitleHeight(st, o.frame.title, {o.frame.subtitle}) +
                     st.tick_px * 2.0;
  const double bottom = o.frame.height - st.edge() - internal::XAxisHeight(c.font(), st, true);
  const double lane_h = (bottom - top) / static_cast<double>(n);
  const double pad = std::min(lane_h * 0.12, 12.0);
  const double tick_len = st.tick_len();
  auto lane_ticks = [&](size_t k) {
    const auto [lo, hi] = ranges[k];
    const int target = lane_h - 2 * pad > st.tick_px * 5 ? 2 : 1;
    return internal::AxisTicks{LinearTicks(lo, hi, target), NiceStep(lo, hi, target)};
  };
  double name_w = 0, tick_w = 0;
  for (size_t k = 0; k < n; ++k) {
    name_w = std::max(name_w, c.MeasureText(series[k].label, st.label_px).width);
    const internal::AxisTicks t = lane_ticks(k);
    for (double v : t.values) tick_w = std::max(tick_w, c.MeasureText(FormatTick(v, t.step), st.tick_px).width);
  }
  const double left = std::round(st.edge() + name_w + st.tick_px + tick_w + 4 + tick_len);
  const double right = st.tick_px * 1.5;
  // Edges on pixel centres: 1-px lines stay crisp.
  internal::Frame all{left + 0.5, std::round(top) + 0.5, std::round(o.frame.width - right) + 0.5,
                      std::round(bottom) + 0.5, tlo, thi, 0, 1};

  const Color ink = internal::Ink();
  for (size_t k = 0; k < n; ++k) {
    const TimeSeries& s = series[k];
    const auto [lo, hi] = ranges[k];
    const double y0 = std::round(all.y0 + lane_h * static_cast<double>(k));
    const double y1 = std::round(all.y0 + lane_h * static_cast<double>(k + 1));
    if (k % 2 == 1) c.FillRect(all.x0, y0, all.x1, y1, Color::Hex(0xf3f3f3));
    if (k > 0) c.Line({all.x0, y0}, {all.x1, y0}, 1.0, Color::Hex(0xc8c8c8));
    internal::Frame lane{all.x0, y0 + pad, all.x1, y1 - pad, tlo, thi, lo, hi};
    // Lane ticks (2-3 round values), then the device name.
    const internal::AxisTicks ticks = lane_ticks(k);
    for (double v : ticks.values) {
      const double py = lane.Y(v);
      c.Line({all.x0 - tick_len, py}, {all.x0, py}, st.frame_w, ink);
      c.Text(all.x0 - tick_len - 4, py, FormatTick(v, ticks.step), st.tick_px, ink, HAlign::kRight,
             VAlign::kMiddle);
    }
    const Color color = internal::SeriesColor(static_cast<int>(k));
    c.Text(st.edge(), 0.5 * (y0 + y1), s.label, st.label_px, color, HAlign::kLeft, VAlign::kMiddle);
    const size_t in_view = internal::SamplesInView(lane, s.t, s.y);
    if (in_view == 0) {
      c.Text(0.5 * (all.x0 + all.x1), 0.5 * (y0 + y1), "(no data)", st.tick_px,
             Color::Hex(0x777777), HAlign::kCenter, VAlign::kMiddle);
      continue;
    }
    const bool envelope = internal::DrawSeries(c, lane, s.t, s.y, st.line_w, color, o.envelope);
    const double px_per_sample = (lane.x1 - lane.x0) / std::max<double>(1.0, static_cast<double>(in_view));
    if (o.markers && !envelope && px_per_sample >= 6) {
      for (size_t i = 0; i < s.t.size(); ++i) {
        if (std::isfinite(s.y[i]) && std::isfinite(s.t[i])) {
          c.FillCircle({lane.X(s.t[i]), lane.Y(s.y[i])}, st.line_w * 1.6, color);
        }
      }
    }
  }
  std::vector<internal::EventMark> marks;
  for (const PlotEvent& e : events) marks.push_back({e.time, e.label});
  internal::DrawEvents(c, all, st, marks);
  const std::string ylabel = o.quantity + (o.unit.empty() ? "" : " [" + o.unit + "]");
  internal::DrawAxes(c, all, st, o.time_label, "", false, false);
  // Quantity name above the lane labels.
  c.Text(st.edge(), all.y0 - 6, ylabel + " per device", st.tick_px, Color::Hex(0x555555),
         HAlign::kLeft, VAlign::kBottom);
  internal::DrawTitle(c, st, o.frame.title, o.frame.subtitle);
  return c.Finish();
}

}  // namespace shoal::render
