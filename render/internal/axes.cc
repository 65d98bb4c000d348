#include "render/internal/axes.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "render/ticks.h"

namespace shoal::render::internal {

Style Style::ForSize(int width, int height) {
  const double k = std::min(height / 768.0, width / 1024.0);
  Style s;
  // Small pictures keep legible text: at least 11 / 12 / 13 px.
  s.tick_px = std::clamp(static_cast<int>(std::lround(15 * k)), 11, 60);
  s.label_px = std::clamp(static_cast<int>(std::lround(17 * k)), 12, 68);
  s.title_px = std::clamp(static_cast<int>(std::lround(20 * k)), 13, 80);
  s.line_w = std::max(1.0, 1.5 * k);
  s.frame_w = std::max(1.0, 1.2 * k);
  return s;
}

Color SeriesColor(int i) {
  static constexpr uint32_t kPalette[8] = {0x0072B2, 0xD55E00, 0x009E73, 0xCC79A7,
                                           0xE69F00, 0x56B4E9, 0x000000, 0xF0E442};
  return Color::Hex(kPalette[static_cast<size_t>(((i % 8) + 8) % 8)]);
}

void PadRange(double* lo, double* hi, double pad) {
  if (!(std::isfinite(*lo) && std::isfinite(*hi)) || *lo > *hi) {
    *lo = 0;
    *hi = 1;
    return;
  }
  static constexpr double kMax = std::numeric_limits<double>::max();
  auto clamp = [](double v) { return std::clamp(v, -kMax, kMax); };
  if (*hi - *lo <= 1e-300) {
    const double m = std::max(std::fabs(*lo) * 0.1, 0.5);
    *lo = clamp(*lo - m);
    *hi = clamp(*hi + m);
    return;
  }
  const double half_span = 0.5 * *hi - 0.5 * *lo;  // finite for any finite lo, hi
  *lo = clamp(*lo - 2 * pad * half_span);
  *hi = clamp(*hi + 2 * pad * half_span);
}

AxisTicks YTicks(double ylo, double yhi, double frame_h, const Style& s) {
  const int target = std::max(3, static_cast<int>(frame_h / (s.tick_px * 3.5)));
  return {LinearTicks(ylo, yhi, target), NiceStep(ylo, yhi, target)};
}

AxisTicks XTicks(double xlo, double xhi, double frame_w, const Style& s) {
  const int target = std::max(3, static_cast<int>(frame_w / (s.tick_px * 6)));
  return {LinearTicks(xlo, xhi, target), NiceStep(xlo, xhi, target)};
}

namespace {

// Gap between the y tick labels and the rotated y label [px].
double YLabelGap(const Style& s) { return std::round(s.label_px * 0.5); }

}  // namespace

double YAxisWidth(FontAtlas& font, const Style& s, double ylo, double yhi, double frame_h,
                  const std::string& ylabel, bool yticks) {
  double w = s.tick_len();
  if (yticks) {
    const AxisTicks t = YTicks(ylo, yhi, frame_h, s);
    double max_label = 0;
    for (double v : t.values) {
      max_label = std::max(max_label, font.Measure(FormatTick(v, t.step), s.tick_px).width);
    }
    w += 4 + max_label;
  }
  if (!ylabel.empty()) {
    const TextExtent m = font.LineMetrics(s.label_px);
    w += YLabelGap(s) + m.ascent + m.descent;
  }
  return std::ceil(w);
}

double XAxisHeight(FontAtlas& font, const Style& s, bool has_label) {
  const TextExtent tick = font.LineMetrics(s.tick_px);
  double h = s.tick_len() + 2 + tick.ascent + tick.descent;
  if (has_label) {
    const TextExtent lab = font.LineMetrics(s.label_px);
    h = s.tick_len() + s.tick_px * 1.5 + 6 + lab.ascent + lab.descent;
  }
  return std::ceil(h);
}

double TitleHeight(const Style& s, const std::string& title,
                   const std::vector<std::string>& sublines) {
  double h = title.empty() ? 0 : s.title_px * 1.25;
  for (const std::string& line : sublines) {
    if (!line.empty()) h += s.tick_px * 1.35;
  }
  return std::ceil(h);
}

void DrawAxes(Canvas& c, const Frame& f, const Style& s, const std::string& xlabel,
              const std::string& ylabel, bool grid, bool yticks) {
  const Color ink = Ink();
  const Color grid_color = Color::Hex(0xe6e6e6);
  const double tick_len = s.tick_len();
  const AxisTicks xt = XTicks(f.xlo, f.xhi, f.x1 - f.x0, s);
  AxisTicks yt;
  if (yticks) yt = YTicks(f.ylo, f.yhi, f.y1 - f.y0, s);
  if (grid) {
    for (double x : xt.values) c.Line({f.X(x), f.y0}, {f.X(x), f.y1}, 1.0, grid_color);
    for (double y : yt.values) c.Line({f.x0, f.Y(y)}, {f.x1, f.Y(y)}, 1.0, grid_color);
  }
  for (double x : xt.values) {
    const double px = f.X(x);
    c.Line({px, f.y1}, {px, f.y1 + tick_len}, s.frame_w, ink);
    c.Text(px, f.y1 + tick_len + 2, FormatTick(x, xt.step), s.tick_px, ink, HAlign::kCenter,
           VAlign::kTop);
  }
  double max_label = 0;
  for (double y : yt.values) {
    const double py = f.Y(y);
    c.Line({f.x0 - tick_len, py}, {f.x0, py}, s.frame_w, ink);
    const std::string label = FormatTick(y, yt.step);
    max_label = std::max(max_label, c.MeasureText(label, s.tick_px).width);
    c.Text(f.x0 - tick_len - 4, py, label, s.tick_px, ink, HAlign::kRight, VAlign::kMiddle);
  }
  c.StrokeRect(f.x0, f.y0, f.x1, f.y1, s.frame_w, ink);
  if (!xlabel.empty()) {
    c.Text(0.5 * (f.x0 + f.x1), f.y1 + tick_len + s.tick_px * 1.5 + 6, xlabel, s.label_px, ink,
           HAlign::kCenter, VAlign::kTop);
  }
  if (!ylabel.empty()) {
    // Rotated text with its bottom (descent side) at x extends ascent + descent to the left.
    const double x = f.x0 - tick_len - (yticks ? 4 + max_label : 0) - YLabelGap(s);
    c.Text(x, 0.5 * (f.y0 + f.y1), ylabel, s.label_px, ink, HAlign::kCenter, VAlign::kBottom, true);
  }
}

void DrawTitleLines(Canvas& c, const Style& s, const std::string& title,
                    const std::vector<std::string>& sublines, double top, double centre_x) {
  double y = std::round(top);
  if (!title.empty()) {
    c.Text(centre_x, y, title, s.title_px, Ink(), HAlign::kCenter, VAlign::kTop);
    y += s.title_px * 1.25;
  }
  for (const std::string& line : sublines) {
    if (line.empty()) continue;
    c.Text(centre_x, std::round(y + s.tick_px * 0.1), line, s.tick_px, Color::Hex(0x555555),
           HAlign::kCenter, VAlign::kTop);
    y += s.tick_px * 1.35;
  }
}

void DrawTitle(Canvas& c, const Style& s, const std::string& title, const std::string& subtitle,
               double top) {
  DrawTitleLines(c, s, title, {subtitle}, top >= 0 ? top : s.edge(), c.width() * 0.5);
}

Frame PlotFrame(Canvas& c, const Style& s, const PlotFrameOptions& o, double xlo, double xhi,
                double ylo, double yhi, const std::string& ylabel, double right,
                double top_extra) {
  const double top = s.edge() + TitleHeight(s, o.title, {o.subtitle}) + s.tick_px * 0.6 + top_extra;
  const double bottom = o.height - s.edge() - XAxisHeight(c.font(), s, true);
  const double left = s.edge() + YAxisWidth(c.font(), s, ylo, yhi, bottom - top, ylabel);
  // Edges on pixel centres: 1-px frame lines and ticks stay crisp.
  return Frame{std::round(left) + 0.5, std::round(top) + 0.5, std::round(o.width - right) + 0.5,
               std::round(bottom) + 0.5, xlo, xhi, ylo, yhi};
}

void HaloText(Canvas& c, double x, double y, const std::string& text, int px, Color ink,
              Color halo, HAlign h, VAlign v) {
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      if (dx != 0 || dy != 0) c.Text(x + dx, y + dy, text, px, halo, h, v);
    }
  }
  c.Text(x, y, text, px, ink, h, v);
}

