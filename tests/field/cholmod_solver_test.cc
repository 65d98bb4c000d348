#include "field/cholmod_solver.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "common/error.h"
#include "common/random.h"

namespace shoal::field {
namespace {

using ::testing::HasSubstr;

// A random FaceSystem: conductances in [0.5, 2] S, some cells inactive (their faces 0).
FaceSystem RandomSystem(int nx, int ny, int nz, uint64_t seed, double inactive_fraction) {
  Rng rng(seed);
  FaceSystem s;
  s.nx = nx;
  s.ny = ny;
  s.nz = nz;
  s.gx.assign((nx + 1) * ny * nz, 0.0);
  s.gy.assign(nx * (ny + 1) * nz, 0.0);
  if (nz > 1) s.gz.assign(nx * ny * (nz + 1), 0.0);
  s.active.assign(nx * ny * nz, 1);
  for (int c = 1; c < nx * ny * nz; ++c) s.active[c] = rng.Uniform() < inactive_fraction ? 0 : 1;
  auto act = [&](int i, int j, int k) { return s.active[s.CellIndex(i, j, k)] != 0; };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        if (i > 0 && act(i, j, k) && act(i - 1, j, k))
          s.gx[s.XFace(i, j, k)] = 0.5 + 1.5 * rng.Uniform();
        if (j > 0 && act(i, j, k) && act(i, j - 1, k))
          s.gy[s.YFace(i, j, k)] = 0.5 + 1.5 * rng.Uniform();
        if (k > 0 && act(i, j, k) && act(i, j, k - 1))
          s.gz[s.ZFace(i, j, k)] = 0.5 + 1.5 * rng.Uniform();
      }
  s.ground_cell = 0;
  s.ground_conductance = 1.0;
  // Isolated active cells would be singular: give each a tie through ground only if it is
  // the ground; otherwise mark it inactive (tests build connected systems only).
  for (int c = 1; c < nx * ny * nz; ++c) {
    const auto i = c % nx, j = (c / nx) % ny, k = c / (nx * ny);
    double sum = s.gx[s.XFace(i, j, k)] + s.gx[s.XFace(i + 1, j, k)] + s.gy[s.YFace(i, j, k)] +
                 s.gy[s.YFace(i, j + 1, k)];
    if (nz > 1) sum += s.gz[s.ZFace(i, j, k)] + s.gz[s.ZFace(i, j, k + 1)];
    if (sum == 0) s.active[c] = 0;
  }
  return s;
}

// Independent dense assembly of the FaceSystem operator restricted to active cells
// (inactive rows: identity), straight from face_system.h's definition.
Eigen::MatrixXd DenseOperator(const FaceSystem& s) {
  const int n = s.num_cells();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  auto couple = [&](int a, int b, double g) {
    if (!s.active[a] || !s.active[b]) return;
    A(a, a) += g;
    A(b, b) += g;
    A(a, b) -= g;
    A(b, a) -= g;
  };
  for (int k = 0; k < s.nz; ++k)
    for (int j = 0; j < s.ny; ++j)
      for (int i = 0; i < s.nx; ++i) {
        const int c = s.CellIndex(i, j, k);
        if (i > 0) couple(c, c - 1, s.gx[s.XFace(i, j, k)]);
        if (j > 0) couple(c, c - s.nx, s.gy[s.YFace(i, j, k)]);
        if (k > 0) couple(c, c - s.nx * s.ny, s.gz[s.ZFace(i, j, k)]);
        if (!s.active[c]) A(c, c) = 1;
      }
  A(s.ground_cell, s.ground_cell) += s.ground_conductance;
  return A;
}

Eigen::MatrixXd RandomRhs(const FaceSystem& s, int cols, uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXd b(s.num_cells(), cols);
  for (int c = 0; c < b.size(); ++c) b.data()[c] = rng.Normal();
  for (int c = 0; c < s.num_cells(); ++c) {
    if (!s.active[c]) b.row(c).setZero();
  }
  return b;
}

// Direct solves of these well-conditioned systems agree with a dense LU to rounding.
constexpr double kDirectTol = 1e-10;

double RelativeDifference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / b.norm();
}

void ExpectSolvesLikeDense(CholmodSolver& solver, const FaceSystem& s, uint64_t seed) {
  const Eigen::MatrixXd b = RandomRhs(s, 3, seed);
  Eigen::MatrixXd x;
  solver.Solve(b, &x);
  const Eigen::MatrixXd ref = DenseOperator(s).partialPivLu().solve(b);
  EXPECT_LT(RelativeDifference(x, ref), kDirectTol);
}

