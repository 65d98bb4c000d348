// Reciprocity (R_ij = R_ji), ground independence and thread-count determinism of the
// transfer matrix, with obstacles of every kind in the tank.

#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Geometry>
#include <cstdio>

#include "field/field_solver.h"
#include "field/solver_strategy.h"
#include "tests/field/internal/field_test_util.h"

namespace shoal::field {
namespace {

using testing::Pair;

std::vector<Shape> Obstacles() {
  std::vector<Shape> s;
  s.push_back(testing::Sphere("rock", {0.12, 0.07, 0.05}, 0.025, 0.0));
  s.push_back(testing::Box(
      "hull", {0.2, 0.1, 0.06}, {0.03, 0.015, 0.02}, 50.0,
      Eigen::AngleAxisd(0.6, Eigen::Vector3d(0.2, 0.5, 1).normalized()).toRotationMatrix()));
  Shape capsule = testing::Sphere("auv", {0.08, 0.12, 0.07}, 0.012, 0.01);
  capsule.kind = ShapeKind::kCapsule;
  capsule.half_length = 0.03;
  capsule.R_WB = Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitY()).toRotationMatrix();
  s.push_back(capsule);
  return s;
}

std::vector<ElectrodePair> Dipoles() {
  return {Pair("A", {0.031, 0.043, 0.052}, {0.061, 0.047, 0.048}),
          Pair("B", {0.253, 0.083, 0.071}, {0.262, 0.131, 0.064}),
          Pair("C", {0.152, 0.142, 0.021}, {0.181, 0.146, 0.033}),
          Pair("D", {0.104, 0.021, 0.099}, {0.143, 0.031, 0.094})};
}

FieldSpec Spec(TransferMethod method = TransferMethod::kGrid) {
  FieldSpec spec = testing::TankSpec({0.3, 0.16, 0.12}, 0.01, 0.05);
  spec.method = method;
  return spec;
}

// Plain scheme: the discrete operator is symmetric and sources and readings share weights:
// R = R^T to rounding of a direct solve (cond ~ 1e6 here).
constexpr double kReciprocityTol = 1e-10;
// Singularity subtraction: the exact part is symmetric, the scattered part is read with the
// receivers' stencils from sources built from the emitters' exact currents, so R - R^T is the
// grid's error in the scattered field: with these bodies of 1.2-2.5 cm at h = 1 cm, measured
// 1.4e-5 (3D) and 1.7e-4 (2D) of the largest |R|, and up to 0.6% / 0.7% of the smaller pair
// entries (printed). Bound: 3x the measured 2D value.
constexpr double kSplitReciprocityTol = 5e-4;

// Largest |R_ij - R_ji| over |R_ij| + |R_ji| of the off-diagonal entries, and over max |R|.
std::pair<double, double> Asymmetry(const Eigen::MatrixXd& r) {
  double pairwise = 0;
  for (int i = 0; i < r.rows(); ++i)
    for (int j = 0; j < i; ++j) {
      pairwise = std::max(pairwise, std::abs(r(i, j) - r(j, i)) / (std::abs(r(i, j)) + std::abs(r(j, i))));
    }
  return {pairwise, (r - r.transpose()).cwiseAbs().maxCoeff() / r.cwiseAbs().maxCoeff()};
}

TEST(Reciprocity, TransferMatrixIsSymmetricWithObstacles) {
  FieldSolver solver(Spec(TransferMethod::kGrid));
  solver.Update(Obstacles());
  const TransferResult t = solver.SolveTransfer(Dipoles(), Dipoles());
  EXPECT_LT(Asymmetry(t.R).second, kReciprocityTol);
  // The diagonal is the grid self-resistance of each pair.
  for (int i = 0; i < t.R.rows(); ++i) EXPECT_DOUBLE_EQ(t.R(i, i), t.self_R_grid[i]);
}

TEST(Reciprocity, HoldsIn2D) {
  FieldSpec spec = testing::TankSpec({0.3, 0.16, 0.12}, 0.01, 0.5, true);
  spec.method = TransferMethod::kGrid;
  FieldSolver solver(spec);
  solver.Update(Obstacles());
  const TransferResult t = solver.SolveTransfer(Dipoles(), Dipoles());
  EXPECT_LT(Asymmetry(t.R).second, kReciprocityTol);
}

TEST(Reciprocity, HoldsToTheScatteredFieldsErrorWithSingularitySubtraction) {
  for (bool two_d : {false, true}) {
    FieldSpec spec = testing::TankSpec({0.3, 0.16, 0.12}, 0.01, two_d ? 0.5 : 0.05, two_d);
    spec.method = TransferMethod::kSplit;
    FieldSolver solver(spec);
    solver.Update(Obstacles());
    const TransferResult t = solver.SolveTransfer(Dipoles(), Dipoles());
    const auto [pairwise, of_max] = Asymmetry(t.R);
    std::printf("%s: |R - R^T| <= %.2e of max |R|, pairwise <= %.2e\n", two_d ? "2D" : "3D",
                of_max, pairwise);
    EXPECT_LT(of_max, kSplitReciprocityTol) << (two_d ? "2D" : "3D");
    // The diagonal (each pair read at its own electrodes) is the self-resistance without the
    // contact resistances (0 here).
    for (int i = 0; i < t.R.rows(); ++i) EXPECT_NEAR(t.R(i, i) / t.self_R[i], 1.0, 1e-14);
  }
}

TEST(Ground, VoltageDifferencesDoNotDependOnTheGroundCell) {
  FieldSpec a = Spec(), b = Spec();
  a.raster.ground_point_W = Eigen::Vector3d(0.005, 0.005, 0.005);
  b.raster.ground_point_W = Eigen::Vector3d(0.27, 0.15, 0.11);
  FieldSolver sa(a), sb(b);
  sa.Update(Obstacles());
  sb.Update(Obstacles());
  EXPECT_NE(sa.map().system.ground_cell, sb.map().system.ground_cell);
  const TransferResult ta = sa.SolveTransfer(Dipoles(), Dipoles());
  const TransferResult tb = sb.SolveTransfer(Dipoles(), Dipoles());
  // Net-zero drives: the ground carries no current, so only rounding differs.
  constexpr double kGroundTol = 1e-10;
  EXPECT_LT((ta.R - tb.R).cwiseAbs().maxCoeff() / ta.R.cwiseAbs().maxCoeff(), kGroundTol);
}

TEST(Ground, GroundPointInsideAnInsulatorIsAnInputError) {
  FieldSpec a = Spec();
  a.raster.ground_point_W = Eigen::Vector3d(0.12, 0.07, 0.05);  // centre of "rock"
  FieldSolver s(a);
  EXPECT_THROW(s.Update(Obstacles()), InputError);
}

TEST(Determinism, TransferMatrixIsBitwiseIdenticalForOneAndTwoThreads) {
  Eigen::MatrixXd r[2];
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    FieldSolver solver(Spec());
    solver.Update(Obstacles());
    r[threads - 1] = solver.SolveTransfer(Dipoles(), Dipoles()).R;
  }
  omp_set_num_threads(2);
  EXPECT_TRUE(r[0] == r[1]);
}

