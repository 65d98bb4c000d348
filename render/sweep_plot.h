#pragma once
/// Sweep curves with error bars (mean ± standard deviation over attempts), as in the paper's
/// fig:Coll (x_{n-1}/x_n against the number of devices m or the spread e).

#include <string>
#include <vector>

#include "render/image.h"
#include "render/plot_common.h"
#include "render/renderer.h"

namespace shoal::render {

/// One curve: at each x, the mean and standard deviation of the swept statistic.
struct SweepSeries {
  std::string label;
  std::vector<double> x, mean, stddev;  ///< equal lengths; stddev >= 0
};

/// Options of RenderSweepPlot.
struct SweepPlotOptions {
  PlotFrameOptions frame;
  std::string x_label;
  std::string y_label;
  bool connect = true;  ///< join the means with lines
};

/// Renders markers at the means, vertical error bars with caps spanning mean ± stddev, and a
/// legend. Throws InputError for no series, unequal lengths or a negative / non-finite stddev.
Image RenderSweepPlot(Renderer& renderer, const std::vector<SweepSeries>& series,
                      const SweepPlotOptions& options);

}  // namespace shoal::render
