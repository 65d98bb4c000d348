#include "oscillators/ratio.h"

#include <algorithm>

namespace shoal::osc {

std::optional<double> PeriodTwoRatio(std::span<const double> series, const PeriodOptions& options) {
  if (series.size() < 4 || DetectPeriod(series, options) != 2) return std::nullopt;
  const double a = series[series.size() - 1];
  const double b = series[series.size() - 2];
  const double high = std::max(a, b);
  const double low = std::min(a, b);
  if (low == 0.0) return std::nullopt;
  return high / low;  // x_{n-1}/x_n at the step where x_n is the low value
}

std::vector<std::optional<double>> PeriodTwoRatios(const Eigen::MatrixXd& series,
                                                   const PeriodOptions& options) {
  std::vector<std::optional<double>> out;
  std::vector<double> column(static_cast<size_t>(series.rows()));
  for (Eigen::Index j = 0; j < series.cols(); ++j) {
    for (Eigen::Index i = 0; i < series.rows(); ++i) column[static_cast<size_t>(i)] = series(i, j);
    out.push_back(PeriodTwoRatio(column, options));
  }
  return out;
}

}  // namespace shoal::osc
