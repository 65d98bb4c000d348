#pragma once
// Shared plot furniture: text sizes, palette, frames with ticks and labels, legends, titles.
#include <cmath>
#include <string>
#include <vector>

#include "render/canvas.h"
#include "render/font_atlas.h"
#include "render/plot_common.h"

namespace shoal::render::internal {

// Font sizes and line widths scaled to the picture height (768 px = reference).
struct Style {
  int tick_px = 15;
  int label_px = 17;
  int title_px = 20;
  double line_w = 1.5;
  double frame_w = 1.2;
  static Style ForSize(int width, int height);
  // Gap between the picture's edge and anything drawn [px].
  double edge() const { return std::round(tick_px * 0.5); }
  // Length of outward tick marks [px].
  double tick_len() const { return std::round(tick_px * 0.4); }
};

// A colour-blind-safe palette (Okabe & Ito 2008), cycled.
Color SeriesColor(int i);
inline Color Ink() { return Color::Hex(0x1a1a1a); }

// Data -> pixel mapping of a plot frame.
struct Frame {
  double x0, y0, x1, y1;  // pixel rectangle (top-left origin)
  double xlo, xhi, ylo, yhi;  // data ranges (y up)
  // Halves: exact scaling that keeps spans beyond 1.8e308 finite (any finite data range).
  double X(double x) const { return x0 + (0.5 * x - 0.5 * xlo) / (0.5 * xhi - 0.5 * xlo) * (x1 - x0); }
  double Y(double y) const { return y1 - (0.5 * y - 0.5 * ylo) / (0.5 * yhi - 0.5 * ylo) * (y1 - y0); }
};

// The y ticks DrawAxes puts on a frame of height `frame_h` [px] over [ylo, yhi].
struct AxisTicks {
  std::vector<double> values;
  double step = 1;  // for FormatTick
};
AxisTicks YTicks(double ylo, double yhi, double frame_h, const Style& s);
AxisTicks XTicks(double xlo, double xhi, double frame_w, const Style& s);

// Width [px] that DrawAxes uses left of a frame's x0 for the y axis (tick marks, tick labels,
// rotated y label), measured with `font`; the picture's edge gap not included.
double YAxisWidth(FontAtlas& font, const Style& s, double ylo, double yhi, double frame_h,
                  const std::string& ylabel, bool yticks = true);
// Height [px] that DrawAxes uses below a frame's y1 (tick marks, tick labels, x label).
double XAxisHeight(FontAtlas& font, const Style& s, bool has_label);
// Height [px] of the title block DrawTitle draws (title, optional subtitle lines), from its top.
double TitleHeight(const Style& s, const std::string& title,
                   const std::vector<std::string>& sublines);

// Frame border, outward ticks at round values with labels, axis labels; optional light grid.
// `yticks` false leaves the y axis unlabelled (the lane plot labels its own lanes).
void DrawAxes(Canvas& c, const Frame& f, const Style& s, const std::string& xlabel,
              const std::string& ylabel, bool grid, bool yticks = true);

// Title (and optional subtitle) centred at the top.
// `top` is the y of the title's top edge [px]; negative: the style's edge gap.
void DrawTitle(Canvas& c, const Style& s, const std::string& title, const std::string& subtitle,
               double top = -1);
// The same with any number of subtitle lines (empty lines skipped).
void DrawTitleLines(Canvas& c, const Style& s, const std::string& title,
                    const std::vector<std::string>& sublines, double top, double centre_x);

// A plot frame inside the picture: title block at the top, x axis below, y axis at the left
// (measured from the y range and label), `right` px kept free at the right.
// `top_extra` px are kept free between the title block and the frame (event labels).
Frame PlotFrame(Canvas& c, const Style& s, const PlotFrameOptions& frame, double xlo, double xhi,
                double ylo, double yhi, const std::string& ylabel, double right,
                double top_extra = 0);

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

// Sensible data range: [lo, hi] padded by `pad` of the span (or +-0.5 when empty), kept
// within the finite doubles (data near +-1.8e308 are padded up to the largest double).
void PadRange(double* lo, double* hi, double pad);

}  // namespace shoal::render::internal

namespace shoal::render::internal {

// Number of finite samples of y(x) inside the frame's x range.
size_t SamplesInView(const Frame& f, const std::vector<double>& x, const std::vector<double>& y);

// True when `mode` asks for an envelope of a series with `samples` in view: always for kOn,
// never for kOff, and for kAuto when there are fewer than 3 pixel columns per sample.
bool UseEnvelope(EnvelopeMode mode, size_t samples, const Frame& f);

// Draws y(x) as a polyline inside frame f, clipped to the frame's x range, broken at
// non-finite values; more than two samples per pixel column are reduced to the column's
// min and max (the envelope stays exact).
void DrawSeriesLine(Canvas& c, const Frame& f, const std::vector<double>& x,
                    const std::vector<double>& y, double w, Color color);

// Draws y(x) as its envelope: in bins of whole pixel columns (1 px, or the mean sample
// spacing rounded up when samples are sparser), the band from the smallest to the largest of
// the bin's samples and the sample before it (so the band is continuous and an oscillation
// fills the band between its extremes), at least `w` px tall; non-finite values break it.
void DrawSeriesEnvelope(Canvas& c, const Frame& f, const std::vector<double>& x,
                        const std::vector<double>& y, double w, Color color);

// DrawSeriesEnvelope or DrawSeriesLine as UseEnvelope decides; returns true for an envelope.
bool DrawSeries(Canvas& c, const Frame& f, const std::vector<double>& x,
                const std::vector<double>& y, double w, Color color, EnvelopeMode mode);

struct EventMark {
  double x;
  std::string label;
};
// Dashed vertical markers at each event time inside [f.xlo, f.xhi], labelled above the frame.
void DrawEvents(Canvas& c, const Frame& f, const Style& s, const std::vector<EventMark>& events);

}  // namespace shoal::render::internal
