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

/// How a plot draws a series with many samples.
enum class EnvelopeMode {
  /// The envelope when a series has fewer than 3 pixel columns per sample in view (where a
  /// line's zig-zags would lie closer than its width); a line otherwise.
  kAuto,
  /// The envelope: in every pixel column (or bin of columns as wide as the sample spacing),
  /// the band from the smallest to the largest sample there and the sample before. No extreme
  /// is lost and oscillations show as filled bands.
  kOn,
  kOff,  ///< a line through the samples (beyond 4 per pixel column: each column's min and max)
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
