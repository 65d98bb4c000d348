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
  // About one tick per 2.2 label heights.
  const int target = std::max(3, static_cast<int>((y1 - y0) / (s.tick_px * 2.2)));
  double max_w = 0;
  const double step = scale.TickStep(target);
  // Keep labels at least 1.3 line heights apart: 0 first, then the largest magnitudes.
  std::vector<double> ticks = scale.Ticks(target);
  std::stable_sort(ticks.begin(), ticks.end(), [](double a, double b) {
    return (a == 0) != (b == 0) ? a == 0 : std::fabs(a) > std::fabs(b);
  });
  std::vector<double> kept;
  for (double v : ticks) {
    bool clear = true;
    for (double k : kept) clear = clear && std::fabs(ybar(v) - ybar(k)) >= 1.3 * s.tick_px;
    if (clear) kept.push_back(v);
  }
  for (double v : kept) {
    const double y = ybar(v);
    c.Line({x1, y}, {x1 + tick_len, y}, s.frame_w, ink);
    const std::string label = FormatTick(v, step);
    max_w = std::max(max_w, c.MeasureText(label, s.tick_px).width);
    c.Text(x1 + tick_len + 4, y, label, s.tick_px, ink, HAlign::kLeft, VAlign::kMiddle);
  }
  c.Text(x1 + tick_len + 10 + max_w, 0.5 * (y0 + y1), q.symbol + " [" + q.unit + "]", s.label_px,
         ink, HAlign::kCenter, VAlign::kTop, true);
  // The scale kind under the bar, in two short lines.
  std::string note1, note2;
  if (scale.kind() == ScaleKind::kSymLog) {
    note1 = "symlog,";
    note2 = "linear ±" + FormatTick(scale.linthresh(), 0);
  }
  if (scale.kind() == ScaleKind::kLog) note1 = "log scale";
  const int note_px = std::max(9, s.tick_px - 2);
  const Color grey = Color::Hex(0x555555);
  const double note_w = std::max(c.MeasureText(note1, note_px).width, c.MeasureText(note2, note_px).width);
  const double nx = std::min(x0, c.width() - 3 - note_w);  // stay inside the picture
  if (!note1.empty()) c.Text(nx, y1 + s.tick_px * 0.5, note1, note_px, grey, HAlign::kLeft, VAlign::kTop);
  if (!note2.empty()) {
    c.Text(nx, y1 + s.tick_px * 0.5 + note_px * 1.3, note2, note_px, grey, HAlign::kLeft, VAlign::kTop);
  }
}

}  // namespace shoal::render::internal
