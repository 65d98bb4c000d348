#include "field/pfmg_solver.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <vector>

#include "common/error.h"

namespace shoal::field {
namespace {

using ::testing::HasSubstr;

/// Box of cells [lo, hi] (inclusive) that is insulating.
struct Block {
  int lo[3];
  int hi[3];
  bool Contains(int i, int j, int k) const {
    return i >= lo[0] && i <= hi[0] && j >= lo[1] && j <= hi[1] && k >= lo[2] && k <= hi[2];
  }
};

/// Hand-assembled FaceSystem: uniform water of conductivity sigma in cubic cells of size h,
/// so every open face has g = sigma h^2 / h = sigma h; faces touching the block are closed.
FaceSystem UniformWithBlock(int nx, int ny, int nz, const Block& block) {
  constexpr double kSigma = 0.05;  // [S/m] fresh water
  constexpr double kH = 0.01;      // [m]
  const double g = kSigma * kH;
  FaceSystem s;
  s.nx = nx;
  s.ny = ny;
  s.nz = nz;
  s.active.assign(s.num_cells(), 1);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        if (block.Contains(i, j, k)) s.active[s.CellIndex(i, j, k)] = 0;
  auto open = [&](int i0, int j0, int k0, int i1, int j1, int k1) {
    return !block.Contains(i0, j0, k0) && !block.Contains(i1, j1, k1);
  };
  s.gx.assign((nx + 1) * ny * nz, 0.0);
  s.gy.assign(nx * (ny + 1) * nz, 0.0);
  s.gz.assign(nz > 1 ? nx * ny * (nz + 1) : 0, 0.0);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        if (i > 0 && open(i - 1, j, k, i, j, k)) s.gx[s.XFace(i, j, k)] = g;
        if (j > 0 && open(i, j - 1, k, i, j, k)) s.gy[s.YFace(i, j, k)] = g;
        if (k > 0 && open(i, j, k - 1, i, j, k)) s.gz[s.ZFace(i, j, k)] = g;
      }
  s.ground_cell = s.CellIndex(nx - 1, ny - 1, nz - 1);
  s.ground_conductance = g;
  return s;
}

/// The FaceSystem's operator as a dense matrix over all cells; inactive cells get identity
/// rows, which leaves the active block (the operator proper) unchanged because no open face
/// touches an inactive cell in these systems.
Eigen::MatrixXd DenseOperator(const FaceSystem& s) {
  const int n = s.num_cells();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  auto couple = [&](int c, int d, double g) {
    a(c, c) += g;
    a(d, d) += g;
    a(c, d) -= g;
    a(d, c) -= g;
  };
  for (int k = 0; k < s.nz; ++k)
    for (int j = 0; j < s.ny; ++j)
      for (int i = 0; i < s.nx; ++i) {
        const int c = s.CellIndex(i, j, k);
        if (i > 0) couple(c, s.CellIndex(i - 1, j, k), s.gx[s.XFace(i, j, k)]);
        if (j > 0) couple(c, s.CellIndex(i, j - 1, k), s.gy[s.YFace(i, j, k)]);
        if (k > 0) couple(c, s.CellIndex(i, j, k - 1), s.gz[s.ZFace(i, j, k)]);
      }
  a(s.ground_cell, s.ground_cell) += s.ground_conductance;
  for (int c = 0; c < n; ++c)
    if (!s.active[c]) a(c, c) = 1.0;
  return a;
}

/// Unit current dipoles: +1 A into one cell, -1 A out of another, one per column.
Eigen::MatrixXd Dipoles(const FaceSystem& s, const std::vector<std::pair<int, int>>& pairs) {
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(s.num_cells(), pairs.size());
  for (size_t p = 0; p < pairs.size(); ++p) {
    b(pairs[p].first, p) = 1.0;
    b(pairs[p].second, p) = -1.0;
  }
  return b;
}

/// The a-posteriori bound ||x - x*||_2 / ||x*||_2 <= kappa_2(A) ||r||_2 / ||b||_2, with
/// kappa from the dense operator's eigenvalues (the bound the test asserts).
double Condition(const Eigen::MatrixXd& a) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(a, Eigen::EigenvaluesOnly);
  return eig.eigenvalues().maxCoeff() / eig.eigenvalues().minCoeff();
}

