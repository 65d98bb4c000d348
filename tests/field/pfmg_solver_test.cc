#include "field/pfmg_solver.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "common/error.h"
#include "tests/field/internal/dense_operator.h"
#include "tests/field/internal/solver_test_support.h"

namespace shoal::field {
namespace {

using ::testing::HasSubstr;

using testing::Block;
using testing::CellPairs;
using testing::Condition;
using testing::DenseOperator;
using testing::Dipoles;
using testing::MaxRelativeColumnError;
using testing::UniformWithBlock;

constexpr double kTolerance = 1e-10;  // PCG relative residual asked for in these tests

TEST(PfmgSolver, MatchesDenseSolveOn3DGridWithInsulatingBlock) {
  const FaceSystem s = UniformWithBlock(12, 10, 8, Block{{4, 3, 2}, {7, 6, 5}});
  const Eigen::MatrixXd b = Dipoles(s, {{s.CellIndex(1, 1, 1), s.CellIndex(10, 8, 6)},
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

// ---- Transfer resistances against CHOLMOD at the default settings --------------------------

/// Unit dipoles (+1 A at plus, -1 A at minus) 6 cells apart along x, spread over the water of
/// `s` (skipping rows that cross an inactive cell), `count` of them.
CellPairs SpreadDipoles(const FaceSystem& s, int count, int phase) {
  CellPairs pairs;
  for (int p = 0; p < count; ++p) {
    const double u = std::fmod(0.618033988749895 * (p + 1 + 5 * phase), 1.0);
    const double v = std::fmod(0.754877666246693 * (p + 1 + 5 * phase), 1.0);
    const double w = std::fmod(0.569840290998053 * (p + 1 + 5 * phase), 1.0);
    const int i = 1 + static_cast<int>(u * (s.nx - 8));
    int j = 1 + static_cast<int>(v * (s.ny - 2));
    const int k = s.nz > 1 ? 1 + static_cast<int>(w * (s.nz - 2)) : 0;
    for (int tries = 0; tries < s.ny; ++tries) {
      if (s.active[s.CellIndex(i, j, k)] && s.active[s.CellIndex(i + 6, j, k)]) break;
      j = 1 + (j % (s.ny - 2));
    }
    pairs.push_back({s.CellIndex(i, j, k), s.CellIndex(i + 6, j, k)});
  }
  return pairs;
}

constexpr double kTransferTolerance = 1e-6;  // issue #3: every R within 1e-6 of the direct solve

/// Cold solve, then the block moves one cell and a warm solve follows (Update without a
/// hint); both compared with CHOLMOD on every emitter x receiver pair at the default options.
void ExpectTransferMatchesCholmod(int nx, int ny, int nz, const Block& before, const Block& after) {
  const FaceSystem s0 = UniformWithBlock(nx, ny, nz, before);
  const FaceSystem s1 = UniformWithBlock(nx, ny, nz, after);
  FaceSystem both = UniformWithBlock(nx, ny, nz, before);  // electrodes clear of both positions
  for (int c = 0; c < both.num_cells(); ++c) both.active[c] = s0.active[c] && s1.active[c];
  PfmgSolver solver;  // default options: the automatic tolerance the study chose
  testing::ExpectColdAndWarmTransferMatchCholmod(&solver, s0, s1, /*changed=*/{},
                                                 SpreadDipoles(both, 4, 0),
                                                 SpreadDipoles(both, 12, 1), kTransferTolerance);
}

TEST(PfmgSolver, TransferResistancesMatchCholmodIn3DColdAndWarm) {
  ExpectTransferMatchesCholmod(48, 28, 20, Block{{18, 10, 6}, {27, 17, 13}},
                               Block{{19, 10, 6}, {28, 17, 13}});
}

TEST(PfmgSolver, TransferResistancesMatchCholmodIn2DColdAndWarm) {
  ExpectTransferMatchesCholmod(128, 96, 1, Block{{50, 36, 0}, {69, 59, 0}},
                               Block{{51, 36, 0}, {70, 59, 0}});
}

// ---- Threads --------------------------------------------------------------------------------

/// Cold solve, one-cell move, warm solve of 5 right-hand sides with `threads` lanes.
Eigen::MatrixXd SolveMovingBlock(int threads, int* lanes) {
  const FaceSystem s0 = UniformWithBlock(24, 20, 16, Block{{8, 6, 4}, {13, 11, 9}});
  const FaceSystem s1 = UniformWithBlock(24, 20, 16, Block{{9, 6, 4}, {14, 11, 9}});
  const Eigen::MatrixXd b = Dipoles(s0, {{s0.CellIndex(2, 2, 2), s0.CellIndex(21, 17, 13)},
                                         {s0.CellIndex(1, 15, 3), s0.CellIndex(7, 15, 3)},
                                         {s0.CellIndex(16, 2, 12), s0.CellIndex(22, 2, 12)},
                                         {s0.CellIndex(3, 3, 14), s0.CellIndex(20, 18, 1)},
                                         {s0.CellIndex(15, 5, 8), s0.CellIndex(15, 15, 8)}});
  PfmgOptions options;
  options.num_threads = threads;
  PfmgSolver solver(options);
  solver.Setup(s0);
  Eigen::MatrixXd x;
  solver.Solve(b, &x);
  solver.Update(s1, {});
  solver.Solve(b, &x);
  *lanes = solver.num_lanes();
  return x;
}

TEST(PfmgSolver, ResultsAreBitwiseIdenticalForOneTwoAndThreeThreads) {
  int lanes1 = 0, lanes2 = 0, lanes3 = 0;
  const Eigen::MatrixXd x1 = SolveMovingBlock(1, &lanes1);
  const Eigen::MatrixXd x2 = SolveMovingBlock(2, &lanes2);
  const Eigen::MatrixXd x3 = SolveMovingBlock(3, &lanes3);  // 5 columns: uneven lanes
  EXPECT_EQ(lanes1, 1);
  // The test process starts MPI itself (with MPI_THREAD_MULTIPLE), so the lanes are real.
  EXPECT_EQ(lanes2, 2);
  EXPECT_EQ(lanes3, 3);
  ASSERT_EQ(x1.size(), x2.size());
  EXPECT_EQ(std::memcmp(x1.data(), x2.data(), sizeof(double) * x1.size()), 0);
  EXPECT_EQ(std::memcmp(x1.data(), x3.data(), sizeof(double) * x1.size()), 0);
}

TEST(PfmgSolver, NonConvergenceOnOneLaneThrowsForThatColumn) {
  const FaceSystem s = UniformWithBlock(16, 16, 16, Block{{4, 4, 4}, {9, 9, 9}});
  PfmgOptions options;
  options.relative_tolerance = 1e-12;
  options.max_iterations = 2;
  options.num_threads = 2;
  PfmgSolver solver(options);
  solver.Setup(s);
  Eigen::MatrixXd b = Dipoles(s, {{0, s.num_cells() - 2}, {1, s.num_cells() - 3}});
  b.col(0).setZero();  // column 0 converges trivially (zero field); column 1 cannot
  Eigen::MatrixXd x;
  try {
    solver.Solve(b, &x);
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_THAT(e.what(), HasSubstr("right-hand side 1 of 2"));
    EXPECT_THAT(e.what(), HasSubstr("2 iterations"));
  }
  // hypre's global error flag was cleared: the next, feasible solve succeeds.
  PfmgSolver ok;
  ok.Setup(s);
  EXPECT_NO_THROW(ok.Solve(b, &x));
}

TEST(PfmgSolver, PreconditionerBreakdownIsReportedNotReturned) {
  // hypre's non-Galerkin coarse operators break down on this grid (PCG stops after one
  // iteration with x unchanged and its recurrence residual 0; red/black Gauss-Seidel, which
  // hypre pairs with the same coarse operators, does too): the true-residual check must turn
  // that into a NumericalError, never a field.
  const FaceSystem s = UniformWithBlock(16, 16, 16, Block{{4, 4, 4}, {9, 9, 9}});
  PfmgOptions options;
  options.coarse_operator = PfmgCoarseOperator::kNonGalerkin;
  PfmgSolver solver(options);
  solver.Setup(s);
  Eigen::MatrixXd x;
  EXPECT_THROW(solver.Solve(Dipoles(s, {{0, s.num_cells() - 2}}), &x), NumericalError);
}

TEST(PfmgSolver, AutomaticToleranceDependsOnTheDimension) {
  PfmgSolver solver;  // relative_tolerance = 0: automatic
  solver.Setup(UniformWithBlock(8, 8, 8, Block{{2, 2, 2}, {3, 3, 3}}));
  EXPECT_EQ(solver.tolerance(), kPfmgTolerance3D);
  solver.Setup(UniformWithBlock(16, 16, 1, Block{{2, 2, 0}, {3, 3, 0}}));
  EXPECT_EQ(solver.tolerance(), kPfmgTolerance2D);
  PfmgOptions fixed;
  fixed.relative_tolerance = 1e-7;
  PfmgSolver explicit_solver(fixed);
  explicit_solver.Setup(UniformWithBlock(16, 16, 1, Block{{2, 2, 0}, {3, 3, 0}}));
  EXPECT_EQ(explicit_solver.tolerance(), 1e-7);
}

TEST(PfmgSolver, InvalidOptionsThrowInputErrorNamingTheField) {
  PfmgOptions bad_tol;
  bad_tol.relative_tolerance = 1;
  try {
    PfmgSolver solver(bad_tol);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("pfmg.relative_tolerance = 1; must be in (0, 1)"));
  }
  PfmgOptions bad_iter;
  bad_iter.max_iterations = 0;
  EXPECT_THROW(PfmgSolver solver(bad_iter), InputError);
}

TEST(PfmgSolver, InvalidSmootherCoarseningAndThreadOptionsThrowInputError) {
  auto message = [](const PfmgOptions& o) -> std::string {
    try {
      PfmgSolver solver(o);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  PfmgOptions relax;
  relax.relaxation = static_cast<PfmgRelaxation>(3);  // hypre's non-symmetric RB-GS: not for CG
  EXPECT_THAT(message(relax), HasSubstr("pfmg.relaxation = 3"));
  PfmgOptions weight;
  weight.jacobi_weight = 1.5;
  EXPECT_THAT(message(weight), HasSubstr("pfmg.jacobi_weight = 1.5; must be in [0, 1]"));
  PfmgOptions rap;
  rap.coarse_operator = static_cast<PfmgCoarseOperator>(2);
  EXPECT_THAT(message(rap), HasSubstr("pfmg.coarse_operator = 2"));
  PfmgOptions threads;
  threads.num_threads = -1;
  EXPECT_THAT(message(threads), HasSubstr("pfmg.num_threads = -1; must be in 0..64"));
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
