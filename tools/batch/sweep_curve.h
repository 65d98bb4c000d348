#pragma once
/// The curve a sweep is usually read as (e.g. the paper's Fig. Coll: ratio x_{n-1}/x_n
/// against the number of devices m): one metric of results.csv against one swept parameter,
/// the replicates of each parameter value reduced to mean and standard deviation.

#include <cstddef>
#include <string>
#include <vector>

#include "common/error.h"
#include "tools/batch/results_table.h"

namespace shoal::batch {

/// One x value of the curve.
struct CurvePoint {
  double x = 0.0;
  double mean = 0.0;    ///< mean of y over the complete runs at this x
  double stddev = 0.0;  ///< sample standard deviation (n - 1), 0 when count == 1
  size_t count = 0;     ///< runs averaged
};

/// One curve: the runs sharing the values of the grouping columns.
struct LabelledCurve {
  std::string label;               ///< "m = 5, e = -0.01", or the y column without groups
  std::vector<CurvePoint> points;  ///< sorted by x
};

/// Groups the complete runs of `table` by the columns `group_by` (one curve per distinct
/// combination, in order of first appearance, i.e. run index order) and within a curve by the
/// numeric column `x`, averaging the numeric column `y` (rows whose y is empty or not a finite
/// number are left out). x values without any usable run are omitted. Throws InputError at
/// `where` when a column does not exist (suggesting the nearest) or no run has a usable y.
std::vector<LabelledCurve> SweepCurves(const ResultsTable& table,
                                       const std::string& x,
                                       const std::string& y,
                                       const std::vector<std::string>& group_by,
                                       const SourceLocation& where);

/// CSV of curves: header "curve,<x>,<y>.mean,<y>.std,count", one line per point.
std::string CurveCsv(const std::vector<LabelledCurve>& curves,
                     const std::string& x,
                     const std::string& y);

}  // namespace shoal::batch
