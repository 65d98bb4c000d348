#include "oscillators/map.h"

#include <cmath>

#include <gtest/gtest.h>

#include "oscillators/stationary.h"

namespace shoal::osc {
namespace {

// Rounding of a handful of double operations on O(1) values.
constexpr double kRoundoff = 1e-13;

TEST(Map, TransformedOrbitIsShiftedLogisticOrbit) {
  // y = x + (alpha-1)/alpha conjugates eq:transformedSystem to alpha y (1 - y).
  for (double alpha : {2.5, 3.1, 3.7, 4.0}) {
    double x = 0.1;
    double y = x + (alpha - 1.0) / alpha;
    for (int n = 0; n < 20; ++n) {
      x = EvalMap(MapKind::kTransformed, alpha, x);
      y = EvalMap(MapKind::kLogistic, alpha, y);
      // Chaotic orbits amplify the shift's rounding by at most 4^n; 20 steps of the
      // conjugacy are compared only while that stays below 1e-6.
      const double tol = kRoundoff * std::pow(4.0, n);
      if (tol > 1e-6) break;
      EXPECT_NEAR(TransformedToLogistic(alpha, x), y, tol) << "alpha " << alpha << " n " << n;
    }
  }
}

TEST(Map, PeriodTwoPointsMatchShiftedLogisticClosedForm) {
  // Logistic 2-cycle: (alpha + 1 +- sqrt((alpha - 3)(alpha + 1))) / (2 alpha), shifted by
  // -(alpha - 1)/alpha.
  for (double alpha : {3.1, 3.3, 3.44}) {
    const double r = std::sqrt((alpha - 3.0) * (alpha + 1.0));
    const double shift = (alpha - 1.0) / alpha;
    const double hi = (alpha + 1.0 + r) / (2.0 * alpha) - shift;
    const double lo = (alpha + 1.0 - r) / (2.0 * alpha) - shift;
    const auto orbit = MapPeriodTwoOrbit(MapKind::kTransformed, alpha);
    ASSERT_EQ(orbit.size(), 1u);
    EXPECT_NEAR(orbit[0].high, hi, kRoundoff);
    EXPECT_NEAR(orbit[0].low, lo, kRoundoff);
    // And they really are a 2-cycle of the map.
    EXPECT_NEAR(EvalMap(MapKind::kTransformed, alpha, hi), lo, kRoundoff);
    EXPECT_NEAR(EvalMap(MapKind::kTransformed, alpha, lo), hi, kRoundoff);
  }
}

TEST(Map, PaperPeriodTwoValuesAtAlpha31) {
  // Sec. III: "period two (x_n = 0.08714, -0.11940)" at alpha = 3.1; the exact values are
  // 0.0871472 and -0.1194052, so the paper truncates to 5 decimals: one unit of the last digit.
  constexpr double kPrinted = 1e-5;
  const auto orbit = MapPeriodTwoOrbit(MapKind::kTransformed, 3.1);
  ASSERT_EQ(orbit.size(), 1u);
  EXPECT_NEAR(orbit[0].high, 0.08714, kPrinted);
  EXPECT_NEAR(orbit[0].low, -0.11940, kPrinted);
}

TEST(Map, StationaryStatesOfTransformedMapAndTheirStabilityRegions) {
  // Sec. II: x = -(alpha-1)/alpha stable in (-1, 1); x = 0 stable in (1, 3).
  const auto s = MapStationaryStates(MapKind::kTransformed, 2.0);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].x, 0.0);
  EXPECT_TRUE(s[0].stable);
  EXPECT_NEAR(s[1].x, -0.5, kRoundoff);
  EXPECT_FALSE(s[1].stable);
  const auto t = MapStationaryStates(MapKind::kTransformed, 0.5);
  EXPECT_FALSE(t[0].stable);
  EXPECT_NEAR(t[1].x, 1.0, kRoundoff);  // -(0.5 - 1)/0.5
  EXPECT_TRUE(t[1].stable);
  EXPECT_FALSE(MapStationaryStates(MapKind::kTransformed, 3.2)[0].stable);
}

TEST(Map, DerivativeMatchesCentralDifference) {
  constexpr double kH = 1e-6;
  constexpr double kTol = 1e-8;  // O(h^2) truncation of a quadratic is zero; roundoff ~ eps/h
  for (MapKind kind : {MapKind::kTransformed, MapKind::kLogistic, MapKind::kStrayAlpha}) {
    const double fd = (EvalMap(kind, 3.3, 0.2 + kH) - EvalMap(kind, 3.3, 0.2 - kH)) / (2 * kH);
    EXPECT_NEAR(MapDerivative(kind, 3.3, 0.2), fd, kTol) << ToString(kind);
  }
}

}  // namespace
}  // namespace shoal::osc
