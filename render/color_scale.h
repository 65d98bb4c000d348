#pragma once
/// Mapping from a physical value to colour-map position t in [0, 1]: linear, symmetric-log
/// or log, plus its ticks and isoline levels at round values.

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace shoal::render {

/// How values map to the colour map.
enum class ScaleKind {
  kLinear,  ///< t = (v - vmin) / (vmax - vmin)
  kSymLog,  ///< s(v) = sign(v) log10(1 + |v| / linthresh), then linear in s (signed data)
  kLog,     ///< t linear in log10(v); v <= vmin (including v <= 0) maps to 0
};

/// "linear" / "symlog" / "log".
std::string ToString(ScaleKind kind);
/// Parses "linear", "symlog" or "log"; throws InputError listing the allowed names.
ScaleKind ParseScaleKind(std::string_view name);

/// A validated value -> [0, 1] mapping.
class ColorScale {
 public:
  /// Throws InputError unless vmin < vmax are finite, vmin > 0 for kLog, and linthresh > 0
  /// (finite) for kSymLog. `linthresh` [same unit as the values] is ignored otherwise.
  ColorScale(ScaleKind kind, double vmin, double vmax, double linthresh = 0.0);

  /// A scale fitted to data (non-finite values ignored). Linear: [min, max], or [-m, m] with
  /// m = max |v| when `symmetric`; ends rounded outward to a round step. Log: [max / 10^decades,
  /// max] with ends on 1-2-5 values. SymLog: [-m, m] (rounded up to 1-2-5 x 10^k) and
  /// linthresh = m / 10^decades. All-equal or empty data gets a unit-wide range around the value.
  static ColorScale Fit(ScaleKind kind, std::span<const double> values, bool symmetric,
                        int decades = 3);

  /// Colour-map position of v, clamped to [0, 1]. NaN maps to NaN.
  double Normalize(double v) const;
  /// The value at colour-map position t in [0, 1] (inverse of Normalize).
  double Value(double t) const;

  /// Colour-bar ticks at round values (about `target` of them).
  std::vector<double> Ticks(int target = 6) const;
  /// Isoline levels at round values: 1-2-5 steps (about `target`) for linear; 1, 2, 5 x 10^k
  /// for log; 0 and +-1, 2, 5 x 10^k above linthresh for symlog. Levels strictly inside the range.
  std::vector<double> IsolineLevels(int target = 10) const;
  /// Spacing to format tick labels with (the linear step, or 0 for log-type ticks).
  double TickStep(int target = 6) const;

  ScaleKind kind() const { return kind_; }
  double vmin() const { return vmin_; }
  double vmax() const { return vmax_; }
  double linthresh() const { return linthresh_; }

 private:
  double Forward(double v) const;  // the monotone transform before the affine map
  double Backward(double s) const;
  ScaleKind kind_;
  double vmin_, vmax_, linthresh_;
  double s0_, s1_;  // Forward(vmin), Forward(vmax)
};

}  // namespace shoal::render
