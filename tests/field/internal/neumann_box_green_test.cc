// Checks of the exact test reference itself (tests/field/internal/neumann_box_green.h),
// against facts independent of its series: the three expansions must agree, G must be
// symmetric, and near a source it must be the free-space 1/(4 pi sigma r).

#include "tests/field/internal/neumann_box_green.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace shoal::field::testing {
namespace {

const Eigen::Vector3d kBox(0.32, 0.16, 0.12);
constexpr double kSigma = 0.05;
constexpr double kSeriesTol = 1e-10;  // relative; series truncated at exp(-37)

TEST(NeumannBoxGreen, ExpansionsAlongEveryAxisAgree) {
  const Eigen::Vector3d x(0.05, 0.07, 0.03), s(0.21, 0.12, 0.09);
  const double gx = NeumannBoxGreen(kBox, kSigma, x, s, 0);
  const double gy = NeumannBoxGreen(kBox, kSigma, x, s, 1);
  const double gz = NeumannBoxGreen(kBox, kSigma, x, s, 2);
  EXPECT_NEAR(gy / gx, 1.0, kSeriesTol);
  EXPECT_NEAR(gz / gx, 1.0, kSeriesTol);
}

TEST(NeumannBoxGreen, IsSymmetric) {
  const Eigen::Vector3d x(0.05, 0.07, 0.03), s(0.21, 0.12, 0.09);
  EXPECT_NEAR(NeumannBoxGreen(kBox, kSigma, x, s) / NeumannBoxGreen(kBox, kSigma, s, x), 1.0,
              kSeriesTol);
}

TEST(NeumannBoxGreen, NearASourceIsTheFreeSpacePotential) {
  // In a 1 m cube, G - 1/(4 pi sigma r) is smooth with zero gradient at the centre (by
  // symmetry): differences over r = 1..2 cm match 1/(4 pi sigma r) up to its curvature,
  // O(r^2 / L^3) against 1/r: < 1e-4 relative.
  const Eigen::Vector3d cube(1, 1, 1), c(0.5, 0.5, 0.5);
  const double g1 = NeumannBoxGreen(cube, kSigma, c + Eigen::Vector3d(0.01, 0, 0), c);
  const double g2 = NeumannBoxGreen(cube, kSigma, c + Eigen::Vector3d(0.02, 0, 0), c);
  const double exact = (1 / 0.01 - 1 / 0.02) / (4 * std::numbers::pi * kSigma);
  constexpr double kNearFieldTol = 1e-4;
  EXPECT_NEAR((g1 - g2) / exact, 1.0, kNearFieldTol);
}

TEST(NeumannBoxTransfer, DipoleFarFromWallsIsTheFreeSpaceDipolePotential) {
  // A small dipole in the middle of a 2 m cube: each of the six nearest wall images (2 m
  // away) changes R by about (r / 2 m)^3 ~ 2e-5 of it (r = 5 cm), a few 1e-4 in all.
  const Eigen::Vector3d cube(2, 2, 2), c(1, 1, 1);
  const Eigen::Vector3d ep = c, em = c + Eigen::Vector3d(0.02, 0, 0);
  const Eigen::Vector3d rp = c + Eigen::Vector3d(0, 0.05, 0),
                        rm = c + Eigen::Vector3d(0.02, 0.05, 0);
  auto free = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return 1 / (4 * std::numbers::pi * kSigma * (a - b).norm());
  };
  const double exact = free(rp, ep) - free(rp, em) - free(rm, ep) + free(rm, em);
  constexpr double kWallTol = 5e-4;
  EXPECT_NEAR(NeumannBoxTransfer(cube, kSigma, ep, em, rp, rm) / exact, 1.0, kWallTol);
}

}  // namespace
}  // namespace shoal::field::testing
