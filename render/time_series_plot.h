#pragma once
/// Time series of every device in its own offset lane (as the paper draws x_n of several
/// devices), with event markers across all lanes.

#include <string>
#include <vector>

#include "render/image.h"
#include "render/plot_common.h"
#include "render/renderer.h"

namespace shoal::render {

/// One device's signal: samples (t[i], y[i]); non-finite y leaves a gap.
struct TimeSeries {
  std::string label;  ///< device name, drawn at the left of its lane
  std::vector<double> t;  ///< [s], non-decreasing
  std::vector<double> y;  ///< [unit of the quantity]
};

/// Options of RenderTimeSeriesPlot.
struct TimeSeriesPlotOptions {
  PlotFrameOptions frame;
  std::string quantity = "x";  ///< what y is (axis text), e.g. "x", "received"
  std::string unit;            ///< y unit ("" for dimensionless)
  bool shared_scale = true;    ///< all lanes share one y range (amplitudes comparable)
  bool markers = true;         ///< dots at the samples when there are few (< 1 per 6 px)
  /// Dense signals: kAuto draws a lane as its min/max envelope per pixel column when it has
  /// more samples in view than the frame has pixel columns (see EnvelopeMode).
  EnvelopeMode envelope = EnvelopeMode::kAuto;
  std::string time_label = "time [s]";  ///< x axis text (e.g. "step n" for map orbits)
};

/// Renders one lane per series, top to bottom in the given order, with y ticks per lane,
/// a common time axis, and dashed vertical event markers labelled at the top. A series
/// without any finite sample gets an empty lane labelled "(no data)". Throws
/// InputError when there is no series, a series' t and y lengths differ or t decreases.
Image RenderTimeSeriesPlot(Renderer& renderer, const std::vector<TimeSeries>& series,
                           const std::vector<PlotEvent>& events,
                           const TimeSeriesPlotOptions& options);

}  // namespace shoal::render