TEST(CholmodSolver, Solves3DSystemLikeADenseSolve) {
  const FaceSystem s = RandomSystem(6, 5, 4, 1, 0.1);
  CholmodSolver solver;
  solver.Setup(s);
  ExpectSolvesLikeDense(solver, s, 2);
  EXPECT_LT(solver.stats().final_relative_residual, 1e-12);
}

TEST(CholmodSolver, AmdAndMetisOrderingsBothSolveCorrectly) {
  const FaceSystem s = RandomSystem(9, 8, 1, 3, 0.05);
  for (CholmodOrdering o : {CholmodOrdering::kAmd, CholmodOrdering::kMetis}) {
    CholmodOptions options;
    options.ordering = o;
    CholmodSolver solver(options);
    solver.Setup(s);
    ExpectSolvesLikeDense(solver, s, 4);
  }
}

TEST(CholmodSolver, RefactorisesA3DUpdate) {
  FaceSystem s = RandomSystem(6, 5, 4, 5, 0.1);
  CholmodSolver solver;
  solver.Setup(s);
  const FaceSystem s2 = RandomSystem(6, 5, 4, 6, 0.1);
  solver.Update(s2, {});
  ExpectSolvesLikeDense(solver, s2, 7);
  EXPECT_EQ(solver.updown_count(), 0);  // 3D: refactorisation only
  EXPECT_EQ(solver.stats().updates, 1);
}

TEST(CholmodSolver, UpdatesAndDowndatesA2DFactorForASmallChange) {
  FaceSystem s = RandomSystem(12, 10, 1, 8, 0.0);
  CholmodSolver solver;
  solver.Setup(s);
  FaceSystem s2 = s;
  s2.gx[s2.XFace(4, 4, 0)] *= 3.0;   // update
  s2.gy[s2.YFace(6, 5, 0)] *= 0.25;  // downdate
  // Deactivate a cell (its faces close) and move the ground tie.
  const int c = s2.CellIndex(9, 7, 0);
  s2.active[c] = 0;
  s2.gx[s2.XFace(9, 7, 0)] = s2.gx[s2.XFace(10, 7, 0)] = 0;
  s2.gy[s2.YFace(9, 7, 0)] = s2.gy[s2.YFace(9, 8, 0)] = 0;
  s2.ground_cell = 5;
  solver.Update(s2, {});
  EXPECT_EQ(solver.updown_count(), 1);
  ExpectSolvesLikeDense(solver, s2, 9);
  // ... and back (the cell re-activates).
  solver.Update(s, {});
  EXPECT_EQ(solver.updown_count(), 2);
  ExpectSolvesLikeDense(solver, s, 10);
}

TEST(CholmodSolver, RefactorisesA2DChangeAboveTheRankLimit) {
  CholmodOptions options;
  options.max_updown_rank = 3;
  CholmodSolver solver(options);
  solver.Setup(RandomSystem(12, 10, 1, 11, 0.0));
  const FaceSystem s2 = RandomSystem(12, 10, 1, 12, 0.0);
  solver.Update(s2, {});
  EXPECT_EQ(solver.updown_count(), 0);
  ExpectSolvesLikeDense(solver, s2, 13);
}

TEST(CholmodSolver, UngroundedComponentIsNotPositiveDefinite) {
  for (int nz : {1, 3}) {
    FaceSystem s = RandomSystem(6, 4, nz, 14, 0.0);
    // Cut the grid into two halves along x: the half without the ground floats.
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < 4; ++j) s.gx[s.XFace(3, j, k)] = 0;
    CholmodSolver solver;
    try {
      solver.Setup(s);
      FAIL() << "nz = " << nz;
    } catch (const NumericalError& e) {
      EXPECT_THAT(e.what(), HasSubstr("singular")) << e.what();
    }
  }
}

TEST(CholmodSolver, RefusesAFactorAboveTheMemoryLimit) {
  CholmodOptions options;
  options.memory_limit_bytes = 1e4;
  CholmodSolver solver(options);
  try {
    solver.Setup(RandomSystem(10, 10, 10, 15, 0.0));
    FAIL();
  } catch (const NumericalError& e) {
    EXPECT_THAT(e.what(), HasSubstr("factor of the 10 x 10 x 10 grid would need about"));
  }
}

TEST(CholmodOptions, RejectsNegativeRank) {
  CholmodOptions o;
  o.max_updown_rank = -1;
  EXPECT_THROW(o.Validate(), InputError);
}

}  // namespace
}  // namespace shoal::field
