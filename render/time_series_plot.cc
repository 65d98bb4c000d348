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
  if (!(tlo < thi)) {
    if (tlo == thi) {
      thi = tlo + 1;
    } else {
      throw InputError("time-series plot: no finite time values");
    }
  }
  const internal::Style st = internal::Style::ForSize(o.frame.width, o.frame.height);
  Canvas c(renderer, o.frame.width, o.frame.height);

  // Layout: device names and lane ticks on the left, events above, time axis below.
  double name_w = 0;
  for (const TimeSeries& s : series) name_w = std::max(name_w, c.MeasureText(s.label, st.label_px).width);
  const double top = st.title_px * (o.frame.subtitle.empty() ? 2.4 : 3.4) + st.tick_px * 1.5;
  const double left = std::round(name_w + st.tick_px * 6.0 + 16);
  const double right = st.tick_px * 1.5, bottom = st.tick_px * 4.4;
  internal::Frame all{left, top, o.frame.width - right, o.frame.height - bottom, tlo, thi, 0, 1};

  double glo = std::numeric_limits<double>::infinity(), ghi = -glo;
  for (const TimeSeries& s : series) MinMax(s.y, &glo, &ghi);
  const size_t n = series.size();
  const double lane_h = (all.y1 - all.y0) / static_cast<double>(n);
  const double pad = std::min(lane_h * 0.12, 12.0);
  const Color ink = internal::Ink();
  for (size_t k = 0; k < n; ++k) {
    const TimeSeries& s = series[k];
    double lo = glo, hi = ghi;
    if (!o.shared_scale) {
      lo = std::numeric_limits<double>::infinity();
      hi = -lo;
      MinMax(s.y, &lo, &hi);
    }
    internal::PadRange(&lo, &hi, 0.05);
    const double y0 = std::round(all.y0 + lane_h * static_cast<double>(k));
    const double y1 = std::round(all.y0 + lane_h * static_cast<double>(k + 1));
    if (k % 2 == 1) c.FillRect(all.x0, y0, all.x1, y1, Color::Hex(0xf3f3f3));
    if (k > 0) c.Line({all.x0, y0}, {all.x1, y0}, 1.0, Color::Hex(0xc8c8c8));
    internal::Frame lane{all.x0, y0 + pad, all.x1, y1 - pad, tlo, thi, lo, hi};
    // Lane ticks (2-3 round values), then the device name.
    const int target = lane.y1 - lane.y0 > st.tick_px * 5 ? 2 : 1;
    const std::vector<double> ticks = LinearTicks(lo, hi, target);
    const double step = NiceStep(lo, hi, target);
    const double tick_len = std::round(st.tick_px * 0.4);
    for (double v : ticks) {
      const double py = lane.Y(v);
      c.Line({all.x0 - tick_len, py}, {all.x0, py}, st.frame_w, ink);
      c.Text(all.x0 - tick_len - 3, py, FormatTick(v, step), st.tick_px, ink, HAlign::kRight,
             VAlign::kMiddle);
    }
    const Color color = internal::SeriesColor(static_cast<int>(k));
    c.Text(st.tick_px * 0.8, 0.5 * (y0 + y1), s.label, st.label_px, color, HAlign::kLeft,
           VAlign::kMiddle);
    internal::DrawSeriesLine(c, lane, s.t, s.y, st.line_w, color);
    const double px_per_sample = (lane.x1 - lane.x0) / std::max<double>(1.0, static_cast<double>(s.t.size()));
    if (o.markers && px_per_sample >= 6) {
      for (size_t i = 0; i < s.t.size(); ++i) {
        if (std::isfinite(s.y[i])) c.FillCircle({lane.X(s.t[i]), lane.Y(s.y[i])}, st.line_w * 1.6, color);
      }
    }
  }
  std::vector<internal::EventMark> marks;
  for (const PlotEvent& e : events) marks.push_back({e.time, e.label});
  internal::DrawEvents(c, all, st, marks);
  const std::string ylabel = o.quantity + (o.unit.empty() ? "" : " [" + o.unit + "]");
  internal::DrawAxes(c, all, st, "time [s]", "", false, false);
  // Quantity name above the lane labels.
  c.Text(st.tick_px * 0.8, all.y0 - 6, ylabel + " per device", st.tick_px, Color::Hex(0x555555),
         HAlign::kLeft, VAlign::kBottom);
  internal::DrawTitle(c, st, o.frame.title, o.frame.subtitle);
  return c.Finish();
}

}  // namespace shoal::render
