#pragma once
/// Overlaid line plots with a legend, e.g. each dipole's impedance against time (current mode).

#include <string>
#include <vector>

#include "render/image.h"
#include "render/plot_common.h"
#include "render/renderer.h"

namespace shoal::render {

/// One curve: points (x[i], y[i]); non-finite y leaves a gap.
struct LineSeries {
  std::string label;
  std::vector<double> x, y;
};

/// Options of RenderLinePlot.
struct LinePlotOptions {
  PlotFrameOptions frame;
  std::string x_label = "time [s]";
  std::string y_label;
  bool grid = true;
  /// Dense curves: kAuto draws a series as its min/max envelope per pixel column when it has
  /// more samples in view than the frame has pixel columns (see EnvelopeMode).
  EnvelopeMode envelope = EnvelopeMode::kAuto;
};

/// The options of an impedance-against-time plot: y label "impedance |Z| [Ω]".
LinePlotOptions ImpedancePlotOptions();

/// Renders all series on one pair of axes with a legend and dashed event markers. Throws
/// InputError when there is no series or a series' x and y lengths differ.
Image RenderLinePlot(Renderer& renderer, const std::vector<LineSeries>& series,
                     const std::vector<PlotEvent>& events, const LinePlotOptions& options);

}  // namespace shoal::render
