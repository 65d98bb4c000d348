#pragma once
// Shared plot furniture: text sizes, palette, frames with ticks and labels, legends, titles.
#include <string>
#include <vector>

#include "render/canvas.h"

namespace shoal::render::internal {

// Font sizes and line widths scaled to the picture height (768 px = reference).
struct Style {
  int tick_px = 15;
  int label_px = 17;
  int title_px = 20;
  double line_w = 1.5;
  double frame_w = 1.2;
  static Style ForSize(int width, int height);
};

// A colour-blind-safe palette (Okabe & Ito 2008), cycled.
Color SeriesColor(int i);
inline Color Ink() { return Color::Hex(0x1a1a1a); }

// Data -> pixel mapping of a plot frame.
struct Frame {
  double x0, y0, x1, y1;  // pixel rectangle (top-left origin)
  double xlo, xhi, ylo, yhi;  // data ranges (y up)
  double X(double x) const { return x0 + (x - xlo) / (xhi - xlo) * (x1 - x0); }
  double Y(double y) const { return y1 - (y - ylo) / (yhi - ylo) * (y1 - y0); }
};

// Frame border, outward ticks at round values with labels, axis labels; optional light grid.
// `yticks` false leaves the y axis unlabelled (the lane plot labels its own lanes).
void DrawAxes(Canvas& c, const Frame& f, const Style& s, const std::string& xlabel,
              const std::string& ylabel, bool grid, bool yticks = true);

// Title (and optional subtitle) centred at the top.
// `top` is the y of the title's top edge [px]; negative: 0.6 title heights.
void DrawTitle(Canvas& c, const Style& s, const std::string& title, const std::string& subtitle,
               double top = -1);

// Text with a 1-px halo for legibility on colour.
void HaloText(Canvas& c, double x, double y, const std::string& text, int px, Color ink,
              Color halo, HAlign h, VAlign v);

enum class LegendMark { kLine, kMarker, kLineMarker, kPoint };
struct LegendEntry {
  std::string label;
  Color color;
  LegendMark mark = LegendMark::kLine;
};
// Legend box inside the frame, in the corner (top-right, top-left, bottom-right, bottom-left,
// in that order of preference) that covers the fewest of the `data` points [px].
void DrawLegend(Canvas& c, const Frame& f, const Style& s, const std::vector<LegendEntry>& entries,
                const std::vector<Vec2>& data = {});

// Sensible data range: [lo, hi] padded by `pad` of the span (or +-0.5 when empty).
void PadRange(double* lo, double* hi, double pad);

}  // namespace shoal::render::internal

namespace shoal::render::internal {

// Draws y(x) as a polyline inside frame f, clipped to the frame's x range, broken at
// non-finite values; more than two samples per pixel column are reduced to the column's
// min and max (the envelope stays exact).
void DrawSeriesLine(Canvas& c, const Frame& f, const std::vector<double>& x,
                    const std::vector<double>& y, double w, Color color);

struct EventMark {
  double x;
  std::string label;
};
// Dashed vertical markers at each event time inside [f.xlo, f.xhi], labelled above the frame.
void DrawEvents(Canvas& c, const Frame& f, const Style& s, const std::vector<EventMark>& events);

}  // namespace shoal::render::internal
