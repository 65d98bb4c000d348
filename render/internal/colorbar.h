#pragma once
// A vertical colour bar with ticks at round values, isoline marks and the quantity label.
#include <vector>

#include "render/canvas.h"
#include "render/color_scale.h"
#include "render/internal/axes.h"
#include "render/quantity.h"

namespace shoal::render::internal {

void DrawColorBar(Canvas& c, double x0, double y0, double x1, double y1, const ColorScale& scale,
                  ColormapKind cmap, const std::vector<double>& iso_levels, const QuantityInfo& q,
                  const Style& s);

}  // namespace shoal::render::internal
