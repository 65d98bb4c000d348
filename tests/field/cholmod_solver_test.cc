#include "field/cholmod_solver.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <vector>

#include "common/error.h"
#include "common/random.h"
#include "tests/field/internal/dense_operator.h"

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

using testing::DenseOperator;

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

// ---- SolveBilinear: sparse forward solves against a dense inverse -------------------------

// Random sparse vectors of a few terms each, some on inactive cells (which must be ignored),
// the odd one with a repeated cell (weights add) or with a nonzero sum.
std::vector<SparseCells> RandomVectors(const FaceSystem& s, int count, uint64_t seed) {
  Rng rng(seed);
  std::vector<SparseCells> vs(count);
  const int n = s.num_cells();
  for (int k = 0; k < count; ++k) {
    const int terms = 2 + k % 4;
    for (int t = 0; t < terms; ++t) {
      const int c = std::min(n - 1, static_cast<int>(rng.Uniform() * n));
      vs[k].emplace_back(c, rng.Normal());
    }
    if (k % 3 == 0) vs[k].push_back(vs[k].front());  // a repeated cell
  }
  return vs;
}

// Dense matrix of the vectors (num_cells x count), inactive rows zeroed (Solve's convention).
Eigen::MatrixXd DenseVectors(const FaceSystem& s, const std::vector<SparseCells>& vs) {
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(s.num_cells(), static_cast<int>(vs.size()));
  for (size_t k = 0; k < vs.size(); ++k)
    for (auto [c, v] : vs[k]) w(c, static_cast<int>(k)) += v;
  for (int c = 0; c < s.num_cells(); ++c)
    if (!s.active[c]) w.row(c).setZero();
  return w;
}

// readings' A^{-1} sources from an independent dense LDL' of the same assembled operator.
Eigen::MatrixXd DenseBilinear(const FaceSystem& s,
                              const std::vector<SparseCells>& sources,
                              const std::vector<SparseCells>& readings) {
  const Eigen::MatrixXd ws = DenseVectors(s, sources), wr = DenseVectors(s, readings);
  return wr.transpose() * DenseOperator(s).ldlt().solve(ws);
}

// Both sides are direct factorisations of systems with cond <~ 1e4: the readings agree to
// rounding, measured against the largest reading.
constexpr double kBilinearTol = 1e-12;

