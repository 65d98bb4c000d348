#pragma once
// A vertical colour bar with ticks at round values, isoline marks, the quantity label, the
// scale kind under it and arrow ends when data lie beyond the range.
#include <string>
#include <vector>

#include "render/canvas.h"
#include "render/color_scale.h"
#include "render/font_atlas.h"
#include "render/internal/axes.h"

namespace shoal::render::internal {

struct ColorBarTick {
  double value;
  std::string label;
};
// The ticks a bar of height `bar_h` [px] shows: round values about 2.2 label heights apart,
// thinned so that labels stay 1.3 line heights apart (0 first, then the largest magnitudes).
std::vector<ColorBarTick> ColorBarTicks(const ColorScale& scale, double bar_h, const Style& s);

// The title's font size: the label size, smaller when the title is longer than the bar.
int ColorBarTitlePx(FontAtlas& font, const std::string& title, double bar_h, const Style& s);

// Width [px] right of the bar's x1 that DrawColorBar uses (ticks, labels, rotated title).
double ColorBarLabelWidth(FontAtlas& font, const ColorScale& scale, double bar_h,
                          const std::string& title, const Style& s);

// The notes under the bar: "symlog," + "linear ±0.002", or "log scale", or none.
std::vector<std::string> ColorBarNotes(const ColorScale& scale);
// Their font size and the height they take below the bar [px] (0 without notes).
int ColorBarNotePx(const Style& s);
double ColorBarNotesHeight(const ColorScale& scale, const Style& s);

// Arrow ends: data below vmin / above vmax (drawn in the end colours).
struct ColorBarExtend {
  bool low = false, high = false;
};

// Draws the bar in [x0, x1] x [y0, y1] (shortened by an arrow at each extended end).
void DrawColorBar(Canvas& c, double x0, double y0, double x1, double y1, const ColorScale& scale,
                  ColormapKind cmap, const std::vector<double>& iso_levels,
                  const std::string& title, const Style& s, ColorBarExtend extend = {});

}  // namespace shoal::render::internal
