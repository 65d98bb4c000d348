// The neighbour count from the coupling sum (oscillators/perception/neighbour_count.h).
#include "oscillators/perception/neighbour_count.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace shoal::osc::perception {
namespace {

TEST(NeighbourCount, CountIsTheRoundedRatioWithItsError) {
  const NeighbourEstimate e = NeighboursFromCouplingSum(0.052, 0.001, 0.01, 0.1);
  ASSERT_TRUE(e.valid);
  EXPECT_DOUBLE_EQ(e.value, 5.2);
  EXPECT_EQ(e.count, 5);
  // se^2 = (0.001/0.01)^2 + 0.1^2 * 5.2.
  EXPECT_NEAR(e.std_error, std::sqrt(0.01 + 0.052), 1e-12);
}

TEST(NeighbourCount, NegativeGainPerNeighbourAndBadInput) {
  EXPECT_EQ(NeighboursFromCouplingSum(-0.23, 0.0, -0.0115, 0.0).count, 20);
  EXPECT_EQ(NeighboursFromCouplingSum(-0.01, 0.0, 0.01, 0.0).count, 0);  // never negative
  EXPECT_FALSE(NeighboursFromCouplingSum(0.1, 0.0, 0.0, 0.0).valid);
  EXPECT_FALSE(NeighboursFromCouplingSum(std::numeric_limits<double>::quiet_NaN(), 0, 1, 0).valid);
}

}  // namespace
}  // namespace shoal::osc::perception