double MaxRelative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& ref) {
  return (a - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff();
}

void ExpectBilinearLikeDense(CholmodSolver& solver, const FaceSystem& s, uint64_t seed) {
  const std::vector<SparseCells> sources = RandomVectors(s, 4, seed);
  std::vector<SparseCells> readings = RandomVectors(s, 5, seed + 100);
  readings.push_back(sources[1]);  // a reading equal to a source shares its forward solve
  const Eigen::MatrixXd out = solver.SolveBilinear(s.num_cells(), sources, readings, nullptr);
  ASSERT_EQ(out.rows(), 6);
  ASSERT_EQ(out.cols(), 4);
  EXPECT_LT(MaxRelative(out, DenseBilinear(s, sources, readings)), kBilinearTol);
}

TEST(CholmodSolverBilinear, Supernodal3DMatchesADenseInverse) {
  const FaceSystem s = RandomSystem(6, 5, 4, 21, 0.15);
  CholmodSolver solver;
  solver.Setup(s);
  ExpectBilinearLikeDense(solver, s, 22);
  // The same on a bigger grid, where supernodes have off-diagonal blocks of many rows.
  const FaceSystem big = RandomSystem(11, 9, 8, 23, 0.1);
  CholmodSolver big_solver;
  big_solver.Setup(big);
  ExpectBilinearLikeDense(big_solver, big, 24);
}

TEST(CholmodSolverBilinear, Supernodal2DAfterARefactorMatchesADenseInverse) {
  CholmodOptions options;
  options.update_policy = CholmodUpdatePolicy::kRefactor;
  CholmodSolver solver(options);
  solver.Setup(RandomSystem(14, 11, 1, 25, 0.1));
  const FaceSystem s2 = RandomSystem(14, 11, 1, 26, 0.1);
  solver.Update(s2, {});
  EXPECT_EQ(solver.updown_count(), 0);
  ExpectBilinearLikeDense(solver, s2, 27);
}

TEST(CholmodSolverBilinear, Simplicial2DMatchesADenseInverseAfterSetupAndManyUpdowns) {
  FaceSystem s = RandomSystem(16, 13, 1, 28, 0.08);
  CholmodSolver solver;
  solver.Setup(s);
  ExpectBilinearLikeDense(solver, s, 29);
  // Twelve small changes: a face up, a face down, a cell switching off (faces closed) or
  // back on, each an up/downdate of the simplicial LDL' factor.
  const FaceSystem original = s;
  Rng rng(30);
  for (int step = 0; step < 12; ++step) {
    const int i = 1 + static_cast<int>(rng.Uniform() * 13);
    const int j = 1 + static_cast<int>(rng.Uniform() * 10);
    if (s.active[s.CellIndex(i, j, 0)] && s.active[s.CellIndex(i - 1, j, 0)]) {
      s.gx[s.XFace(i, j, 0)] *= 0.3 + 3 * rng.Uniform();
    }
    const int c = s.CellIndex(i + 1, j + 1, 0);
    if (step % 3 == 2 && c != s.ground_cell) {
      if (s.active[c]) {
        s.active[c] = 0;
        s.gx[s.XFace(i + 1, j + 1, 0)] = s.gx[s.XFace(i + 2, j + 1, 0)] = 0;
        s.gy[s.YFace(i + 1, j + 1, 0)] = s.gy[s.YFace(i + 1, j + 2, 0)] = 0;
      } else if (original.active[c]) {  // reopen it with its original faces
        s.active[c] = 1;
        for (int f : {s.XFace(i + 1, j + 1, 0), s.XFace(i + 2, j + 1, 0)}) s.gx[f] = original.gx[f];
        for (int f : {s.YFace(i + 1, j + 1, 0), s.YFace(i + 1, j + 2, 0)}) s.gy[f] = original.gy[f];
        // A reopened face towards a closed neighbour stays closed.
        const int nb[4] = {c - 1, c + 1, c - s.nx, c + s.nx};
        const int faces[4] = {s.XFace(i + 1, j + 1, 0), s.XFace(i + 2, j + 1, 0),
                              s.YFace(i + 1, j + 1, 0), s.YFace(i + 1, j + 2, 0)};
        for (int e = 0; e < 4; ++e) {
          if (!s.active[nb[e]]) (e < 2 ? s.gx : s.gy)[faces[e]] = 0;
        }
      }
    }
    solver.Update(s, {});
    ExpectBilinearLikeDense(solver, s, 31 + step);
  }
  EXPECT_GE(solver.updown_count(), 10);
}

// `s` with the 3 x 3 block of cells at (i0, j0) dropped (an insulator): faces closed.
FaceSystem WithHole(FaceSystem s, int i0, int j0) {
  for (int j = j0; j < j0 + 3; ++j)
    for (int i = i0; i < i0 + 3; ++i) {
      s.active[s.CellIndex(i, j, 0)] = 0;
      s.gx[s.XFace(i, j, 0)] = s.gx[s.XFace(i + 1, j, 0)] = 0;
      s.gy[s.YFace(i, j, 0)] = s.gy[s.YFace(i, j + 1, 0)] = 0;
    }
  return s;
}

TEST(CholmodSolverBilinear, ReadingsStayAccurateThroughAFullCycleOfUpdowns) {
  // A block moving back and forth by one cell, max_consecutive_updowns times in a row: the
  // most rounding drift an up/downdated factor can carry before its refactorisation.
  const FaceSystem base = RandomSystem(40, 36, 1, 80, 0.0);
  const FaceSystem at[2] = {WithHole(base, 17, 15), WithHole(base, 18, 15)};
  CholmodOptions options;
  options.bilinear_check_interval = 1000;  // no full-solve check: measure the raw drift
  CholmodSolver solver(options);
  solver.Setup(at[0]);
  for (int step = 1; step <= options.max_consecutive_updowns; ++step) {
    solver.Update(at[step % 2], {});
  }
  ASSERT_EQ(solver.updown_count(), options.max_consecutive_updowns);
  const FaceSystem& s = at[options.max_consecutive_updowns % 2];
  ExpectBilinearLikeDense(solver, s, 81);
  ExpectSolvesLikeDense(solver, s, 82);
  EXPECT_EQ(solver.updown_count(), options.max_consecutive_updowns);  // no drift refactor
  EXPECT_LT(solver.stats().final_relative_residual, 1e-12);
}

TEST(CholmodSolverBilinear, ReadingsAreBitwiseReciprocal) {
  const FaceSystem s = RandomSystem(15, 12, 1, 50, 0.05);
  CholmodSolver solver;
  solver.Setup(s);
  const std::vector<SparseCells> v = RandomVectors(s, 5, 51);
  const Eigen::MatrixXd out = solver.SolveBilinear(s.num_cells(), v, v, nullptr);
  EXPECT_TRUE(out == out.transpose());
  EXPECT_EQ(solver.stats().sparse_solves, 5);  // identical readings reuse the sources' solves
}

TEST(CholmodSolverBilinear, ChecksAnUpdowndatedFactorByAFullSolveEveryInterval) {
  CholmodOptions options;
  options.bilinear_check_interval = 2;
  FaceSystem s = RandomSystem(12, 10, 1, 60, 0.0);
  CholmodSolver solver(options);
  solver.Setup(s);
  const std::vector<SparseCells> v = RandomVectors(s, 2, 61);
  std::vector<int> full_solves;
  for (int step = 0; step < 4; ++step) {
    s.gx[s.XFace(3 + step, 4, 0)] *= 2.0;
    solver.Update(s, {});
    solver.SolveBilinear(s.num_cells(), v, v, nullptr);
    full_solves.push_back(solver.stats().solves);
  }
  EXPECT_EQ(solver.updown_count(), 4);
  EXPECT_EQ(full_solves, (std::vector<int>{0, 1, 1, 2}));  // after up/downdates 2 and 4
  EXPECT_LE(solver.stats().final_relative_residual, options.updown_residual_limit);
}

TEST(CholmodSolverBilinear, ACellOutsideTheGridIsAnInputError) {
  const FaceSystem s = RandomSystem(5, 4, 1, 70, 0.0);
  CholmodSolver solver;
  solver.Setup(s);
  const std::vector<SparseCells> bad = {{{s.num_cells(), 1.0}}};
  try {
    solver.SolveBilinear(s.num_cells(), bad, bad, nullptr);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cell index 20, outside the grid of 20 cells"));
  }
}

TEST(CholmodOptions, RejectsAZeroBilinearCheckInterval) {
  CholmodOptions o;
  o.bilinear_check_interval = 0;
  EXPECT_THROW(o.Validate(), InputError);
}

TEST(CholmodOptions, RejectsNegativeRank) {
  CholmodOptions o;
  o.max_updown_rank = -1;
  EXPECT_THROW(o.Validate(), InputError);
}

}  // namespace
}  // namespace shoal::field