void DrawLegend(Canvas& c, const Frame& f, const Style& s, const std::vector<LegendEntry>& entries,
                const std::vector<Vec2>& data) {
  if (entries.empty()) return;
  const double pad = s.tick_px * 0.6, line_len = s.tick_px * 2.0, row = s.tick_px * 1.5;
  double text_w = 0;
  for (const auto& e : entries) text_w = std::max(text_w, c.MeasureText(e.label, s.tick_px).width);
  const double w = pad * 3 + line_len + text_w, h = pad * 2 + row * static_cast<double>(entries.size());
  const double xs[2] = {std::round(f.x1 - w - 10), std::round(f.x0 + 10)};
  const double ys[2] = {std::round(f.y0 + 10), std::round(f.y1 - h - 10)};
  double x0 = xs[0], y0 = ys[0];
  long best = -1;
  for (int corner : {0, 1, 2, 3}) {  // TR, TL, BR, BL
    const double cx = xs[corner % 2], cy = ys[corner / 2];
    long hits = 0;
    for (const Vec2& p : data) hits += p.x >= cx && p.x <= cx + w && p.y >= cy && p.y <= cy + h;
    if (best < 0 || hits < best) {
      best = hits;
      x0 = cx;
      y0 = cy;
    }
  }
  c.FillRect(x0, y0, x0 + w, y0 + h, Color{1, 1, 1, 0.88f});
  c.StrokeRect(x0, y0, x0 + w, y0 + h, 1.0, Color::Hex(0xb0b0b0));
  for (size_t i = 0; i < entries.size(); ++i) {
    const auto& e = entries[i];
    const double cy = y0 + pad + row * (static_cast<double>(i) + 0.5);
    const double lx0 = x0 + pad, lx1 = lx0 + line_len;
    if (e.mark == LegendMark::kLine || e.mark == LegendMark::kLineMarker) {
      c.Line({lx0, cy}, {lx1, cy}, s.line_w * 1.3, e.color);
    }
    if (e.mark == LegendMark::kMarker || e.mark == LegendMark::kLineMarker) {
      c.FillCircle({0.5 * (lx0 + lx1), cy}, s.tick_px * 0.3, e.color);
    }
    if (e.mark == LegendMark::kPoint) {
      c.FillRect(0.5 * (lx0 + lx1) - 3, cy - 3, 0.5 * (lx0 + lx1) + 3, cy + 3, e.color.WithAlpha(1));
    }
    c.Text(lx1 + pad, cy, e.label, s.tick_px, Ink(), HAlign::kLeft, VAlign::kMiddle);
  }
}

}  // namespace shoal::render::internal