double MaxRelativeColumnError(const Eigen::MatrixXd& x, const Eigen::MatrixXd& ref) {
  double worst = 0;
  for (Eigen::Index c = 0; c < x.cols(); ++c)
    worst = std::max(worst, (x.col(c) - ref.col(c)).norm() / ref.col(c).norm());
  return worst;
}

constexpr double kTolerance = 1e-10;  // PCG relative residual asked for in these tests

TEST(PfmgSolver, MatchesDenseSolveOn3DGridWithInsulatingBlock) {
  const FaceSystem s = UniformWithBlock(12, 10, 8, Block{{4, 3, 2}, {7, 6, 5}});
  const Eigen::MatrixXd b =
      Dipoles(s, {{s.CellIndex(1, 1, 1), s.CellIndex(10, 8, 6)},
                  {s.CellIndex(2, 5, 4), s.CellIndex(9, 5, 4)}});
  const Eigen::MatrixXd a = DenseOperator(s);
  const Eigen::MatrixXd ref = a.llt().solve(b);

  PfmgOptions options;
  options.relative_tolerance = kTolerance;
  PfmgSolver solver(options);
  solver.Setup(s);
  Eigen::MatrixXd x;
  solver.Solve(b, &x);

  // Error bound: kappa * tol (a rigorous bound for any x with that residual), times 1.01 for
  // rounding in the dense reference.
  const double bound = 1.01 * Condition(a) * kTolerance;
  EXPECT_LT(MaxRelativeColumnError(x, ref), bound);
  EXPECT_LE(solver.stats().final_relative_residual, kTolerance);
  EXPECT_EQ(solver.stats().solves, 2);
}

TEST(PfmgSolver, ReturnsZeroVoltsInInactiveCells) {
  const FaceSystem s = UniformWithBlock(12, 10, 8, Block{{4, 3, 2}, {7, 6, 5}});
  Eigen::MatrixXd b = Dipoles(s, {{s.CellIndex(1, 1, 1), s.CellIndex(10, 8, 6)}});
  b(s.CellIndex(5, 4, 3), 0) = 3.0;  // a source inside the insulator is ignored
  PfmgSolver solver;
  solver.Setup(s);
  Eigen::MatrixXd x = Eigen::MatrixXd::Constant(s.num_cells(), 1, 7.0);  // junk warm start
  solver.Solve(b, &x);
  for (int c = 0; c < s.num_cells(); ++c) {
    if (!s.active[c]) {
      EXPECT_EQ(x(c, 0), 0.0) << "cell " << c;
    }
  }
}

TEST(PfmgSolver, Solves2DSheetLikeDenseSolve) {
  const FaceSystem s = UniformWithBlock(24, 18, 1, Block{{8, 6, 0}, {13, 11, 0}});
  const Eigen::MatrixXd b = Dipoles(s, {{s.CellIndex(2, 2, 0), s.CellIndex(20, 15, 0)}});
  const Eigen::MatrixXd a = DenseOperator(s);
  const Eigen::MatrixXd ref = a.llt().solve(b);
  PfmgOptions options;
  options.relative_tolerance = kTolerance;
  PfmgSolver solver(options);
  solver.Setup(s);
  Eigen::MatrixXd x;
  solver.Solve(b, &x);
  EXPECT_LT(MaxRelativeColumnError(x, ref), 1.01 * Condition(a) * kTolerance);
}

