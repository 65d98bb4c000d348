// A point source in a large insulating cube against the exact potential: 1/(4 pi sigma r)
// plus the smooth wall and uniform-sink terms, all contained in the box's Neumann Green's
// function (tests/field/internal/neumann_box_green.h). The source is one cell; the sink is
// spread evenly over all cells (the uniform sink of the reference).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "field/field_solver.h"
#include "tests/field/internal/field_test_util.h"
#include "tests/field/internal/neumann_box_green.h"

namespace shoal::field {
namespace {

constexpr int kCells = 40;        // cube of 40^3 cells
constexpr double kH = 0.01;       // [m]
constexpr double kSigma = 0.05;   // [S/m]
constexpr double kCurrent = 1.0;  // [A]

class PointSource : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    solver_ =
        new FieldSolver(testing::TankSpec(Eigen::Vector3d::Constant(kCells * kH), kH, kSigma));
    solver_->Update({});
    const Grid& g = solver_->model().grid;
    Eigen::MatrixXd q = Eigen::MatrixXd::Constant(g.num_cells(), 1, -kCurrent / g.num_cells());
    q(g.CellIndex(kSource, kSource, kSource), 0) += kCurrent;
    phi_ = new Eigen::VectorXd(solver_->SolveCellCurrents(q).col(0));
  }
  static void TearDownTestSuite() {
    delete solver_;
    delete phi_;
  }
  static constexpr int kSource = 20;  // source cell index on each axis (near the centre)

  static Eigen::Vector3d Centre(int i, int j, int k) {
    return solver_->model().grid.CellCentre_W(i, j, k);
  }
  static double Phi(int i, int j, int k) {
    return (*phi_)[solver_->model().grid.CellIndex(i, j, k)];
  }
  static double Exact(const Eigen::Vector3d& p) {
    return testing::NeumannBoxGreen(Eigen::Vector3d::Constant(kCells * kH), kSigma, p,
                                    Centre(kSource, kSource, kSource)) *
           kCurrent;
  }
  // Error of the potential at d cells along `dir`, relative to the point-source potential
  // I / (4 pi sigma r) there. The additive constant is fixed at a reference cell at offset
  // (-9, -6, 0), a direction where the lattice term nearly vanishes (LatticeTerm = -1.4e-4
  // of its potential): it shifts the errors below by < 2e-4.
  static double Error(int d, const int dir[3]) {
    const int ri = kSource - 9, rj = kSource - 6, rk = kSource;
    const int i = kSource + d * dir[0], j = kSource + d * dir[1], k = kSource + d * dir[2];
    const double num = Phi(i, j, k) - Phi(ri, rj, rk);
    const double exact = Exact(Centre(i, j, k)) - Exact(Centre(ri, rj, rk));
    const double r = (Centre(i, j, k) - Centre(kSource, kSource, kSource)).norm();
    return (num - exact) / (kCurrent / (4 * std::numbers::pi * kSigma * r));
  }
  // Leading lattice anisotropy of the 7-point Green's function along `dir` at d cells:
  // (h/r)^2 (5 (x^4 + y^4 + z^4) / r^4 - 3) / 8.
  static double LatticeTerm(int d, const int dir[3]) {
    const double n2 = dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2];
    const double quartic =
        (std::pow(dir[0], 4) + std::pow(dir[1], 4) + std::pow(dir[2], 4)) / (n2 * n2);
    return (5 * quartic - 3) / (8 * d * d * n2);
  }
  static FieldSolver* solver_;
  static Eigen::VectorXd* phi_;
};
FieldSolver* PointSource::solver_ = nullptr;
Eigen::VectorXd* PointSource::phi_ = nullptr;

constexpr int kAxis[3] = {1, 0, 0}, kFace[3] = {1, 1, 0}, kBody[3] = {1, 1, 1};

TEST_F(PointSource, ErrorTableAgainstDistance) {
  std::printf("%6s %11s %11s %11s %11s\n", "cells", "axis", "(lattice)", "face diag", "body diag");
  for (int d = 1; d <= 12; ++d) {
    std::printf("%6d %11.3e %11.3e %11.3e %11.3e\n", d, Error(d, kAxis), LatticeTerm(d, kAxis),
                Error(d, kFace), Error(d, kBody));
  }
}

TEST_F(PointSource, ErrorIsTheLatticeAnisotropyOfTheSevenPointStencil) {
  // From 4 cells on, the error is the known leading lattice term (Maradudin et al. 1960)
  // up to its O((h/r)^4) successor: within 30% of it, or 5e-4 absolute.
  constexpr double kRelTol = 0.3, kAbsTol = 5e-4;
  for (int d = 4; d <= 12; ++d) {
    for (const int* dir : {kAxis, kFace}) {
      const double lead = LatticeTerm(d, dir);
      EXPECT_NEAR(Error(d, dir), lead, std::max(kRelTol * std::abs(lead), kAbsTol)) << d;
    }
  }
}

TEST_F(PointSource, UnderOnePercentFromSixCellsInEveryDirection) {
  // Along an axis the leading term is (h/r)^2 / 4: 1.0% at 5 cells, so 1% holds from 6 cells
  // on axes and from 5 cells off-axis, where the term is smaller.
  constexpr double kTol = 1e-2;
  for (int d = 5; d <= 12; ++d) {
    if (d >= 6) {
      EXPECT_LT(std::abs(Error(d, kAxis)), kTol) << d;
    }
    EXPECT_LT(std::abs(Error(d, kFace)), kTol) << d;
    EXPECT_LT(std::abs(Error(d, kBody)), kTol) << d;
  }
}

TEST_F(PointSource, SourceCellPotentialIsASphereOfRadius0315Cells) {
  // The self-potential of a one-cell source equals the continuum potential at radius
  // h / (4 pi G3(0)) = 0.3149 h (the basis of the electrodes' sub-grid correction).
  const double a_eff = kH / (4 * std::numbers::pi * 0.2527310098);
  const Eigen::Vector3d src = Centre(kSource, kSource, kSource);
  const Eigen::Vector3d ref = Centre(kSource - 9, kSource - 6, kSource);
  const double num = Phi(kSource, kSource, kSource) - Phi(kSource - 9, kSource - 6, kSource);
  const double exact = Exact(src + Eigen::Vector3d(a_eff, 0, 0)) - Exact(ref);
  // The regular part of the box Green's function varies by O(a_eff^2 / L^3) over a_eff:
  // negligible; lattice corrections to the self-term are O(h^2/L^2) ~ 1e-3.
  constexpr double kSelfTol = 2e-3;
  EXPECT_NEAR(num / exact, 1.0, kSelfTol);
}

}  // namespace
}  // namespace shoal::field
