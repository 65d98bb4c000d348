// TankGreen (field/tank_green.h), the singular part of the default transfer method, against
// independent references: the cosine series of the box (tests/field/internal/
// neumann_box_green.h), BoxGreen's image-lattice Ewald sum (a separate implementation), and
// Gauss's law for the face currents around a cell.

#include "field/tank_green.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "field/box_green.h"
#include "tests/field/internal/neumann_box_green.h"

namespace shoal::field {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kSigma = 0.05;

Eigen::Vector3d RandomIn(std::mt19937_64& rng, const Eigen::Vector3d& size) {
  std::uniform_real_distribution<double> u(0, 1);
  return Eigen::Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(size);
}

TEST(TankGreen, MatchesTheCosineSeriesInBoxesOfSeveralShapes) {
  // Both ~1e-12; 1e-9 of the free-space value leaves room for the series' long sums.
  constexpr double kTol = 1e-9;
  std::mt19937_64 rng(7);
  for (const Eigen::Vector3d& size : {Eigen::Vector3d(0.32, 0.16, 0.12),
                                      Eigen::Vector3d(1.0, 0.5, 0.3), Eigen::Vector3d(0.05, 1.25, 0.08)}) {
    const TankGreen green(size, kSigma);
    for (int t = 0; t < 12; ++t) {
      Eigen::Vector3d x = RandomIn(rng, size), s = RandomIn(rng, size);
      if (t % 3 == 0) s[t % 3] = 1e-3 * size[t % 3];  // near a wall
      if ((x - s).cwiseAbs().maxCoeff() < 1e-3) continue;
      const double ref = testing::NeumannBoxGreen(size, kSigma, x, s);
      EXPECT_NEAR(green.Green(x, green.Prepare(s)), ref, kTol / (4 * kPi * kSigma * (x - s).norm()))
          << size.transpose() << " " << t;
    }
  }
}

TEST(TankGreen, MatchesTheSheetSeriesIn2D) {
  constexpr double kTol = 1e-9;  // of 1 / (2 pi sigma d)
  constexpr double kDepth = 0.05;
  const TankGreen green({0.32, 0.16, kDepth}, kSigma, kDepth);
  std::mt19937_64 rng(8);
  for (int t = 0; t < 12; ++t) {
    Eigen::Vector3d x = RandomIn(rng, {0.32, 0.16, 0}), s = RandomIn(rng, {0.32, 0.16, 0});
    const double ref = testing::NeumannSheetGreen({0.32, 0.16}, kSigma, kDepth, x, s);
    EXPECT_NEAR(green.Green(x, green.Prepare(s)), ref, kTol / (2 * kPi * kSigma * kDepth)) << t;
  }
}

TEST(TankGreen, RegularPartMatchesBoxGreen) {
  constexpr double kTol = 1e-9;  // relative; both ~1e-12
  const Eigen::Vector3d size(0.32, 0.16, 0.12);
  const TankGreen green(size, kSigma);
  const BoxGreen box(size, kSigma);
  for (const Eigen::Vector3d& x :
       {Eigen::Vector3d(0.04, 0.08, 0.06), Eigen::Vector3d(0.2, 0.005, 0.09),
        Eigen::Vector3d(0.31, 0.15, 0.002)}) {
    EXPECT_NEAR(green.RegularPart(green.Prepare(x)) / box.RegularPart(x), 1.0, kTol) << x.transpose();
  }
}

// Outward current of a unit source through the six faces of the cell [lo, lo + h]^3.
double CellOutflow(const TankGreen& green, const TankGreen::Source& s,
                   const TankGreen::SmoothTable& t, const Eigen::Vector3d& lo, double h) {
  double out = 0;
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d hi_face = lo;
    hi_face[a] += h;
    out += green.FaceCurrent(s, t, a, hi_face, h) - green.FaceCurrent(s, t, a, lo, h);
  }
  return out;
}

TEST(TankGreen, FaceCurrentsAroundACellAddUpToTheSourceInside) {
  // Gauss: 1 A out of the cell holding the source, 0 out of every other one (the uniform sink
  // -1/V of a single source is h^3 / V ~ 1e-4 here, subtracted). What is left is dominated by
  // the tricubic table of the smooth remainder (gradient ~2e-3 relative; the far images' field
  // through six faces of 1 cm in this 12 cm tank is ~3e-3 A): measured 4.0e-6 A next to the
  // source, 7.3e-6 A farther. Bound: 2e-5 A (the scattering source's net current is spread
  // away in any case, field/scattering_source.h).
  constexpr double kNearTol = 2e-5, kFarTol = 2e-5;
  const Eigen::Vector3d size(0.32, 0.16, 0.12);
  const TankGreen green(size, kSigma);
  const double h = 0.01, sink = h * h * h / size.prod();
  std::mt19937_64 rng(9);
  double worst_near = 0, worst_far = 0;
  for (int t = 0; t < 6; ++t) {
    const Eigen::Vector3d s = RandomIn(rng, size - Eigen::Vector3d::Constant(0.02)) +
                              Eigen::Vector3d::Constant(0.01);
    const TankGreen::Source src = green.Prepare(s);
    const TankGreen::SmoothTable table = green.Tabulate(src, Eigen::Vector3d::Zero(), size);
    const Eigen::Vector3d home = (s / h).array().floor().matrix() * h;
    for (int dx = -2; dx <= 2; ++dx)
      for (int dy = -2; dy <= 2; ++dy)
        for (int dz = -2; dz <= 2; ++dz) {
          const Eigen::Vector3d lo = home + h * Eigen::Vector3d(dx, dy, dz) * (dx * dx > 1 ? 3 : 1);
          if ((lo.array() < 0).any() || ((lo.array() + h) > size.array()).any()) continue;
          const bool inside = dx == 0 && dy == 0 && dz == 0;
          const double err = std::abs(CellOutflow(green, src, table, lo, h) - (inside ? 1 : 0) + sink);
          const bool near = std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) <= 1;
          (near ? worst_near : worst_far) = std::max(near ? worst_near : worst_far, err);
        }
  }
  std::printf("cell outflow error: %.1e A next to the source, %.1e A farther\n", worst_near, worst_far);
  EXPECT_LT(worst_near, kNearTol);
  EXPECT_LT(worst_far, kFarTol);
}

}  // namespace
}  // namespace shoal::field