TEST(PfmgSolver, UpdateWithMovedBlockMatchesDenseSolveOfNewSystem) {
  const Block before{{4, 3, 2}, {7, 6, 5}};
  const Block after{{5, 3, 2}, {8, 6, 5}};  // moved one cell along +x
  FaceSystem s = UniformWithBlock(12, 10, 8, before);
  const FaceSystem moved = UniformWithBlock(12, 10, 8, after);
  // Cells whose faces changed: the slab left behind and the slab newly covered.
  std::vector<int> changed;
  for (int k = 2; k <= 5; ++k)
    for (int j = 3; j <= 6; ++j) {
      changed.push_back(s.CellIndex(4, j, k));
      changed.push_back(s.CellIndex(8, j, k));
    }
  const Eigen::MatrixXd b = Dipoles(s, {{s.CellIndex(1, 1, 1), s.CellIndex(10, 8, 6)}});
  PfmgOptions options;
  options.relative_tolerance = kTolerance;
  PfmgSolver solver(options);
  solver.Setup(s);
  Eigen::MatrixXd x;
  solver.Solve(b, &x);
  solver.Update(moved, changed);
  solver.Solve(b, &x);

  const Eigen::MatrixXd a = DenseOperator(moved);
  const Eigen::MatrixXd ref = a.llt().solve(b);
  EXPECT_LT(MaxRelativeColumnError(x, ref), 1.01 * Condition(a) * kTolerance);
  EXPECT_EQ(solver.stats().setups, 1);
  EXPECT_EQ(solver.stats().updates, 1);
}

TEST(PfmgSolver, UpdateWithoutHintRewritesEveryRow) {
  FaceSystem s = UniformWithBlock(12, 10, 8, Block{{4, 3, 2}, {7, 6, 5}});
  const FaceSystem moved = UniformWithBlock(12, 10, 8, Block{{1, 1, 1}, {3, 3, 3}});
  const Eigen::MatrixXd b = Dipoles(s, {{s.CellIndex(0, 9, 0), s.CellIndex(10, 8, 6)}});
  PfmgOptions options;
  options.relative_tolerance = kTolerance;
  PfmgSolver solver(options);
  solver.Setup(s);
  solver.Update(moved, {});
  Eigen::MatrixXd x;
  solver.Solve(b, &x);
  const Eigen::MatrixXd a = DenseOperator(moved);
  EXPECT_LT(MaxRelativeColumnError(x, a.llt().solve(b)), 1.01 * Condition(a) * kTolerance);
}

TEST(PfmgSolver, WarmStartFromFieldBeforeOneCellMoveTakesFewerIterations) {
  FaceSystem s = UniformWithBlock(24, 20, 16, Block{{8, 6, 4}, {13, 11, 9}});
  const FaceSystem moved = UniformWithBlock(24, 20, 16, Block{{9, 6, 4}, {14, 11, 9}});
  const Eigen::MatrixXd b = Dipoles(s, {{s.CellIndex(2, 2, 2), s.CellIndex(21, 17, 13)}});
  PfmgSolver solver;
  solver.Setup(s);
  Eigen::MatrixXd previous;
  solver.Solve(b, &previous);
  solver.Update(moved, {});

  Eigen::MatrixXd warm = previous;
  solver.Solve(b, &warm);
  const int warm_iterations = solver.last_iterations();
  Eigen::MatrixXd cold;
  solver.Solve(b, &cold);
  const int cold_iterations = solver.last_iterations();
  // The move changes the current around the block by a finite amount, so the warm start's
  // residual is only ~10x below ||b|| (one PFMG-PCG iteration's worth); it must still save.
  EXPECT_LT(warm_iterations, cold_iterations)
      << "cold " << cold_iterations << ", warm " << warm_iterations;
}

TEST(PfmgSolver, WarmStartFromConvergedFieldNeedsAtMostOneIteration) {
  const FaceSystem s = UniformWithBlock(24, 20, 16, Block{{8, 6, 4}, {13, 11, 9}});
  const Eigen::MatrixXd b = Dipoles(s, {{s.CellIndex(2, 2, 2), s.CellIndex(21, 17, 13)}});
  PfmgSolver solver;
  solver.Setup(s);
  Eigen::MatrixXd x;
  solver.Solve(b, &x);
  const int cold_iterations = solver.last_iterations();
  solver.Solve(b, &x);
  // The guess already meets the tolerance up to the recurrence-vs-true residual gap, which
  // one more iteration closes.
  EXPECT_LE(solver.last_iterations(), 1) << "cold took " << cold_iterations;
  EXPECT_GT(cold_iterations, 5);
}

