#include "oscillators/perception/neighbour_count.h"

#include <algorithm>
#include <cmath>

namespace shoal::osc::perception {

NeighbourEstimate NeighboursFromCouplingSum(double coupling_sum,
                                            double coupling_std_error,
                                            double gain_per_neighbour,
                                            double relative_spread) {
  NeighbourEstimate e;
  if (!std::isfinite(coupling_sum) || !std::isfinite(coupling_std_error) ||
      !std::isfinite(gain_per_neighbour) || gain_per_neighbour == 0.0 ||
      !(relative_spread >= 0.0)) {
    return e;
  }
  e.value = coupling_sum / gain_per_neighbour;
  e.count = static_cast<int>(std::lround(std::max(0.0, e.value)));
  const double a = coupling_std_error / std::abs(gain_per_neighbour);
  e.std_error = std::sqrt(a * a + relative_spread * relative_spread * std::max(0.0, e.value));
  e.valid = true;
  return e;
}

}  // namespace shoal::osc::perception
