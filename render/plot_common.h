#pragma once
/// Types shared by the plot renderers (time series, line plots, sweeps, bifurcations).

#include <string>
#include <vector>

namespace shoal::render {

/// A marked instant on a time axis (device switched on, mirror on, ...).
struct PlotEvent {
  double time = 0;    ///< [s]
  std::string label;  ///< short text drawn at the top of the marker
};

/// Size and texts common to every plot.
struct PlotFrameOptions {
  int width = 1024, height = 768;  ///< picture size [px], at least 300 x 200
  std::string title;               ///< top line
  std::string subtitle;            ///< second line, smaller (e.g. scene parameters)
};

/// Throws InputError unless the picture is at least 300 x 200 px (and at most 8192).
void ValidatePlotFrame(const PlotFrameOptions& options);

}  // namespace shoal::render
