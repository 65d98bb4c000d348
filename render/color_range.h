#pragma once
/// One colour scale for several field maps (a run's maps at several times, slices of one field),
/// robust against the few singular cells at electrodes: the ends of the range are a high
/// percentile of the pooled values instead of their extremes.

#include <optional>
#include <span>
#include <vector>

#include "render/color_scale.h"
#include "render/quantity.h"
#include "render/scalar_field.h"

namespace shoal::render {

/// How CommonColorScale chooses the range.
struct CommonRangeOptions {
  std::optional<ScaleKind> scale;  ///< default: Info(quantity).default_scale
  /// Range symmetric about 0 ([-m, m]; symlog is always symmetric). Default: Info(quantity)
  /// .is_signed (potentials and differences).
  std::optional<bool> symmetric;
  /// Percentile in (0, 100] of the pooled finite values that sets the ends: of |v| for
  /// symmetric and symlog ranges, of the positive values for log, of v for linear (the low end
  /// at 100 - percentile). 100 gives the extremes (the result then equals ColorScale::Fit over
  /// all values). The default leaves out the top 0.5 % of cells, i.e. the cells at and next to
  /// electrodes, where phi and |E| of a point source are singular, instead of letting them set
  /// the range.
  double percentile = 99.5;
  int decades = 3;  ///< decades shown by log / symlog scales (as ColorScale::Fit)
};

/// What PooledPercentile ranks.
enum class PercentileOf {
  kValue,      ///< v (negative values first)
  kMagnitude,  ///< |v|
  kPositive,   ///< v > 0 only (zeros and negative values ignored)
};

/// The `percentile` (in [0, 100]) of the finite values pooled over all spans: the smallest
/// value v of the data with at least max(1, ceil(percentile / 100 n)) of the n ranked values
/// <= v. Found with a histogram of 1e-3-decade bins of |v| (O(n), no copy of the data), so
/// the result is a value of the data, not below the exact percentile and at most one bin
/// (0.24 % in |v|) above it; 100 is exact (the maximum). Magnitudes more than 12 decades below
/// the largest share one bin. NaN when nothing is ranked. kMagnitude returns |v|.
double PooledPercentile(const std::vector<std::span<const double>>& values, double percentile,
                        PercentileOf what);

/// One colour scale for all `fields` (each a span of cell values, e.g. ScalarField2D::values
/// or ScalarField3D::values; non-finite cells ignored) of `quantity`: ColorScale::Fit applied
/// to the clipped ends (percentiles as CommonRangeOptions says), so the ends are rounded to
/// 1-2-5 values the same way as a single map's fitted scale. Values beyond the ends are drawn
/// in the end colours and the colour bar shows an arrow at that end. Throws InputError for a
/// percentile outside (0, 100] or decades < 1.
ColorScale CommonColorScale(const std::vector<std::span<const double>>& fields, Quantity quantity,
                            const CommonRangeOptions& options = {});

/// CommonColorScale over 2D maps (e.g. the slices a run renders); null pointers are skipped.
ColorScale CommonMapColorScale(const std::vector<const ScalarField2D*>& maps, Quantity quantity,
                            const CommonRangeOptions& options = {});

}  // namespace shoal::render
