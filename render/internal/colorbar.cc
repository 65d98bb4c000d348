#include "render/internal/colorbar.h"

#include <algorithm>
#include <cmath>

#include "render/ticks.h"

namespace shoal::render::internal {
namespace {

// Gap between the tick labels and the rotated title [px].
constexpr double kTitleGap = 6;

// Length of an arrow end [px] for a bar `w` px wide.
double ArrowLength(double w) { return std::round(0.9 * w); }

}  // namespace

std::vector<ColorBarTick> ColorBarTicks(const ColorScale& scale, double bar_h, const Style& s) {
  const int target = std::max(3, static_cast<int>(bar_h / (s.tick_px * 2.2)));
  const double step = scale.TickStep(target);
  std::vector<double> ticks = scale.Ticks(target);
  std::stable_sort(ticks.begin(), ticks.end(), [](double a, double b) {
    return (a == 0) != (b == 0) ? a == 0 : std::fabs(a) > std::fabs(b);
  });
  auto ybar = [&](double v) { return scale.Normalize(v) * bar_h; };
  std::vector<ColorBarTick> kept;
  for (double v : ticks) {
    bool clear = true;
    for (const ColorBarTick& k : kept) clear = clear && std::fabs(ybar(v) - ybar(k.value)) >= 1.3 * s.tick_px;
    if (clear) kept.push_back({v, FormatTick(v, step)});
  }
  return kept;
}

int ColorBarTitlePx(FontAtlas& font, const std::string& title, double bar_h, const Style& s) {
  int px = s.label_px;
  while (px > 9 && font.Measure(title, px).width > bar_h) --px;
  return px;
}

double ColorBarLabelWidth(FontAtlas& font, const ColorScale& scale, double bar_h,
                          const std::string& title, const Style& s) {
  double max_w = 0;
  for (const ColorBarTick& t : ColorBarTicks(scale, bar_h, s)) {
    max_w = std::max(max_w, font.Measure(t.label, s.tick_px).width);
  }
  const TextExtent m = font.LineMetrics(ColorBarTitlePx(font, title, bar_h, s));
  return std::ceil(s.tick_len() + 4 + max_w + kTitleGap + m.ascent + m.descent);
}

std::vector<std::string> ColorBarNotes(const ColorScale& scale) {
  if (scale.kind() == ScaleKind::kSymLog) {
    return {"symlog,", "linear ±" + FormatTick(scale.linthresh(), 0)};
  }
  if (scale.kind() == ScaleKind::kLog) return {"log scale"};
  return {};
}

int ColorBarNotePx(const Style& s) { return std::max(9, s.tick_px - 2); }

double ColorBarNotesHeight(const ColorScale& scale, const Style& s) {
  const size_t n = ColorBarNotes(scale).size();
  return n == 0 ? 0.0 : std::ceil(s.tick_px * 0.5 + ColorBarNotePx(s) * 1.3 * static_cast<double>(n));
}

void DrawColorBar(Canvas& c, double x0, double y0, double x1, double y1, const ColorScale& scale,
                  ColormapKind cmap, const std::vector<double>& iso_levels,
                  const std::string& title, const Style& s, ColorBarExtend extend) {
  const Color ink = Ink();
  const double full_y0 = y0, full_y1 = y1;
  const double arrow = ArrowLength(x1 - x0);
  if (extend.high) y0 += arrow;
  if (extend.low) y1 -= arrow;
  constexpr int kBarCells = 256;
  std::vector<float> t(kBarCells);
  for (int j = 0; j < kBarCells; ++j) t[static_cast<size_t>(j)] = (j + 0.5f) / kBarCells;
  c.ColormappedImage(x0, y0, x1, y1, 1, kBarCells, t, cmap, true, {});
  // Arrow ends in the end colours: values beyond the range are drawn in them.
  auto end_color = [&](double tt) {
    const Rgba8 e = MapColor(cmap, tt);
    return Color{e.r / 255.0f, e.g / 255.0f, e.b / 255.0f, 1.0f};
  };
  const double xm = 0.5 * (x0 + x1);
  if (extend.high) {
    const std::vector<Vec2> tri{{x0, y0}, {x1, y0}, {xm, full_y0}};
    c.FillTriangles(tri, end_color(1.0));
    c.Polyline(tri, s.frame_w, ink, true);
  }
  if (extend.low) {
    const std::vector<Vec2> tri{{x0, y1}, {x1, y1}, {xm, full_y1}};
    c.FillTriangles(tri, end_color(0.0));
    c.Polyline(tri, s.frame_w, ink, true);
  }
  auto ybar = [&](double v) { return y1 - scale.Normalize(v) * (y1 - y0); };
  for (double v : iso_levels) {
    c.Line({x0, ybar(v)}, {x1, ybar(v)}, 1.0, Color::Hex(0x202020, 0.7f));
  }
  c.StrokeRect(x0, y0, x1, y1, s.frame_w, ink);
  const double tick_len = s.tick_len();
  double max_w = 0;
  for (const ColorBarTick& k : ColorBarTicks(scale, y1 - y0, s)) {
    const double y = ybar(k.value);
    c.Line({x1, y}, {x1 + tick_len, y}, s.frame_w, ink);
    max_w = std::max(max_w, c.MeasureText(k.label, s.tick_px).width);
    c.Text(x1 + tick_len + 4, y, k.label, s.tick_px, ink, HAlign::kLeft, VAlign::kMiddle);
  }
  // The title, rotated, right of the labels (its top towards the labels).
  const int title_px = ColorBarTitlePx(c.font(), title, full_y1 - full_y0, s);
  c.Text(x1 + tick_len + 4 + max_w + kTitleGap, 0.5 * (full_y0 + full_y1), title, title_px, ink,
         HAlign::kCenter, VAlign::kTop, true);
  // The scale kind under the bar, in short lines.
  const int note_px = ColorBarNotePx(s);
  const Color grey = Color::Hex(0x555555);
  double y = full_y1 + s.tick_px * 0.5;
  for (const std::string& note : ColorBarNotes(scale)) {
    const double nx = std::min(x0, c.width() - s.edge() - c.MeasureText(note, note_px).width);
    c.Text(nx, y, note, note_px, grey, HAlign::kLeft, VAlign::kTop);
    y += note_px * 1.3;
  }
}

}  // namespace shoal::render::internal
