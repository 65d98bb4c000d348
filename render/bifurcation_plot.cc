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
  const double top = st.title_px * (o.frame.subtitle.empty() ? 2.4 : 3.4);
  internal::Frame f{st.tick_px * 6.5 + 10, top, o.frame.width - st.tick_px * 1.5,
                    o.frame.height - st.tick_px * 4.4, plo, phi, xlo, xhi};
  const double area = (f.x1 - f.x0) * (f.y1 - f.y0);
  const double alpha = o.point_alpha > 0 ? std::min(o.point_alpha, 1.0)
                                         : std::clamp(area / static_cast<double>(count), 0.02, 0.9);
  // Points in chunks so that the vertex buffer stays moderate for millions of points.
  constexpr size_t kChunk = 1 << 18;
  std::vector<float> xy;
  xy.reserve(2 * std::min(count, kChunk));
  const Color col = o.color.WithAlpha(static_cast<float>(alpha));
  for (size_t i = 0; i < p.size(); ++i) {
    if (!std::isfinite(p[i]) || !std::isfinite(x[i])) continue;
    xy.push_back(static_cast<float>(f.X(p[i])));
    xy.push_back(static_cast<float>(f.Y(x[i])));
    if (xy.size() >= 2 * kChunk) {
      c.Points(xy, 1.0, col);
      xy.clear();
    }
  }
  if (!xy.empty()) c.Points(xy, 1.0, col);
  // Axes over the points; cover overflow outside the frame.
  internal::DrawAxes(c, f, st, o.parameter_label, o.state_label, false);
  internal::DrawTitle(c, st, o.frame.title, o.frame.subtitle);
  return c.Finish();
}

}  // namespace shoal::render
