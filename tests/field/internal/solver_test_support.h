#pragma once
/// Helpers the iterative-solver tests (pfmg_solver_test.cc, multigrid_solver_test.cc) share:
/// hand-assembled FaceSystems of cubic cells with insulating blocks, unit dipole sources, the
/// error measures against a dense or CHOLMOD reference, and the transfer-resistance check of a
/// cold solve and a warm solve after a one-cell move.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <utility>
#include <vector>

#include "field/cholmod_solver.h"
#include "field/face_system.h"
#include "field/linear_solver.h"

namespace shoal::field::testing {

inline constexpr double kSigma = 0.05;  // [S/m] fresh water
inline constexpr double kH = 0.01;      // [m] cubic cells

/// Box of cells [lo, hi] (inclusive): an insulator, or a region of other conductivity.
struct Block {
  int lo[3];
  int hi[3];
  bool Contains(int i, int j, int k) const {
    return i >= lo[0] && i <= hi[0] && j >= lo[1] && j <= hi[1] && k >= lo[2] && k <= hi[2];
  }
};

/// A FaceSystem on an nx x ny x nz grid of cubic cells of size kH. `inactive(i, j, k)` marks
/// cells inside insulators; `sigma(i, j, k)` [S/m] is the cell conductivity. An open face gets
/// the harmonic mean of its two half-cell conductances, g = 2 s1 s2 / (s1 + s2) * h; faces
/// touching an inactive cell and wall faces are 0. Ground: the last cell, g0 = kSigma kH.
inline FaceSystem BuildSystem(int nx,
                              int ny,
                              int nz,
                              const std::function<bool(int, int, int)>& inactive,
                              const std::function<double(int, int, int)>& sigma) {
  FaceSystem s;
  s.nx = nx;
  s.ny = ny;
  s.nz = nz;
  s.active.assign(s.num_cells(), 1);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        if (inactive(i, j, k)) s.active[s.CellIndex(i, j, k)] = 0;
  auto face = [&](int i0, int j0, int k0, int i1, int j1, int k1) {
    if (inactive(i0, j0, k0) || inactive(i1, j1, k1)) return 0.0;
    const double s0 = sigma(i0, j0, k0), s1 = sigma(i1, j1, k1);
    // Equal conductivities: exactly s h. The harmonic-mean formula rounds that 1 ulp up for
    // 0.05 S/m, and hypre's non-Galerkin PFMG breaks down on the exact uniform operator only
    // (PfmgSolver.PreconditionerBreakdownIsReportedNotReturned needs it).
    if (s0 == s1) return s0 * kH;
    return 2 * s0 * s1 / (s0 + s1) * kH;
  };
  s.gx.assign((nx + 1) * ny * nz, 0.0);
  s.gy.assign(nx * (ny + 1) * nz, 0.0);
  s.gz.assign(nz > 1 ? nx * ny * (nz + 1) : 0, 0.0);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        if (i > 0) s.gx[s.XFace(i, j, k)] = face(i - 1, j, k, i, j, k);
        if (j > 0) s.gy[s.YFace(i, j, k)] = face(i, j - 1, k, i, j, k);
        if (k > 0) s.gz[s.ZFace(i, j, k)] = face(i, j, k - 1, i, j, k);
      }
  s.ground_cell = s.CellIndex(nx - 1, ny - 1, nz - 1);
  s.ground_conductance = kSigma * kH;
  return s;
}

/// Uniform water (kSigma) with an insulating block: every open face has g = sigma h^2 / h =
/// sigma h.
inline FaceSystem UniformWithBlock(int nx, int ny, int nz, const Block& block) {
  return BuildSystem(
      nx, ny, nz, [&](int i, int j, int k) { return block.Contains(i, j, k); },
      [](int, int, int) { return kSigma; });
}

/// (plus, minus) cell pairs: unit current dipoles, or the electrodes of a potential reading.
using CellPairs = std::vector<std::pair<int, int>>;