namespace shoal::render::internal {

void DrawSeriesLine(Canvas& c, const Frame& f, const std::vector<double>& x,
                    const std::vector<double>& y, double w, Color color) {
  const size_t n = std::min(x.size(), y.size());
  const double cols = std::max(1.0, f.x1 - f.x0);
  std::vector<Vec2> run;
  auto flush = [&] {
    if (run.size() >= 2) c.Polyline(run, w, color);
    if (run.size() == 1) c.FillCircle(run[0], w, color);
    run.clear();
  };
  // Decimate only when there are many samples per pixel column.
  const bool decimate = static_cast<double>(n) > 4 * cols;
  long col = -1;
  double cmin = 0, cmax = 0, cmin_x = 0, cmax_x = 0;
  auto emit_col = [&] {
    if (col < 0) return;
    if (cmin_x <= cmax_x) {
      run.push_back({f.X(cmin_x), f.Y(cmin)});
      if (cmax != cmin) run.push_back({f.X(cmax_x), f.Y(cmax)});
    } else {
      run.push_back({f.X(cmax_x), f.Y(cmax)});
      if (cmax != cmin) run.push_back({f.X(cmin_x), f.Y(cmin)});
    }
  };
  for (size_t i = 0; i < n; ++i) {
    const bool ok = std::isfinite(x[i]) && std::isfinite(y[i]) && x[i] >= f.xlo && x[i] <= f.xhi;
    if (!ok) {
      if (decimate) emit_col();
      col = -1;
      flush();
      continue;
    }
    if (!decimate) {
      run.push_back({f.X(x[i]), f.Y(y[i])});
      continue;
    }
    const long k = static_cast<long>(std::floor(f.X(x[i])));
    if (k != col) {
      emit_col();
      col = k;
      cmin = cmax = y[i];
      cmin_x = cmax_x = x[i];
    } else {
      if (y[i] < cmin) {
        cmin = y[i];
        cmin_x = x[i];
      }
      if (y[i] > cmax) {
        cmax = y[i];
        cmax_x = x[i];
      }
    }
  }
  if (decimate) emit_col();
  flush();
}

size_t SamplesInView(const Frame& f, const std::vector<double>& x, const std::vector<double>& y) {
  size_t n = 0;
  for (size_t i = 0; i < std::min(x.size(), y.size()); ++i) {
    n += std::isfinite(x[i]) && std::isfinite(y[i]) && x[i] >= f.xlo && x[i] <= f.xhi;
  }
  return n;
}

bool UseEnvelope(EnvelopeMode mode, size_t samples, const Frame& f) {
  switch (mode) {
    case EnvelopeMode::kOn:
      return true;
    case EnvelopeMode::kOff:
      return false;
    case EnvelopeMode::kAuto:
      break;
  }
  // Fewer than 3 px per sample: a polyline's zig-zags would lie closer than its width.
  return 3.0 * static_cast<double>(samples) > std::max(1.0, std::floor(f.x1 - f.x0));
}

void DrawSeriesEnvelope(Canvas& c, const Frame& f, const std::vector<double>& x,
                        const std::vector<double>& y, double w, Color color) {
  const size_t n = std::min(x.size(), y.size());
  auto in_view = [&](size_t i) {
    return std::isfinite(x[i]) && std::isfinite(y[i]) && x[i] >= f.xlo && x[i] <= f.xhi;
  };
  const size_t samples = SamplesInView(f, x, y);
  if (samples == 0) return;
  // Bins of whole pixel columns, at least as wide as the mean sample spacing, so that with the
  // sample before it every bin holds >= 2 samples: an oscillation of any period shows as the
  // band between its extremes.
  const double px0 = std::floor(f.x0), px1 = std::ceil(f.x1);
  const double spacing = (f.x1 - f.x0) / static_cast<double>(samples);
  const double bin = std::max(1.0, std::ceil(spacing));
  long current = -1;
  double lo = 0, hi = 0;
  bool have_prev = false;  // a previous sample in view, no break since
  Vec2 prev{};
  auto emit = [&] {
    if (current < 0) return;
    const double x0 = px0 + static_cast<double>(current) * bin;
    const double pad = std::max(0.0, 0.5 * (w - (hi - lo)));  // at least w px tall
    c.FillRect(x0, lo - pad, std::min(x0 + bin, px1), hi + pad, color);
  };
  for (size_t i = 0; i < n; ++i) {
    if (!in_view(i)) {
      emit();
      current = -1;
      have_prev = false;
      continue;
    }
    const Vec2 p{f.X(x[i]), f.Y(y[i])};
    const long k = std::max(0L, static_cast<long>(std::floor((p.x - px0) / bin)));
    if (k != current) {
      emit();
      const bool next_bin = have_prev && k == current + 1;
      // A jump over empty bins is bridged by a line from the previous sample.
      if (have_prev && !next_bin) c.Line(prev, p, w, color);
      current = k;
      lo = hi = p.y;
      // The band of the next bin starts at the previous sample: continuous between bins.
      if (next_bin) {
        lo = std::min(lo, prev.y);
        hi = std::max(hi, prev.y);
      }
    } else {
      lo = std::min(lo, p.y);
      hi = std::max(hi, p.y);
    }
    prev = p;
    have_prev = true;
  }
  emit();
}

bool DrawSeries(Canvas& c, const Frame& f, const std::vector<double>& x,
                const std::vector<double>& y, double w, Color color, EnvelopeMode mode) {
  if (UseEnvelope(mode, SamplesInView(f, x, y), f)) {
    DrawSeriesEnvelope(c, f, x, y, w, color);
    return true;
  }
  DrawSeriesLine(c, f, x, y, w, color);
  return false;
}

void DrawEvents(Canvas& c, const Frame& f, const Style& s, const std::vector<EventMark>& events) {
  const Color ec = Color::Hex(0x7a1f1f);
  for (const EventMark& e : events) {
    if (!(e.x >= f.xlo && e.x <= f.xhi)) continue;
    const double px = std::round(f.X(e.x)) + 0.5;
    c.DashedPolyline({{px, f.y0}, {px, f.y1}}, 1.3, 6, 4, ec);
    c.Text(px, f.y0 - 4, e.label, s.tick_px, ec, HAlign::kCenter, VAlign::kBottom);
  }
}

}  // namespace shoal::render::internal