TEST(Determinism, SplitTransferMatrixIsBitwiseIdenticalForOneAndTwoThreads) {
  Eigen::MatrixXd r[2];
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    FieldSolver solver(Spec(TransferMethod::kSplit));
    solver.Update(Obstacles());
    r[threads - 1] = solver.SolveTransfer(Dipoles(), Dipoles()).R;
  }
  omp_set_num_threads(2);
  EXPECT_TRUE(r[0] == r[1]);
}

TEST(SplitSolvers, CholmodAndTheIterativeSolversAgree) {
  // The scattered part through each LinearSolver at its default tolerance (1e-10): R within
  // the 1e-6 relative of CHOLMOD's (multigrid measured ~1e-9, PFMG ~1e-8).
  constexpr double kAgreement = 1e-6;
  FieldSolver direct(Spec(TransferMethod::kSplit));
  direct.Update(Obstacles());
  const Eigen::MatrixXd ref = direct.SolveTransfer(Dipoles(), Dipoles()).R;
  for (SolverKind kind : {SolverKind::kMultigrid, SolverKind::kPfmg}) {
    FieldSpec spec = Spec(TransferMethod::kSplit);
    SolverStrategyOptions o;
    o.kind = kind;
    spec.solver_factory = MakeSolverFactory(o);
    FieldSolver solver(spec);
    solver.Update(Obstacles());
    const Eigen::MatrixXd r = solver.SolveTransfer(Dipoles(), Dipoles()).R;
    for (int i = 0; i < r.rows(); ++i)
      for (int j = 0; j < r.cols(); ++j) {
        EXPECT_NEAR(r(i, j) / ref(i, j), 1.0, kAgreement) << static_cast<int>(kind) << " " << i << j;
      }
  }
}

}  // namespace
}  // namespace shoal::field
