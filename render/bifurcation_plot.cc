#include "render/bifurcation_plot.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.h"
#include "render/internal/axes.h"

namespace shoal::render {

Image RenderBifurcationPlot(Renderer& renderer, const std::vector<double>& p,
                            const std::vector<double>& x, const BifurcationPlotOptions& o) {
  ValidatePlotFrame(o.frame);
  if (p.size() != x.size()) {
    throw InputError("bifurcation plot: " + std::to_string(p.size()) + " parameter values but " +
                     std::to_string(x.size()) + " states");
  }
  double plo = std::numeric_limits<double>::infinity(), phi = -plo, xlo = plo, xhi = -plo;
  size_t count = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (!std::isfinite(p[i]) || !std::isfinite(x[i])) continue;
    plo = std::min(plo, p[i]);
    phi = std::max(phi, p[i]);
    xlo = std::min(xlo, x[i]);
    xhi = std::max(xhi, x[i]);
    ++count;
  }
  if (count == 0) throw InputError("bifurcation plot: no finite (parameter, state) point");
  if (plo == phi) internal::PadRange(&plo, &phi, 0);
  internal::PadRange(&xlo, &xhi, 0.03);
  const internal::Style st = internal::Style::ForSize(o.frame.width, o.frame.height);
  Canvas c(renderer, o.frame.width, o.frame.height);
  const internal::Frame f = internal::PlotFrame(c, st, o.frame, plo, phi, xlo, xhi, o.state_label,
                                                st.tick_px * 1.5);
  // Alpha blending of n points of opacity a over the background gives coverage 1 - (1 - a)^n
  // (Porter & Duff "over", applied n times); computing it from per-pixel counts is exact,
  // order-independent and fast for millions of points.
  // One texel per pixel: the image spans the whole pixels inside the frame's edges.
  const double ix0 = std::ceil(f.x0), iy0 = std::ceil(f.y0);
  const int w = static_cast<int>(std::lround(std::floor(f.x1) - ix0));
  const int h = static_cast<int>(std::lround(std::floor(f.y1) - iy0));
  const double area = static_cast<double>(w) * h;
  const double alpha = o.point_alpha > 0 ? std::min(o.point_alpha, 1.0)
                                         : std::clamp(0.3 * area / static_cast<double>(count), 0.01, 0.9);
  std::vector<uint32_t> counts(static_cast<size_t>(w) * static_cast<size_t>(h), 0);
  for (size_t i = 0; i < p.size(); ++i) {
    if (!std::isfinite(p[i]) || !std::isfinite(x[i])) continue;
    // Halves keep spans beyond 1.8e308 finite (exact scaling otherwise).
    const double px = (0.5 * p[i] - 0.5 * plo) / (0.5 * phi - 0.5 * plo) * w;
    const double py = (0.5 * xhi - 0.5 * x[i]) / (0.5 * xhi - 0.5 * xlo) * h;
    const int ix = std::clamp(static_cast<int>(px), 0, w - 1), iy = std::clamp(static_cast<int>(py), 0, h - 1);
    ++counts[static_cast<size_t>(iy) * static_cast<size_t>(w) + static_cast<size_t>(ix)];
  }
  std::vector<uint8_t> cover(counts.size());
  const double log_keep = std::log1p(-std::min(alpha, 1.0 - 1e-12));
  for (size_t i = 0; i < counts.size(); ++i) {
    const double a = counts[i] == 0 ? 0.0 : 1.0 - std::exp(log_keep * counts[i]);
    cover[i] = static_cast<uint8_t>(std::lround(255.0 * a));
  }
  c.AlphaImage(ix0, iy0, ix0 + w, iy0 + h, w, h, cover, o.color.WithAlpha(1.0f));
  // Axes over the points; cover overflow outside the frame.
  internal::DrawAxes(c, f, st, o.parameter_label, o.state_label, false);
  internal::DrawTitle(c, st, o.frame.title, o.frame.subtitle);
  return c.Finish();
}

}  // namespace shoal::render
