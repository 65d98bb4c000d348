#pragma once
/// The ratio x_{n-1}/x_n of period-2 motion plotted in fig:Coll.
///
/// Definition (documented choice): on the steady state of a period-2 orbit with values
/// high > low, the ratio is R = high / low, i.e. x_{n-1}/x_n taken at the step n where x_n is
/// the low value. This orders the pair as the paper lists it (x_n = 0.08714, -0.11940 at
/// alpha = 3.1, so R = -0.7298 for an uncoupled device); |R| < 1 when the negative excursion is
/// larger. The other phase gives 1/R. A series that is not period 2 (within the tolerance)
/// has no ratio.

#include <optional>
#include <span>

#include <Eigen/Core>

#include "oscillators/period.h"

namespace shoal::osc {

/// R = high/low of a recorded period-2 series, or nullopt if the series has fewer than 4
/// samples, is not of period 2 (period detection with `options`) or low == 0.
std::optional<double> PeriodTwoRatio(std::span<const double> series,
                                      const PeriodOptions& options = {});

/// Per-device ratio of a trajectory's columns (rows = time): nullopt per device as above.
std::vector<std::optional<double>> PeriodTwoRatios(const Eigen::MatrixXd& series,
                                                   const PeriodOptions& options = {});

}  // namespace shoal::osc
