// The CHOLMOD singularity check must tell a weak cell (tiny conductances on every face, a
// cell almost covered by an insulator) from a singular matrix. Reference: a chain of cells in
// series, whose potentials are the sums of the link resistances (closed form).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>

#include "common/error.h"
#include "field/cholmod_solver.h"

namespace shoal::field {
namespace {

using ::testing::HasSubstr;

// A 1D chain of n cells (n x 1 x 1): links g (link 0-1 is `weak`), ground at the last cell.
FaceSystem Chain(int n, double g, double weak, double g0) {
  FaceSystem s;
  s.nx = n;
  s.ny = 1;
  s.nz = 1;
  s.gx.assign(n + 1, 0.0);
  s.gy.assign(2 * n, 0.0);
  for (int i = 1; i < n; ++i) s.gx[s.XFace(i, 0, 0)] = g;
  s.gx[s.XFace(1, 0, 0)] = weak;
  s.active.assign(n, 1);
  s.ground_cell = n - 1;
  s.ground_conductance = g0;
  return s;
}

TEST(CholmodWeakCell, AWeakCellAtContrast1e15SolvesToTheSeriesPotentials) {
  constexpr int kN = 6;
  constexpr double kG = 1.0, kWeak = 1e-15, kG0 = 1.0;
  for (CholmodUpdatePolicy policy : {CholmodUpdatePolicy::kAuto, CholmodUpdatePolicy::kRefactor}) {
    CholmodOptions options;
    options.update_policy = policy;
    CholmodSolver solver(options);
    solver.Setup(Chain(kN, kG, kWeak, kG0));
    // 1 A into the weak end cell, out through the ground tie.
    Eigen::MatrixXd b = Eigen::MatrixXd::Zero(kN, 1), x;
    b(0, 0) = 1.0;
    solver.Solve(b, &x);
    // phi_i = 1/g0 + (n - 2 - i)/g for i >= 1, phi_0 = phi_1 + 1/weak.
    constexpr double kTol = 1e-12;  // a direct solve of a well-scaled tree: rounding only
    for (int i = 1; i < kN; ++i) {
      EXPECT_NEAR(x(i, 0), 1 / kG0 + (kN - 1 - i) / kG, kTol) << i;
    }
    const double phi0 = 1 / kG0 + (kN - 2) / kG + 1 / kWeak;
    EXPECT_NEAR(x(0, 0) / phi0, 1.0, kTol);
  }
}

TEST(CholmodWeakCell, ACellCutOffByAZeroLinkIsStillSingular) {
  // The same chain with the weak link at exactly 0: cell 0 floats (its row is all zero but
  // it is marked active), which must be reported, not solved.
  CholmodSolver solver;
  try {
    solver.Setup(Chain(6, 1.0, 0.0, 1.0));
    FAIL() << "expected a NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_THAT(e.what(), HasSubstr("CHOLMOD")) << e.what();
  }
}

}  // namespace
}  // namespace shoal::field
