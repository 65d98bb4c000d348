#include "oscillators/dac.h"

#include "common/error.h"

#include <cmath>

#include <gtest/gtest.h>

namespace shoal::osc {
namespace {

TEST(Dac, PaperPeriodTwoCodes) {
  // k_DAC = 2000*6 at alpha = 3.1: 0.08714 * 12000 = 1045.7 -> 1046; -0.1194 * 12000 = -1432.8.
  const DacMapping dac{12000.0};
  EXPECT_EQ(dac.Code(0.08714), 1046);
  EXPECT_EQ(dac.Code(-0.11940), -1433);
  EXPECT_NEAR(dac.Voltage(1046), 1046.0 * 5.0 / 2048.0, 1e-12);
  EXPECT_NEAR(dac.Quantise(0.08714), 1046.0 / 12000.0, 1e-15);
}

TEST(Dac, CodesClampAt2047) {
  const DacMapping dac{12000.0};
  EXPECT_EQ(dac.Code(1.0), 2047);
  EXPECT_EQ(dac.Code(-1.0), -2047);
  EXPECT_EQ(dac.Code(-INFINITY), -2047);
  EXPECT_THROW(dac.Code(NAN), NumericalError);
}

TEST(Dac, KDacFromOrbitSatisfiesPaperCondition) {
  // |x| k_DAC < 2048 for the largest |x| = 0.1194: k = 2047 / 0.1194 = 17144.
  const std::vector<double> orbit{0.08714, -0.11940};
  const double k = KDacForOrbit(orbit);
  EXPECT_NEAR(k, 2047.0 / 0.1194, 1e-9);
  for (double x : orbit) EXPECT_LT(std::fabs(x) * k, 2048.0);
  const DacMapping dac{k};
  EXPECT_EQ(dac.Code(-0.11940), -2047);  // full scale, no clamping needed
  EXPECT_NEAR(KDacForOrbit(orbit, 12, 0.5), 0.5 * 2047.0 / 0.1194, 1e-9);
}

}  // namespace
}  // namespace shoal::osc
