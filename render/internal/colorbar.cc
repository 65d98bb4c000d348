#include "render/internal/colorbar.h"

#include <algorithm>
#include <cmath>

#include "render/ticks.h"

namespace shoal::render::internal {

void DrawColorBar(Canvas& c, double x0, double y0, double x1, double y1, const ColorScale& scale,
                  ColormapKind cmap, const std::vector<double>& iso_levels, const QuantityInfo& q,
                  const Style& s) {
  constexpr int kBarCells = 256;
  std::vector<float> t(kBarCells);
  for (int j = 0; j < kBarCells; ++j) t[static_cast<size_t>(j)] = (j + 0.5f) / kBarCells;
  c.ColormappedImage(x0, y0, x1, y1, 1, kBarCells, t, cmap, true, {});
  const Color ink = Ink();
  auto ybar = [&](double v) { return y1 - scale.Normalize(v) * (y1 - y0); };
  for (double v : iso_levels) {
    c.Line({x0, ybar(v)}, {x1, ybar(v)}, 1.0, Color::Hex(0x202020, 0.7f));
  }
  c.StrokeRect(x0, y0, x1, y1, s.frame_w, ink);
  const double tick_len = std::round(s.tick_px * 0.4);
  double max_w = 0;
  const double step = scale.TickStep();
  for (double v : scale.Ticks()) {
    const double y = ybar(v);
    c.Line({x1, y}, {x1 + tick_len, y}, s.frame_w, ink);
    const std::string label = FormatTick(v, step);
    max_w = std::max(max_w, c.MeasureText(label, s.tick_px).width);
    c.Text(x1 + tick_len + 4, y, label, s.tick_px, ink, HAlign::kLeft, VAlign::kMiddle);
  }
  std::string label = q.symbol + " [" + q.unit + "]";
  if (scale.kind() == ScaleKind::kSymLog) label += ", symlog (linear below " + FormatTick(scale.linthresh(), 0) + ")";
  if (scale.kind() == ScaleKind::kLog) label += ", log";
  c.Text(x1 + tick_len + 10 + max_w, 0.5 * (y0 + y1), label, s.label_px, ink,
         HAlign::kCenter, VAlign::kTop, true);
}

}  // namespace shoal::render::internal
