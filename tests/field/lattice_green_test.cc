#include "field/internal/lattice_green.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace shoal::field::internal {
namespace {

// Watson's integral for the simple cubic lattice: W = 1.5163860591519780 (Watson 1939),
// G3(0) = W / 6.
constexpr double kWatsonG0 = 1.5163860591519780 / 6.0;
constexpr double kQuadratureTol = 1e-9;  // quadrature + asymptotic tail, see lattice_green.h

TEST(LatticeGreen3, OriginMatchesWatsonsIntegral) {
  EXPECT_NEAR(LatticeGreen3(0, 0, 0), kWatsonG0, kQuadratureTol);
}

TEST(LatticeGreen3, SatisfiesTheLatticeEquationAtTheOrigin) {
  // 6 G(0) - 6 G(1,0,0) = 1 (unit source at the origin, cubic symmetry).
  EXPECT_NEAR(6 * LatticeGreen3(0, 0, 0) - 6 * LatticeGreen3(1, 0, 0), 1.0, 6 * kQuadratureTol);
}

TEST(LatticeGreen3, SatisfiesTheLatticeEquationAwayFromTheOrigin) {
  // At (1,1,0): 6 G(110) - [2 G(010) + 2 G(210) + 2 G(111)] = 0 (neighbours by symmetry).
  const double lhs =
      6 * LatticeGreen3(1, 1, 0) -
      (2 * LatticeGreen3(0, 1, 0) + 2 * LatticeGreen3(2, 1, 0) + 2 * LatticeGreen3(1, 1, 1));
  EXPECT_NEAR(lhs, 0.0, 12 * kQuadratureTol);
}

TEST(LatticeGreen3, ApproachesTheContinuumAtDistance) {
  // G -> 1/(4 pi r) with a lattice correction O(r^-3); at r = sqrt(48) it is < 0.5%.
  constexpr double kFarTol = 5e-3;
  const double r = std::sqrt(48.0);
  EXPECT_NEAR(LatticeGreen3(4, 4, 4) * 4 * std::numbers::pi * r, 1.0, kFarTol);
}

TEST(LatticeGreenDifference2, KnownResistancesOfTheSquareLattice) {
  // Two-point resistances of the unit square resistor network: 1/2 (neighbours) and 2/pi
  // (diagonal) equal 2 D2.
  EXPECT_DOUBLE_EQ(2 * LatticeGreenDifference2(1, 0), 0.5);
  EXPECT_DOUBLE_EQ(2 * LatticeGreenDifference2(1, 1), 2 / std::numbers::pi);
  EXPECT_DOUBLE_EQ(LatticeGreenDifference2(0, 0), 0.0);
}

}  // namespace
}  // namespace shoal::field::internal
