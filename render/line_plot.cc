#include "render/line_plot.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.h"
#include "render/canvas.h"
#include "render/internal/axes.h"

namespace shoal::render {

LinePlotOptions ImpedancePlotOptions() {
  LinePlotOptions o;
  o.x_label = "time [s]";
  o.y_label = "impedance |Z| [Ω]";
  return o;
}

Image RenderLinePlot(Renderer& renderer, const std::vector<LineSeries>& series,
                     const std::vector<PlotEvent>& events, const LinePlotOptions& o) {
  ValidatePlotFrame(o.frame);
  if (series.empty()) throw InputError("line plot: no series to draw");
  double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo, ylo = xlo, yhi = -xlo;
  for (const LineSeries& s : series) {
    if (s.x.size() != s.y.size()) {
      throw InputError("line plot: series '" + s.label + "' has " + std::to_string(s.x.size()) +
                       " x values but " + std::to_string(s.y.size()) + " y values");
    }
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      xlo = std::min(xlo, s.x[i]);
      xhi = std::max(xhi, s.x[i]);
      ylo = std::min(ylo, s.y[i]);
      yhi = std::max(yhi, s.y[i]);
    }
  }
  if (!(xlo <= xhi)) throw InputError("line plot: no finite point to draw");
  if (xlo == xhi) internal::PadRange(&xlo, &xhi, 0);
  internal::PadRange(&ylo, &yhi, 0.06);
  const internal::Style st = internal::Style::ForSize(o.frame.width, o.frame.height);
  Canvas c(renderer, o.frame.width, o.frame.height);
  const internal::Frame f = internal::PlotFrame(c, st, o.frame, xlo, xhi, ylo, yhi, o.y_label,
                                                st.tick_px * 1.5, events.empty() ? 0 : st.tick_px * 1.2);
  internal::DrawAxes(c, f, st, o.x_label, o.y_label, o.grid);
  std::vector<internal::LegendEntry> legend;
  for (size_t k = 0; k < series.size(); ++k) {
    const Color color = internal::SeriesColor(static_cast<int>(k));
    internal::DrawSeries(c, f, series[k].x, series[k].y, st.line_w, color, o.envelope);
    legend.push_back({series[k].label, color, internal::LegendMark::kLine});
  }
  std::vector<internal::EventMark> marks;
  for (const PlotEvent& e : events) marks.push_back({e.time, e.label});
  internal::DrawEvents(c, f, st, marks);
  c.StrokeRect(f.x0, f.y0, f.x1, f.y1, st.frame_w, internal::Ink());
  std::vector<Vec2> data;
  for (const LineSeries& s : series) {
    const size_t stride = std::max<size_t>(1, s.x.size() / 2000);
    for (size_t i = 0; i < s.x.size(); i += stride) {
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) data.push_back({f.X(s.x[i]), f.Y(s.y[i])});
    }
  }
  internal::DrawLegend(c, f, st, legend, data);
  internal::DrawTitle(c, st, o.frame.title, o.frame.subtitle);
  return c.Finish();
}

}  // namespace shoal::render
