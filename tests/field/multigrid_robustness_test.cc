// MultigridSolver on rough material: random grids with boxes of insulator, strong conductor
// and weak material, against CHOLMOD. The aggregation hierarchy must stay a positive
// definite preconditioner however the boxes cut the 2 x 2 x 2 aggregates.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <array>
#include <random>
#include <vector>

#include "common/error.h"
#include "field/cholmod_solver.h"
#include "field/multigrid_solver.h"

namespace shoal::field {
namespace {

/// A grid of nx x ny x nz cells with per-cell conductivities `sigma` (0 = insulator, dropped)
/// and harmonic face conductances, grounded at its first active cell.
FaceSystem FromCellConductivities(int nx, int ny, int nz, const std::vector<double>& sigma) {
  FaceSystem s;
  s.nx = nx;
  s.ny = ny;
  s.nz = nz;
  const int n = s.num_cells();
  s.active.assign(n, 1);
  for (int c = 0; c < n; ++c) s.active[c] = sigma[c] > 0;
  auto face = [&](int a, int b) {
    return sigma[a] > 0 && sigma[b] > 0 ? 2 * sigma[a] * sigma[b] / (sigma[a] + sigma[b]) : 0.0;
  };
  s.gx.assign(size_t(nx + 1) * ny * nz, 0.0);
  s.gy.assign(size_t(nx) * (ny + 1) * nz, 0.0);
  s.gz.assign(nz > 1 ? size_t(nx) * ny * (nz + 1) : 0, 0.0);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const int c = s.CellIndex(i, j, k);
        if (i > 0) s.gx[s.XFace(i, j, k)] = face(c, c - 1);
        if (j > 0) s.gy[s.YFace(i, j, k)] = face(c, c - nx);
        if (k > 0) s.gz[s.ZFace(i, j, k)] = face(c, c - nx * ny);
      }
  int ground = 0;
  while (!s.active[ground]) ++ground;
  s.ground_cell = ground;
  s.ground_conductance = 1.0;
  return s;
}

TEST(MultigridSolverRobustness, RandomHighContrastGridsMatchCholmod) {
  // Water 1 S; boxes of insulator, conductor at 1e4 and weak material at 1e-3 (seven decades
  // of contrast). Potentials are compared in the relative 2-norm; kappa(A) reaches ~1e9 here,
  // so the 1e-10 residual tolerance allows up to ~1e-1 in theory; the measured worst is 4e-9
  // (docs/multigrid.md). kTolerance keeps a 25x margin on that.
  constexpr double kTolerance = 1e-7;
  constexpr int kTrials = 24;
  std::mt19937 rng(7);
  int solved = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    std::uniform_int_distribution<int> size(5, 25);
    const int nx = size(rng), ny = size(rng), nz = trial % 4 == 0 ? 1 : size(rng);
    const int dims[3] = {nx, ny, nz};
    std::vector<double> sigma(size_t(nx) * ny * nz, 1.0);
    for (int b = 0; b < 4; ++b) {
      int lo[3], hi[3];
      for (int d = 0; d < 3; ++d) {
        std::uniform_int_distribution<int> u(0, dims[d] - 1);
        lo[d] = u(rng);
        hi[d] = std::min(dims[d] - 1, lo[d] + u(rng) / 2);
      }
      const double value = std::array<double, 3>{0.0, 1e4, 1e-3}[b % 3];
      for (int k = lo[2]; k <= hi[2]; ++k)
        for (int j = lo[1]; j <= hi[1]; ++j)
          for (int i = lo[0]; i <= hi[0]; ++i) sigma[i + nx * (j + size_t(ny) * k)] = value;
    }
    const FaceSystem s = FromCellConductivities(nx, ny, nz, sigma);
    const int n = s.num_cells();
    Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n, 5);
    std::uniform_int_distribution<int> cell(0, n - 1);
    for (int e = 0; e < 5; ++e) {
      int plus, minus;
      do plus = cell(rng); while (!s.active[plus]);
      do minus = cell(rng); while (!s.active[minus]);
      b(plus, e) += 1;
      b(minus, e) -= 1;
    }
    CholmodSolver cholmod;
    Eigen::MatrixXd reference;
    try {
      cholmod.Setup(s);
    } catch (const NumericalError&) {
      // A box sealed off some water: singular. The multigrid solver must say so too.
      MultigridSolver multigrid;
      EXPECT_THROW(multigrid.Setup(s), NumericalError) << "trial " << trial;
      continue;
    }
    cholmod.Solve(b, &reference);
    MultigridSolver multigrid;
    multigrid.Setup(s);
    Eigen::MatrixXd x;
    multigrid.Solve(b, &x);
    EXPECT_LT((x - reference).norm() / reference.norm(), kTolerance)
        << "trial " << trial << ": " << nx << "x" << ny << "x" << nz;
    ++solved;
  }
  EXPECT_GE(solved, kTrials - 4);  // only a few random layouts are singular
}

TEST(MultigridSolverRobustness, BlockedGridWherePfmgNonGalerkinBreaksDownConverges) {
  // 16^3 with an insulating 6^3 block: hypre's PFMG with non-Galerkin coarse operators stops
  // after one iteration here (PfmgSolver.PreconditionerBreakdownIsReportedNotReturned).
  // Galerkin aggregation keeps every coarse operator positive definite.
  std::vector<double> sigma(16 * 16 * 16, 0.05 * 0.01);
  for (int k = 4; k <= 9; ++k)
    for (int j = 4; j <= 9; ++j)
      for (int i = 4; i <= 9; ++i) sigma[i + 16 * (j + 16 * k)] = 0.0;
  const FaceSystem s = FromCellConductivities(16, 16, 16, sigma);
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(s.num_cells(), 1);
  b(0, 0) = 1;
  b(s.num_cells() - 2, 0) = -1;
  CholmodSolver cholmod;
  cholmod.Setup(s);
  Eigen::MatrixXd reference, x;
  cholmod.Solve(b, &reference);
  MultigridSolver multigrid;
  multigrid.Setup(s);
  multigrid.Solve(b, &x);
  EXPECT_LT(multigrid.last_iterations(), 20);
  EXPECT_LT((x - reference).norm() / reference.norm(), 1e-8);
}

}  // namespace
}  // namespace shoal::field
