#include "field/multigrid_solver.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "common/error.h"
#include "tests/field/internal/dense_operator.h"
#include "tests/field/internal/solver_test_support.h"

namespace shoal::field {
namespace {

using ::testing::AnyOf;
using testing::Block;
using testing::BuildSystem;
using testing::CellPairs;
using testing::Condition;
using testing::DenseOperator;
using testing::Dipoles;
using ::testing::HasSubstr;
using testing::kSigma;
using testing::MaxRelativeColumnError;
using testing::UniformWithBlock;

// ---- Grids ----------------------------------------------------------------------------------

/// Cells that were inactive in `before` and are not in `after`, plus the reverse: the cells
/// whose faces changed when a block moved (the Update hint).
std::vector<int> ChangedCells(const FaceSystem& before, const FaceSystem& after) {
  std::vector<int> changed;
  for (int c = 0; c < before.num_cells(); ++c)
    if (before.active[c] != after.active[c]) changed.push_back(c);
  return changed;
}

/// `count` dipoles between active cells, spread over the grid by a low-discrepancy sequence
/// (the two poles of a dipole are at unrelated places, so every column is a different field).
CellPairs ScatteredDipoles(const FaceSystem& s, int count, int phase) {
  CellPairs pairs;
  auto cell = [&](int q) {
    for (;; q += 7) {
      const double u = std::fmod(0.618033988749895 * (q + 1), 1.0);
      const double v = std::fmod(0.754877666246693 * (q + 1), 1.0);
      const double w = std::fmod(0.569840290998053 * (q + 1), 1.0);
      const int c = s.CellIndex(static_cast<int>(u * s.nx), static_cast<int>(v * s.ny),
                                static_cast<int>(w * s.nz));
      if (s.active[c]) return c;
    }
  };
  for (int p = 0; p < count; ++p) {
    const int q = 2 * (p + 11 * phase);
    int plus = cell(q), minus = cell(q + 1);
    if (plus == minus) minus = cell(q + 3);
    pairs.push_back({plus, minus});
  }
  return pairs;
}

// ---- Reference and error bounds --------------------------------------------------------------

/// max over columns of ||b - A x|| / ||b|| (columns with b = 0: ||A x||, which must be 0).
double MaxRelativeResidual(const Eigen::MatrixXd& a,
                           const Eigen::MatrixXd& b,
                           const Eigen::MatrixXd& x) {
  double worst = 0;
  for (Eigen::Index c = 0; c < b.cols(); ++c) {
    const double r = (b.col(c) - a * x.col(c)).norm();
    const double bn = b.col(c).norm();
    worst = std::max(worst, bn > 0 ? r / bn : r);
  }
  return worst;
}

/// The dense reference of one system: A, its Cholesky solve of b, kappa_2(A).
struct Dense {
  Eigen::MatrixXd a, ref;
  double kappa = 0;
  double ref_residual = 0;  // max relative residual of `ref` itself (rounding of the dense solve)
};

/// kappa_2 of the system's operator, memoised: several tests share a tank, and the dense
/// eigenvalues are most of this file's run time.
double CachedCondition(const FaceSystem& s, const Eigen::MatrixXd& a) {
  static std::map<std::string, double> cache;
  std::string key = std::to_string(s.nx) + "x" + std::to_string(s.ny) + "x" + std::to_string(s.nz);
  auto append = [&](const void* data, size_t bytes) {
    key.append(static_cast<const char*>(data), bytes);
  };
  append(s.gx.data(), sizeof(double) * s.gx.size());
  append(s.gy.data(), sizeof(double) * s.gy.size());
  append(s.gz.data(), sizeof(double) * s.gz.size());
  append(s.active.data(), s.active.size());
  append(&s.ground_cell, sizeof(s.ground_cell));
  append(&s.ground_conductance, sizeof(s.ground_conductance));
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, Condition(a)).first;
  return it->second;
}

Dense DenseSolve(const FaceSystem& s, const Eigen::MatrixXd& b) {
  Dense d;
  d.a = DenseOperator(s);
  d.ref = d.a.llt().solve(b);
  d.kappa = CachedCondition(s, d.a);
  d.ref_residual = MaxRelativeResidual(d.a, b, d.ref);
  return d;
}

/// The solver's true residual may exceed its tolerance by the rounding gap between the PCG
/// recurrence and b - A x; the solver itself accepts up to 10x (kTrueResidualSlack in the .cc).
constexpr double kResidualSlack = 10;
constexpr double kTolerance = 1e-10;  // PCG relative residual asked for in these tests

/// Asserts that `x` solves A x = b as well as the solver promises and, by the a-posteriori
/// bound ||x - ref|| / ||ref|| <= kappa_2(A) (||r_x|| + ||r_ref||) / ||b|| (both residuals
/// measured with the dense A; 1.01 for ||ref|| vs ||x*||), that it matches the dense solve.
void ExpectMatchesDense(const Dense& d,
                        const Eigen::MatrixXd& b,
                        const Eigen::MatrixXd& x,
                        double tolerance) {
  ASSERT_EQ(x.rows(), d.ref.rows());
  ASSERT_EQ(x.cols(), d.ref.cols());
  ASSERT_TRUE(x.allFinite());
  const double residual = MaxRelativeResidual(d.a, b, x);
  EXPECT_LE(residual, kResidualSlack * tolerance);
  const double bound = 1.01 * d.kappa * (residual + d.ref_residual);
  EXPECT_LT(MaxRelativeColumnError(x, d.ref), bound)
      << "kappa " << d.kappa << ", residual " << residual;
}

MultigridOptions Tight() {
  MultigridOptions o;
  o.relative_tolerance = kTolerance;
  return o;
}

/// The 13 x 10 x 9 tank used by most tests: odd x and z so the last aggregate on those axes
/// is a half block on every level, 1170 cells > kMultigridCoarsestCells.
FaceSystem OddTank(const Block& block = Block{{4, 3, 2}, {7, 6, 5}}) {
  return UniformWithBlock(13, 10, 9, block);
}

/// Sets `solver` up on `s`, solves `b` from a cold start and checks the field with
/// ExpectMatchesDense at kTolerance (what Tight() asks for). Returns the field.
Eigen::MatrixXd SolveAndExpectMatchesDense(MultigridSolver* solver,
                                           const FaceSystem& s,
                                           const Eigen::MatrixXd& b) {
  solver->Setup(s);
  Eigen::MatrixXd x;
  solver->Solve(b, &x);
  ExpectMatchesDense(DenseSolve(s, b), b, x, kTolerance);
  return x;
}

// ---- Accuracy against the dense solve ------------------------------------------------------

TEST(MultigridSolver, MatchesDenseSolveOnOdd3DGridWithInsulatingBlock) {
  const FaceSystem s = OddTank();
  const Eigen::MatrixXd b = Dipoles(s, {{s.CellIndex(1, 1, 1), s.CellIndex(11, 8, 7)},
                                        {s.CellIndex(2, 5, 4), s.CellIndex(9, 5, 4)},
                                        {s.CellIndex(0, 0, 0), s.CellIndex(12, 9, 8)},
                                        {s.CellIndex(12, 0, 8), s.CellIndex(6, 9, 0)}});
  MultigridSolver solver(Tight());
  SolveAndExpectMatchesDense(&solver, s, b);
  EXPECT_GE(solver.num_levels(), 2);
  EXPECT_LE(solver.stats().final_relative_residual, kResidualSlack * kTolerance);
  EXPECT_EQ(solver.stats().solves, 4);
  EXPECT_EQ(solver.stats().setups, 1);
  EXPECT_EQ(solver.stats().name, "multigrid-pcg");
}

TEST(MultigridSolver, BuildsAtLeastThreeLevelsOnALargerGrid) {
  MultigridSolver solver;
  solver.Setup(UniformWithBlock(24, 20, 18, Block{{8, 6, 4}, {13, 11, 9}}));
  EXPECT_GE(solver.num_levels(), 3);
  MultigridSolver tiny;  // 5 x 5 x 4 = 100 cells: the fine grid is the coarsest
  tiny.Setup(UniformWithBlock(5, 5, 4, Block{{1, 1, 1}, {2, 2, 2}}));
  EXPECT_EQ(tiny.num_levels(), 1);
}

TEST(MultigridSolver, MatchesDenseSolveOnThinAndOddShapes) {
  // nz = 2 and 3: the first coarsening turns a 3D level into a 2D one (nz = 1) or leaves a
  // half aggregate of one plane; an axis of length 1 never coarsens.
  struct Shape {
    int nx, ny, nz;
  };
  for (const Shape& g : {Shape{15, 13, 2}, Shape{9, 17, 3}, Shape{129, 1, 3}}) {
    SCOPED_TRACE(::testing::Message() << g.nx << "x" << g.ny << "x" << g.nz);
    const FaceSystem s = UniformWithBlock(g.nx, g.ny, g.nz, Block{{3, 0, 1}, {5, g.ny / 2, 1}});
    const Eigen::MatrixXd b = Dipoles(s, ScatteredDipoles(s, 3, 0));
    MultigridSolver solver(Tight());
    SolveAndExpectMatchesDense(&solver, s, b);
    EXPECT_GE(solver.num_levels(), 2);
  }
}

TEST(MultigridSolver, Solves2DSheetWithOddSizesLikeDenseSolve) {
  const FaceSystem s = UniformWithBlock(25, 19, 1, Block{{8, 6, 0}, {13, 11, 0}});
  const Eigen::MatrixXd b = Dipoles(s, {{s.CellIndex(2, 2, 0), s.CellIndex(22, 17, 0)},
                                        {s.CellIndex(0, 18, 0), s.CellIndex(24, 0, 0)},
                                        {s.CellIndex(7, 9, 0), s.CellIndex(14, 9, 0)}});
  MultigridSolver solver(Tight());
  SolveAndExpectMatchesDense(&solver, s, b);
  EXPECT_GE(solver.num_levels(), 2);
}

TEST(MultigridSolver, ReturnsExactlyZeroVoltsInInactiveCells) {
  const FaceSystem s = OddTank();
  Eigen::MatrixXd b = Dipoles(s, {{s.CellIndex(1, 1, 1), s.CellIndex(11, 8, 7)}});
  b(s.CellIndex(5, 4, 3), 0) = 3.0;  // a source inside the insulator is ignored
  MultigridSolver solver(Tight());
  solver.Setup(s);
  Eigen::MatrixXd x = Eigen::MatrixXd::Constant(s.num_cells(), 1, 7.0);  // junk warm start
  solver.Solve(b, &x);
  int inactive = 0;
  for (int c = 0; c < s.num_cells(); ++c) {
    if (!s.active[c]) {
      ++inactive;
      EXPECT_EQ(x(c, 0), 0.0) << "cell " << c;
    }
  }
  EXPECT_EQ(inactive, 4 * 4 * 4);
  // The ignored source changes nothing: same field as without it (dense reference).
  Eigen::MatrixXd b_water = b;
  b_water(s.CellIndex(5, 4, 3), 0) = 0;
  ExpectMatchesDense(DenseSolve(s, b_water), b_water, x, kTolerance);
}

// ---- Update and warm starts ----------------------------------------------------------------

TEST(MultigridSolver, UpdateWithMovedBlockMatchesDenseSolveOfNewSystem) {
  const FaceSystem s = OddTank(Block{{4, 3, 2}, {7, 6, 5}});
  const FaceSystem moved = OddTank(Block{{5, 3, 2}, {8, 6, 5}});  // one cell along +x
  const Eigen::MatrixXd b = Dipoles(s, {{s.CellIndex(1, 1, 1), s.CellIndex(11, 8, 7)},
                                        {s.CellIndex(2, 5, 4), s.CellIndex(10, 5, 4)}});
  MultigridSolver solver(Tight());
  solver.Setup(s);
  Eigen::MatrixXd x;
  solver.Solve(b, &x);
  solver.Update(moved, ChangedCells(s, moved));
  solver.Solve(b, &x);
  ExpectMatchesDense(DenseSolve(moved, b), b, x, kTolerance);
  EXPECT_EQ(solver.stats().setups, 1);
  EXPECT_EQ(solver.stats().updates, 1);
  for (int c = 0; c < moved.num_cells(); ++c) {
    if (!moved.active[c]) {
      ASSERT_EQ(x.row(c).cwiseAbs().maxCoeff(), 0.0) << "inactive cell " << c;
    }
  }
}

TEST(MultigridSolver, UpdateWithoutHintMatchesDenseSolve) {
  const FaceSystem s = OddTank(Block{{4, 3, 2}, {7, 6, 5}});
  const FaceSystem moved = OddTank(Block{{1, 1, 1}, {3, 3, 3}});
  const Eigen::MatrixXd b = Dipoles(s, {{s.CellIndex(0, 9, 0), s.CellIndex(11, 8, 7)}});
  MultigridSolver solver(Tight());
  solver.Setup(s);
  solver.Update(moved, {});
  Eigen::MatrixXd x;
  solver.Solve(b, &x);
  ExpectMatchesDense(DenseSolve(moved, b), b, x, kTolerance);
}

/// Cold solve on `before`, Update to `after`, then the iterations of a warm solve from the
/// field before the move and of a cold solve of the new system (last_iterations, one column).
void WarmAndColdIterations(const FaceSystem& before,
                           const FaceSystem& after,
                           const Eigen::MatrixXd& b,
                           int* warm,
                           int* cold) {
  MultigridSolver solver;
  solver.Setup(before);
  Eigen::MatrixXd previous;
  solver.Solve(b, &previous);
  solver.Update(after, ChangedCells(before, after));
  Eigen::MatrixXd x = previous;
  const long before_its = solver.stats().iterations;
  solver.Solve(b, &x);
  *warm = solver.last_iterations();
  EXPECT_EQ(solver.stats().iterations - before_its, *warm);
  Eigen::MatrixXd fresh;
  solver.Solve(b, &fresh);
  *cold = solver.last_iterations();
}

TEST(MultigridSolver, WarmStartAfterOneCellMoveTakesFewerIterationsThanCold) {
  const FaceSystem s = UniformWithBlock(24, 20, 18, Block{{8, 6, 4}, {13, 11, 9}});
  const FaceSystem moved = UniformWithBlock(24, 20, 18, Block{{9, 6, 4}, {14, 11, 9}});
  const Eigen::MatrixXd b = Dipoles(s, {{s.CellIndex(2, 2, 2), s.CellIndex(21, 17, 13)}});
  int warm = 0, cold = 0;
  WarmAndColdIterations(s, moved, b, &warm, &cold);
  // The move changes the current around the block by a finite amount, so the warm start
  // saves a few iterations, not most of them.
  EXPECT_LT(warm, cold) << "cold " << cold << ", warm " << warm;
}

TEST(MultigridSolver, WarmStartFromConvergedFieldNeedsAtMostOneIteration) {
  const FaceSystem s = UniformWithBlock(24, 20, 18, Block{{8, 6, 4}, {13, 11, 9}});
  const Eigen::MatrixXd b = Dipoles(s, {{s.CellIndex(2, 2, 2), s.CellIndex(21, 17, 13)},
                                        {s.CellIndex(20, 3, 1), s.CellIndex(2, 15, 16)}});
  MultigridSolver solver;
  solver.Setup(s);
  Eigen::MatrixXd x;
  solver.Solve(b, &x);
  const int cold = solver.last_iterations();
  const long cold_total = solver.stats().iterations;
  solver.Solve(b, &x);
  // The guess already meets the tolerance up to the recurrence-vs-true residual gap, which
  // one more iteration closes.
  EXPECT_LE(solver.last_iterations(), 1) << "cold took " << cold;
  EXPECT_LE(solver.stats().iterations - cold_total, 2);
  EXPECT_GT(cold, 3);
}

TEST(MultigridSolver, CellsThatTurnActiveGetAFiniteGuessAndConverge) {
  // The block moves by two cells, so a two-cell-thick slab turns from insulator to water. The
  // warm start holds NaN there (junk from the caller; inactive cells' guesses must be
  // ignored): the newly active cells get the neighbour mean and the solve converges.
  const FaceSystem s = OddTank(Block{{4, 3, 2}, {7, 6, 5}});
  const FaceSystem moved = OddTank(Block{{6, 3, 2}, {9, 6, 5}});
  const Eigen::MatrixXd b = Dipoles(s, {{s.CellIndex(1, 1, 1), s.CellIndex(11, 8, 7)}});
  MultigridSolver solver(Tight());
  solver.Setup(s);
  Eigen::MatrixXd x;
  solver.Solve(b, &x);
  solver.Update(moved, ChangedCells(s, moved));
  Eigen::MatrixXd warm = x;
  for (int c = 0; c < s.num_cells(); ++c)
    if (!s.active[c]) warm(c, 0) = std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd filled = warm;
  solver.Solve(b, &filled);
  const int filled_iterations = solver.last_iterations();
  ExpectMatchesDense(DenseSolve(moved, b), b, filled, kTolerance);
  // The fill is only used in the first Solve after an Update: the same warm start again has
  // the vacated cells at 0 V (the NaN is dropped) and should not beat the filled guess.
  Eigen::MatrixXd unfilled = warm;
  solver.Solve(b, &unfilled);
  EXPECT_TRUE(unfilled.allFinite());
  EXPECT_LE(filled_iterations, solver.last_iterations());
}

// ---- Many columns, bitwise identity -------------------------------------------------------

void ExpectColumnsBitwiseEqualToSolvingAlone(const FaceSystem& s,
                                             const Eigen::MatrixXd& b,
                                             const Eigen::MatrixXd& together,
                                             const Eigen::MatrixXd& warm) {
  for (Eigen::Index c = 0; c < b.cols(); ++c) {
    MultigridSolver alone_solver(Tight());
    alone_solver.Setup(s);
    Eigen::MatrixXd alone = warm.size() ? Eigen::MatrixXd(warm.col(c)) : Eigen::MatrixXd();
    alone_solver.Solve(b.col(c), &alone);
    ASSERT_EQ(alone.rows(), together.rows());
    EXPECT_EQ(std::memcmp(alone.data(), together.col(c).data(), sizeof(double) * alone.rows()), 0)
        << "column " << c << " of " << b.cols() << ": max difference "
        << (alone.col(0) - together.col(c)).cwiseAbs().maxCoeff();
  }
}

TEST(MultigridSolver, SixAndNineColumnsUsePartialLaneGroupsAndMatchDenseSolve) {
  const FaceSystem s = OddTank();
  for (int cols : {6, 9}) {
    SCOPED_TRACE(::testing::Message() << cols << " columns");
    const Eigen::MatrixXd b = Dipoles(s, ScatteredDipoles(s, cols, 1));
    MultigridSolver solver(Tight());
    SolveAndExpectMatchesDense(&solver, s, b);
    EXPECT_EQ(solver.stats().solves, cols);
  }
}

TEST(MultigridSolver, ColumnSolvedAloneIsBitwiseEqualToColumnSolvedWithOthers) {
  // The header promises each column's arithmetic is independent of the lanes next to it: so
  // column c in lane c % 4 of a group of 9 equals the same column in lane 0 alone, bit for
  // bit, cold and warm-started after an Update.
  const FaceSystem s = OddTank();
  const Eigen::MatrixXd b = Dipoles(s, ScatteredDipoles(s, 9, 2));
  MultigridSolver solver(Tight());
  solver.Setup(s);
  Eigen::MatrixXd x;
  solver.Solve(b, &x);
  ExpectColumnsBitwiseEqualToSolvingAlone(s, b, x, Eigen::MatrixXd());

  // Warm start: a perturbed guess per column (different iteration counts per lane).
  Eigen::MatrixXd warm = x;
  for (Eigen::Index c = 0; c < warm.cols(); ++c) warm.col(c) *= 1.0 + 0.1 * c;
  Eigen::MatrixXd together = warm;
  solver.Solve(b, &together);
  ExpectColumnsBitwiseEqualToSolvingAlone(s, b, together, warm);
}

// ---- Zero right-hand sides ------------------------------------------------------------------

TEST(MultigridSolver, ZeroRightHandSideGivesZeroField) {
  const FaceSystem s = OddTank();
  MultigridSolver solver;
  solver.Setup(s);
  Eigen::MatrixXd cold;
  solver.Solve(Eigen::MatrixXd::Zero(s.num_cells(), 1), &cold);
  EXPECT_EQ(cold.cwiseAbs().maxCoeff(), 0.0) << "cold";
  // A warm start does not change the solution of A x = 0, which is x = 0.
  Eigen::MatrixXd warm = Eigen::MatrixXd::Ones(s.num_cells(), 1);
  solver.Solve(Eigen::MatrixXd::Zero(s.num_cells(), 1), &warm);
  EXPECT_EQ(warm.cwiseAbs().maxCoeff(), 0.0) << "warm start of ones";
}

TEST(MultigridSolver, ZeroColumnAmongNonZeroColumnsGivesZeroColumn) {
  const FaceSystem s = OddTank();
  Eigen::MatrixXd b = Dipoles(s, ScatteredDipoles(s, 5, 3));
  b.col(1).setZero();
  MultigridSolver solver(Tight());
  // The dense check measures column 1 (b = 0) by ||A x||, which is 0 exactly.
  const Eigen::MatrixXd x = SolveAndExpectMatchesDense(&solver, s, b);
  EXPECT_EQ(x.col(1).cwiseAbs().maxCoeff(), 0.0);
  // The same with a warm start of ones in every column.
  Eigen::MatrixXd warm = Eigen::MatrixXd::Ones(s.num_cells(), b.cols());
  solver.Solve(b, &warm);
  EXPECT_EQ(warm.col(1).cwiseAbs().maxCoeff(), 0.0) << "warm start of ones";
}

// ---- Failures -------------------------------------------------------------------------------

TEST(MultigridSolver, NotConvergedThrowsNumericalErrorWithIterationsAndResidual) {
  const FaceSystem s = OddTank();
  MultigridOptions options;
  options.relative_tolerance = 1e-13;
  options.max_iterations = 1;  // multigrid-PCG needs ~10 for 1e-13 at this size
  MultigridSolver solver(options);
  solver.Setup(s);
  Eigen::MatrixXd x;
  try {
    solver.Solve(Dipoles(s, {{s.CellIndex(0, 0, 0), s.CellIndex(11, 8, 7)}}), &x);
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_THAT(e.what(), HasSubstr("1 iterations"));
    EXPECT_THAT(e.what(), HasSubstr("relative residual"));
    EXPECT_THAT(e.what(), HasSubstr("right-hand side 0 of 1"));
    EXPECT_THAT(e.what(), HasSubstr("max_iterations"));  // what to change
  }
}

TEST(MultigridSolver, NotConvergedStillWritesTheColumnsThatConverged) {
  // Columns 1 and 5 (lane 1 of both groups) start from their converged fields and need at
  // most one iteration; columns 0 and 4 start cold and cannot reach 1e-12 in one. The error
  // names column 0, and columns 1 and 5 are written: bitwise what solving them alone gives
  // (the header's lane independence).
  const FaceSystem s = OddTank();
  const Eigen::MatrixXd b = Dipoles(s, ScatteredDipoles(s, 6, 4));
  MultigridOptions converge;
  converge.relative_tolerance = 1e-13;
  MultigridSolver reference(converge);
  reference.Setup(s);
  Eigen::MatrixXd solved;
  reference.Solve(b, &solved);

  MultigridOptions options;
  options.relative_tolerance = 1e-12;
  options.max_iterations = 1;
  // A warm start a little off the solution (3e-12 relative, 3x the tolerance), so that one
  // iteration is needed and changes the column: a column left unwritten would keep the
  // perturbed guess.
  Eigen::MatrixXd warm = solved * (1 + 3e-12);
  for (int c : {0, 2, 3, 4}) warm.col(c).setZero();
  Eigen::MatrixXd x = warm;
  MultigridSolver solver(options);
  solver.Setup(s);
  try {
    solver.Solve(b, &x);
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_THAT(e.what(), HasSubstr("right-hand side 0 of 6"));
    EXPECT_THAT(e.what(), HasSubstr("1 iterations"));
  }
  for (int c : {1, 5}) {
    SCOPED_TRACE(::testing::Message() << "column " << c);
    MultigridSolver alone_solver(options);
    alone_solver.Setup(s);
    Eigen::MatrixXd alone = warm.col(c);
    ASSERT_NO_THROW(alone_solver.Solve(b.col(c), &alone));
    EXPECT_EQ(alone_solver.last_iterations(), 1);
    EXPECT_TRUE(alone.col(0) != warm.col(c));  // the one iteration moved it
    EXPECT_EQ(std::memcmp(alone.data(), x.col(c).data(), sizeof(double) * alone.rows()), 0);
  }
}

/// A hollow insulating box: its shell is inactive, its inside active water with no open face
/// to the rest of the tank (nor to the ground cell at the far corner).
FaceSystem SealedPocket(int nx, int ny, int nz, const Block& shell) {
  const Block inside{{shell.lo[0] + 1, shell.lo[1] + 1, nz > 1 ? shell.lo[2] + 1 : 0},
                     {shell.hi[0] - 1, shell.hi[1] - 1, nz > 1 ? shell.hi[2] - 1 : 0}};
  return BuildSystem(
      nx, ny, nz,
      [=](int i, int j, int k) { return shell.Contains(i, j, k) && !inside.Contains(i, j, k); },
      [](int, int, int) { return kSigma; });
}

void ExpectSealedError(const std::function<void()>& f) {
  try {
    f();
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_THAT(e.what(), AnyOf(HasSubstr("sealed"), HasSubstr("no conducting path")));
  }
}

TEST(MultigridSolver, WaterSealedOffByInsulatorsThrowsAtSetupAndUpdate) {
  const FaceSystem sealed3d = SealedPocket(13, 10, 9, Block{{3, 2, 2}, {8, 7, 6}});
  const FaceSystem sealed2d = SealedPocket(25, 19, 1, Block{{5, 5, 0}, {12, 11, 0}});
  {
    MultigridSolver solver;
    ExpectSealedError([&] { solver.Setup(sealed3d); });
  }
  {
    MultigridSolver solver;
    ExpectSealedError([&] { solver.Setup(sealed2d); });
  }
  // Update of a good system into a sealed one (same grid) throws too.
  MultigridSolver solver;
  solver.Setup(OddTank());
  ExpectSealedError([&] { solver.Update(sealed3d, {}); });
  // Nor does a Solve after that failed Update return a field (of the singular system, or of
  // a half-updated hierarchy): it throws.
  Eigen::MatrixXd x;
  const Eigen::MatrixXd b = Dipoles(sealed3d, {{0, sealed3d.CellIndex(12, 9, 0)}});
  EXPECT_ANY_THROW(solver.Solve(b, &x));
}

// ---- Options --------------------------------------------------------------------------------

std::string ValidateMessage(const MultigridOptions& o) {
  try {
    o.Validate();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(MultigridSolver, InvalidOptionsThrowInputErrorNamingTheField) {
  auto with = [](auto set) {
    MultigridOptions o;
    set(o);
    return o;
  };
  EXPECT_THAT(ValidateMessage(with([](auto& o) { o.relative_tolerance = -1; })),
              HasSubstr("multigrid.relative_tolerance = -1"));
  EXPECT_THAT(ValidateMessage(with([](auto& o) { o.relative_tolerance = 1; })),
              HasSubstr("multigrid.relative_tolerance = 1"));
  EXPECT_THAT(ValidateMessage(with([](auto& o) { o.max_iterations = 0; })),
              HasSubstr("multigrid.max_iterations = 0"));
  EXPECT_THAT(ValidateMessage(with([](auto& o) { o.smoothing_sweeps = 0; })),
              HasSubstr("multigrid.smoothing_sweeps = 0"));
  EXPECT_THAT(ValidateMessage(with([](auto& o) { o.smoothing_sweeps = 11; })),
              HasSubstr("multigrid.smoothing_sweeps = 11"));
  EXPECT_THAT(ValidateMessage(with([](auto& o) { o.coarse_scale = 0.5; })),
              HasSubstr("multigrid.coarse_scale = 0.5"));
  EXPECT_THAT(ValidateMessage(with([](auto& o) { o.coarse_scale = 2.0; })),
              HasSubstr("multigrid.coarse_scale = 2"));
  EXPECT_THAT(ValidateMessage(with([](auto& o) {
                o.relative_tolerance = std::numeric_limits<double>::quiet_NaN();
              })),
              HasSubstr("multigrid.relative_tolerance"));
  // The constructor validates.
  EXPECT_THROW(MultigridSolver solver(with([](auto& o) { o.max_iterations = 0; })), InputError);
}

TEST(MultigridSolver, DefaultAndBoundaryOptionsValidate) {
  EXPECT_NO_THROW(MultigridOptions{}.Validate());
  MultigridOptions edges;
  edges.relative_tolerance = 0.5;
  edges.max_iterations = 1;
  edges.smoothing_sweeps = 10;
  edges.coarse_scale = 1.0;
  EXPECT_NO_THROW(edges.Validate());
  edges.smoothing_sweeps = 1;
  edges.coarse_scale = 1.999;
  EXPECT_NO_THROW(edges.Validate());
}

TEST(MultigridSolver, ToleranceIsAutomaticForZeroAndTheGivenValueOtherwise) {
  EXPECT_EQ(MultigridSolver().tolerance(), kMultigridTolerance);
  MultigridOptions fixed;
  fixed.relative_tolerance = 1e-7;
  EXPECT_EQ(MultigridSolver(fixed).tolerance(), 1e-7);
}

// ---- Bad input ------------------------------------------------------------------------------

TEST(MultigridSolver, RightHandSideOfWrongSizeThrowsInputError) {
  MultigridSolver solver;
  solver.Setup(OddTank());
  Eigen::MatrixXd x;
  EXPECT_THROW(solver.Solve(Eigen::MatrixXd::Ones(10, 1), &x), InputError);
}

TEST(MultigridSolver, TruncatedFaceArrayThrowsInputErrorInSetupAndUpdate) {
  const FaceSystem s = OddTank();
  FaceSystem bad = s;
  bad.gx.pop_back();
  MultigridSolver fresh;
  EXPECT_THROW(fresh.Setup(bad), InputError);
  MultigridSolver solver;
  solver.Setup(s);
  EXPECT_THROW(solver.Update(bad, {0}), InputError);
  FaceSystem bad_z = s;
  bad_z.gz.resize(bad_z.gz.size() + 1, 0.0);
  EXPECT_THROW(solver.Update(bad_z, {}), InputError);
}

TEST(MultigridSolver, UpdateWithChangedCellOutsideGridThrowsInputError) {
  const FaceSystem s = OddTank();
  MultigridSolver solver;
  solver.Setup(s);
  EXPECT_THROW(solver.Update(s, {0, s.num_cells()}), InputError);
  EXPECT_THROW(solver.Update(s, {-1}), InputError);
}

TEST(MultigridSolver, UpdateToAnotherGridSizeRunsSetupAndSolvesIt) {
  MultigridSolver solver(Tight());
  solver.Setup(OddTank());
  const FaceSystem other = UniformWithBlock(11, 7, 5, Block{{2, 2, 1}, {3, 3, 2}});
  solver.Update(other, {});
  EXPECT_EQ(solver.stats().setups, 2);
  const Eigen::MatrixXd b = Dipoles(other, {{0, other.CellIndex(10, 6, 4)}});
  // A warm start of the old grid's shape is the wrong shape: it is zeroed.
  Eigen::MatrixXd x = Eigen::MatrixXd::Ones(OddTank().num_cells(), 1);
  solver.Solve(b, &x);
  ExpectMatchesDense(DenseSolve(other, b), b, x, kTolerance);
}

// ---- Cycle variants and robustness ----------------------------------------------------------

TEST(MultigridSolver, VCycleAndOneSmoothingSweepConvergeToDenseSolve) {
  const FaceSystem s = OddTank();
  const Eigen::MatrixXd b = Dipoles(s, ScatteredDipoles(s, 3, 5));
  const Dense d = DenseSolve(s, b);
  for (bool w_cycle : {false, true}) {
    for (int sweeps : {1, 2}) {
      SCOPED_TRACE(::testing::Message() << "w_cycle " << w_cycle << ", sweeps " << sweeps);
      MultigridOptions o = Tight();
      o.w_cycle = w_cycle;
      o.smoothing_sweeps = sweeps;
      MultigridSolver solver(o);
      solver.Setup(s);
      Eigen::MatrixXd x;
      solver.Solve(b, &x);
      ExpectMatchesDense(d, b, x, kTolerance);
    }
  }
}

TEST(MultigridSolver, CoarseScaleOneConvergesToDenseSolve) {
  // coarse_scale = 1: plain Galerkin P^T A P (no over-correction), the edge of the range.
  const FaceSystem s = UniformWithBlock(25, 19, 1, Block{{8, 6, 0}, {13, 11, 0}});
  const Eigen::MatrixXd b = Dipoles(s, ScatteredDipoles(s, 2, 6));
  MultigridOptions o = Tight();
  o.coarse_scale = 1.0;
  MultigridSolver solver(o);
  SolveAndExpectMatchesDense(&solver, s, b);
}

/// A conductor block `contrast` x water (faces inside it contrast x, faces at its surface the
/// harmonic mean, ~2 x water) next to an insulating block, on the 13 x 10 x 9 tank.
FaceSystem ConductorAndInsulator(double contrast) {
  const Block conductor{{1, 1, 1}, {5, 7, 6}};
  const Block insulator{{8, 2, 2}, {10, 6, 5}};
  return BuildSystem(
      13, 10, 9, [=](int i, int j, int k) { return insulator.Contains(i, j, k); },
      [=](int i, int j, int k) {
        return conductor.Contains(i, j, k) ? contrast * kSigma : kSigma;
      });
}

Eigen::MatrixXd ConductorDipoles(const FaceSystem& s) {
  // Across the whole tank, from water into the conductor, and inside the conductor.
  return Dipoles(s, {{s.CellIndex(0, 0, 0), s.CellIndex(12, 9, 8)},
                     {s.CellIndex(3, 4, 3), s.CellIndex(11, 8, 7)},
                     {s.CellIndex(2, 2, 2), s.CellIndex(4, 6, 5)}});
}

TEST(MultigridSolver, StronglyVaryingConductivityMatchesDenseSolve) {
  // Contrast 1e4 (FieldOptions' default cap, conductivity_map.h): kappa(A) ~ 2e8, and the
  // rounding floor of ||b - A x|| / ||b|| is ~8e-11 (the dense Cholesky's own residual), so
  // kTolerance = 1e-10 is about the tightest meaningful request here.
  const FaceSystem s = ConductorAndInsulator(1e4);
  const Eigen::MatrixXd b = ConductorDipoles(s);
  MultigridSolver solver(Tight());
  SolveAndExpectMatchesDense(&solver, s, b);
  EXPECT_LT(solver.last_iterations(), 30);  // uniform water takes ~9: no loss of robustness

  // 2D: two conductor regions and an insulator.
  const FaceSystem sheet = BuildSystem(
      25, 19, 1, [](int i, int j, int) { return i >= 8 && i <= 10 && j >= 2 && j <= 6; },
      [](int i, int j, int) {
        const bool metal = (i >= 1 && i <= 5 && j >= 1 && j <= 7) || (i > 15 && j > 10);
        return metal ? 1e4 * kSigma : kSigma;
      });
  const Eigen::MatrixXd b2 =
      Dipoles(sheet, {{sheet.CellIndex(0, 0, 0), sheet.CellIndex(24, 18, 0)},
                      {sheet.CellIndex(3, 4, 0), sheet.CellIndex(20, 15, 0)}});
  MultigridSolver solver2(Tight());
  SolveAndExpectMatchesDense(&solver2, sheet, b2);
  EXPECT_LT(solver2.last_iterations(), 30);
}

TEST(MultigridSolver, ConductorAtAHigherAllowedContrastIsSolvedAtDefaultOptions) {
  // FieldOptions allows max_conductivity_contrast up to 1e8. At 1e6 the rounding floor of the
  // relative residual ||b - A x|| / ||b|| (~eps ||A|| ||x|| / ||b||) is ~7e-9, which the
  // dense Cholesky solve itself shows: no solver can reach 10 x kMultigridTolerance there. A
  // solve whose residual is at that floor is as accurate as a direct solve, so it must be
  // returned, not reported as not converged. Asserted: no exception, and the residual within
  // 10x of the dense solve's (or of the tolerance, whichever is larger).
  const FaceSystem s = ConductorAndInsulator(1e6);
  const Eigen::MatrixXd b = ConductorDipoles(s);
  const Dense d = DenseSolve(s, b);
  MultigridSolver solver;
  solver.Setup(s);
  Eigen::MatrixXd x;
  ASSERT_NO_THROW(solver.Solve(b, &x)) << "dense residual " << d.ref_residual;
  const double residual = MaxRelativeResidual(d.a, b, x);
  EXPECT_LE(residual, kResidualSlack * std::max(solver.tolerance(), d.ref_residual));
  EXPECT_LT(MaxRelativeColumnError(x, d.ref), 1.01 * d.kappa * (residual + d.ref_residual));
}

// ---- Transfer resistances against CHOLMOD at the default settings --------------------------

/// kMultigridTolerance's promise (multigrid_solver.h): every transfer resistance within 1e-6
/// of a direct solve. Asserted with a 10x margin on that; the tolerance study measured at most
/// 1.9e-8 (3D tank, warm) and this test's warm 2D sheet gave 1.6e-8 (before its faces lost 1 ulp).
constexpr double kTransferTolerance = 1e-7;

/// `count` dipoles 6 cells apart along x whose electrodes are active in both `s0` and `s1`.
CellPairs ClearDipoles(const FaceSystem& s0, const FaceSystem& s1, int count, int phase) {
  CellPairs out;
  for (int p = 0; out.size() < static_cast<size_t>(count); ++p) {
    const double u = std::fmod(0.618033988749895 * (p + 1 + 5 * phase), 1.0);
    const double v = std::fmod(0.754877666246693 * (p + 1 + 5 * phase), 1.0);
    const double w = std::fmod(0.569840290998053 * (p + 1 + 5 * phase), 1.0);
    const int i = static_cast<int>(u * (s0.nx - 7)), j = static_cast<int>(v * s0.ny);
    const int k = static_cast<int>(w * s0.nz);
    const int a = s0.CellIndex(i, j, k), b = s0.CellIndex(i + 6, j, k);
    if (s0.active[a] && s1.active[a] && s0.active[b] && s1.active[b]) out.push_back({a, b});
  }
  return out;
}

/// Cold solve, then the block moves one cell and a warm solve follows (Update with the
/// changed cells as the hint); both compared with CHOLMOD on every emitter x receiver pair at
/// the default options. Electrodes are 6 cells apart along x, clear of both block positions.
void ExpectTransferMatchesCholmod(int nx, int ny, int nz, const Block& before, const Block& after) {
  const FaceSystem s0 = UniformWithBlock(nx, ny, nz, before);
  const FaceSystem s1 = UniformWithBlock(nx, ny, nz, after);
  MultigridSolver solver;  // default options: the automatic tolerance
  testing::ExpectColdAndWarmTransferMatchCholmod(&solver, s0, s1, ChangedCells(s0, s1),
                                                 ClearDipoles(s0, s1, 4, 0),
                                                 ClearDipoles(s0, s1, 12, 1), kTransferTolerance);
}

TEST(MultigridSolver, TransferResistancesMatchCholmodIn3DColdAndWarm) {
  ExpectTransferMatchesCholmod(21, 20, 19, Block{{7, 6, 6}, {12, 12, 11}},
                               Block{{8, 6, 6}, {13, 12, 11}});
}

TEST(MultigridSolver, TransferResistancesMatchCholmodIn2DColdAndWarm) {
  ExpectTransferMatchesCholmod(65, 47, 1, Block{{25, 16, 0}, {38, 30, 0}},
                               Block{{26, 16, 0}, {39, 30, 0}});
}

}  // namespace
}  // namespace shoal::field
