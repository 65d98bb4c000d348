#include "render/sweep_plot.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.h"
#include "render/canvas.h"
#include "render/internal/axes.h"

namespace shoal::render {

Image RenderSweepPlot(Renderer& renderer, const std::vector<SweepSeries>& series,
                      const SweepPlotOptions& o) {
  ValidatePlotFrame(o.frame);
  if (series.empty()) throw InputError("sweep plot: no series to draw");
  double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo, ylo = xlo, yhi = -xlo;
  for (const SweepSeries& s : series) {
    if (s.x.size() != s.mean.size() || s.x.size() != s.stddev.size()) {
      throw InputError("sweep plot: series '" + s.label + "' has " + std::to_string(s.x.size()) +
                       " x, " + std::to_string(s.mean.size()) + " means and " +
                       std::to_string(s.stddev.size()) + " standard deviations; need equal counts");
    }
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!(s.stddev[i] >= 0) || !std::isfinite(s.stddev[i])) {
        throw InputError("sweep plot: series '" + s.label + "': stddev[" + std::to_string(i) +
                         "] = " + std::to_string(s.stddev[i]) + "; must be finite and >= 0");
      }
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.mean[i])) continue;
      xlo = std::min(xlo, s.x[i]);
      xhi = std::max(xhi, s.x[i]);
      ylo = std::min(ylo, s.mean[i] - s.stddev[i]);
      yhi = std::max(yhi, s.mean[i] + s.stddev[i]);
    }
  }
  if (!(xlo <= xhi)) throw InputError("sweep plot: no finite point to draw");
  internal::PadRange(&xlo, &xhi, 0.04);
  internal::PadRange(&ylo, &yhi, 0.06);
  const internal::Style st = internal::Style::ForSize(o.frame.width, o.frame.height);
  Canvas c(renderer, o.frame.width, o.frame.height);
  const internal::Frame f = internal::PlotFrame(c, st, o.frame, xlo, xhi, ylo, yhi, o.y_label,
                                                st.tick_px * 1.5);
  internal::DrawAxes(c, f, st, o.x_label, o.y_label, true);
  std::vector<internal::LegendEntry> legend;
  const double cap = std::max(3.0, st.tick_px * 0.35), r = std::max(3.0, st.tick_px * 0.28);
  for (size_t k = 0; k < series.size(); ++k) {
    const SweepSeries& s = series[k];
    const Color color = internal::SeriesColor(static_cast<int>(k));
    if (o.connect) internal::DrawSeriesLine(c, f, s.x, s.mean, st.line_w, color.WithAlpha(0.8f));
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.mean[i])) continue;
      const double px = std::round(f.X(s.x[i]) - 0.5) + 0.5;  // crisp 1-px bars
      const double ya = f.Y(s.mean[i] - s.stddev[i]), yb = f.Y(s.mean[i] + s.stddev[i]);
      c.Line({px, ya}, {px, yb}, st.line_w, color);
      c.Line({px - cap, ya}, {px + cap, ya}, st.line_w, color);
      c.Line({px - cap, yb}, {px + cap, yb}, st.line_w, color);
      c.FillCircle({px, f.Y(s.mean[i])}, r + 1, Color::Hex(0xffffff));
      c.FillCircle({px, f.Y(s.mean[i])}, r, color);
    }
    legend.push_back({s.label, color, o.connect ? internal::LegendMark::kLineMarker
                                                : internal::LegendMark::kMarker});
  }
  c.StrokeRect(f.x0, f.y0, f.x1, f.y1, st.frame_w, internal::Ink());
  std::vector<Vec2> data;
  for (const SweepSeries& s : series) {
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.mean[i])) continue;
      for (double k : {-1.0, -0.5, 0.0, 0.5, 1.0}) data.push_back({f.X(s.x[i]), f.Y(s.mean[i] + k * s.stddev[i])});
    }
  }
  internal::DrawLegend(c, f, st, legend, data);
  internal::DrawTitle(c, st, o.frame.title, o.frame.subtitle);
  return c.Finish();
}

}  // namespace shoal::render
