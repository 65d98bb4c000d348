#pragma once
/// Bifurcation diagrams: millions of (parameter, state) points, alpha-blended so that the
/// density of the attractor shows.

#include <string>
#include <vector>

#include "render/canvas.h"
#include "render/image.h"
#include "render/plot_common.h"
#include "render/renderer.h"

namespace shoal::render {

/// Options of RenderBifurcationPlot.
struct BifurcationPlotOptions {
  PlotFrameOptions frame;
  std::string parameter_label = "α";  ///< x axis
  std::string state_label = "x";      ///< y axis
  /// Opacity of one point; <= 0 picks clamp(0.3 plot area [px] / points, 0.01, 0.9): a pixel
  /// hit as often as the average pixel stays translucent and dense regions saturate gradually.
  double point_alpha = 0;
  Color color = Color::Hex(0x08306b);
};

/// Renders points (parameter[i], state[i]) as 1-px points, each blended with opacity
/// point_alpha (a pixel hit n times gets coverage 1 - (1 - alpha)^n, exactly what blending
/// n points gives). Non-finite pairs are skipped.
/// Throws InputError when the lengths differ or no finite point remains.
Image RenderBifurcationPlot(Renderer& renderer, const std::vector<double>& parameter,
                            const std::vector<double>& state,
                            const BifurcationPlotOptions& options);

}  // namespace shoal::render