TEST(PfmgSolver, ZeroRightHandSideGivesZeroField) {
  const FaceSystem s = UniformWithBlock(8, 8, 8, Block{{2, 2, 2}, {3, 3, 3}});
  PfmgSolver solver;
  solver.Setup(s);
  Eigen::MatrixXd x = Eigen::MatrixXd::Ones(s.num_cells(), 1);
  solver.Solve(Eigen::MatrixXd::Zero(s.num_cells(), 1), &x);
  EXPECT_EQ(x.cwiseAbs().maxCoeff(), 0.0);
}

TEST(PfmgSolver, NotConvergedThrowsNumericalErrorWithIterationsAndResidual) {
  const FaceSystem s = UniformWithBlock(16, 16, 16, Block{{4, 4, 4}, {9, 9, 9}});
  PfmgOptions options;
  options.relative_tolerance = 1e-12;
  options.max_iterations = 2;  // PFMG-PCG needs ~20 for 1e-12 at this size
  PfmgSolver solver(options);
  solver.Setup(s);
  Eigen::MatrixXd x;
  try {
    solver.Solve(Dipoles(s, {{0, s.num_cells() - 2}}), &x);
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_THAT(e.what(), HasSubstr("2 iterations"));
    EXPECT_THAT(e.what(), HasSubstr("relative residual"));
  }
}

TEST(PfmgSolver, InvalidOptionsThrowInputErrorNamingTheField) {
  PfmgOptions bad_tol;
  bad_tol.relative_tolerance = 0;
  try {
    PfmgSolver solver(bad_tol);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("pfmg.relative_tolerance = 0"));
  }
  PfmgOptions bad_iter;
  bad_iter.max_iterations = 0;
  EXPECT_THROW(PfmgSolver solver(bad_iter), InputError);
}

TEST(PfmgSolver, RightHandSideOfWrongSizeThrowsInputError) {
  const FaceSystem s = UniformWithBlock(8, 8, 8, Block{{2, 2, 2}, {3, 3, 3}});
  PfmgSolver solver;
  solver.Setup(s);
  Eigen::MatrixXd x;
  EXPECT_THROW(solver.Solve(Eigen::MatrixXd::Ones(10, 1), &x), InputError);
}

TEST(PfmgSolver, UpdateWithTruncatedFaceArrayThrowsInputError) {
  const FaceSystem s = UniformWithBlock(8, 8, 8, Block{{2, 2, 2}, {3, 3, 3}});
  PfmgSolver solver;
  solver.Setup(s);
  FaceSystem bad = s;
  bad.gy.pop_back();
  EXPECT_THROW(solver.Update(bad, {0}), InputError);
}

TEST(PfmgSolver, UpdateToAnotherGridSizeRunsSetupAndSolvesIt) {
  PfmgSolver solver;
  solver.Setup(UniformWithBlock(8, 8, 8, Block{{2, 2, 2}, {3, 3, 3}}));
  const FaceSystem other = UniformWithBlock(10, 6, 4, Block{{2, 2, 1}, {3, 3, 2}});
  solver.Update(other, {});
  const Eigen::MatrixXd b = Dipoles(other, {{0, other.CellIndex(9, 5, 3)}});
  Eigen::MatrixXd x;
  solver.Solve(b, &x);
  const Eigen::MatrixXd a = DenseOperator(other);
  EXPECT_EQ(solver.stats().setups, 2);
  EXPECT_LT(MaxRelativeColumnError(x, a.llt().solve(b)), 1.01 * Condition(a) * kTolerance);
}

}  // namespace
}  // namespace shoal::field