/// Unit current dipoles: +1 A into one cell, -1 A out of another, one per column.
inline Eigen::MatrixXd Dipoles(const FaceSystem& s, const CellPairs& pairs) {
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(s.num_cells(), pairs.size());
  for (size_t p = 0; p < pairs.size(); ++p) {
    b(pairs[p].first, p) = 1.0;
    b(pairs[p].second, p) = -1.0;
  }
  return b;
}

/// kappa_2(A) from the dense operator's eigenvalues, for the a-posteriori bound
/// ||x - x*||_2 / ||x*||_2 <= kappa_2(A) ||r||_2 / ||b||_2.
inline double Condition(const Eigen::MatrixXd& a) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(a, Eigen::EigenvaluesOnly);
  return eig.eigenvalues().maxCoeff() / eig.eigenvalues().minCoeff();
}

/// max over columns of ||x - ref|| / ||ref|| (columns with ref = 0: ||x||, the absolute error).
inline double MaxRelativeColumnError(const Eigen::MatrixXd& x, const Eigen::MatrixXd& ref) {
  double worst = 0;
  for (Eigen::Index c = 0; c < x.cols(); ++c) {
    const double ref_norm = ref.col(c).norm();
    const double e = (x.col(c) - ref.col(c)).norm();
    worst = std::max(worst, ref_norm > 0 ? e / ref_norm : e);
  }
  return worst;
}

/// R(r, e) = phi_e(plus_r) - phi_e(minus_r) [ohm] for unit-current emitters e, receivers r.
inline Eigen::MatrixXd Transfer(const Eigen::MatrixXd& phi, const CellPairs& rx) {
  Eigen::MatrixXd r(rx.size(), phi.cols());
  for (size_t q = 0; q < rx.size(); ++q) r.row(q) = phi.row(rx[q].first) - phi.row(rx[q].second);
  return r;
}

/// max over entries of |r - ref| / |ref|.
inline double MaxRelativeEntryError(const Eigen::MatrixXd& r, const Eigen::MatrixXd& ref) {
  double worst = 0;
  for (Eigen::Index i = 0; i < r.size(); ++i)
    worst = std::max(worst, std::abs(r(i) - ref(i)) / std::abs(ref(i)));
  return worst;
}

/// The direct reference: CHOLMOD's potentials for the right-hand sides b.
inline Eigen::MatrixXd CholmodPotentials(const FaceSystem& s, const Eigen::MatrixXd& b) {
  CholmodSolver direct;
  direct.Setup(s);
  Eigen::MatrixXd phi;
  direct.Solve(b, &phi);
  return phi;
}

/// `solver` (not yet set up) solves the `emitters` on `before` cold, is updated to `after`
/// (with `changed` as the hint) and solves them again warm-started from the field before the
/// move; every emitter x receiver transfer resistance of both solves must be within
/// `tolerance` (relative) of CHOLMOD's, and the warm field exactly 0 V in inactive cells. The
/// electrodes must be active in both systems.
inline void ExpectColdAndWarmTransferMatchCholmod(LinearSolver* solver,
                                                  const FaceSystem& before,
                                                  const FaceSystem& after,
                                                  const std::vector<int>& changed,
                                                  const CellPairs& emitters,
                                                  const CellPairs& receivers,
                                                  double tolerance) {
  const Eigen::MatrixXd b = Dipoles(before, emitters);
  solver->Setup(before);
  Eigen::MatrixXd x;
  solver->Solve(b, &x);
  EXPECT_LT(MaxRelativeEntryError(Transfer(x, receivers),
                                  Transfer(CholmodPotentials(before, b), receivers)),
            tolerance)
      << "cold";
  solver->Update(after, changed);
  solver->Solve(b, &x);  // warm start from the field before the move
  EXPECT_LT(MaxRelativeEntryError(Transfer(x, receivers),
                                  Transfer(CholmodPotentials(after, b), receivers)),
            tolerance)
      << "warm";
  for (int c = 0; c < after.num_cells(); ++c) {
    if (!after.active[c]) {
      ASSERT_EQ(x.row(c).cwiseAbs().maxCoeff(), 0.0) << "inactive cell " << c;
    }
  }
}

}  // namespace shoal::field::testing
