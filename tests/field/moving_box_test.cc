// A moving insulating box in 2D (regression: a box corner or edge passing a face sample line
// leaves a cell almost covered, with a face open by a sliver ~ (1 + d / delta)^2 / 2; that
// cell's near-empty row used to stop the run with "a pivot ... (near) zero").
//
// Smoothness measure as in smooth_motion_test.cc: with V_k the transfer resistance at step k,
// the ratio max|D2| / mean|D1| (a jump where a cell flips gives |D2| of several mean|D1|).
// A box cogs more than the sphere there: its flat faces sit at one sub-cell offset along
// their whole length, so the cell-periodic discretisation error adds up coherently instead
// of averaging out. Measured for this sweep: 1.24 (the same with fresh factors, and 1.41 for
// an unrotated box in the sphere test's geometry), smooth and periodic in the cell (no
// isolated spike), against 6.1 for a staircase map of the same sweep. The bound sits between.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>

#include "field/cholmod_solver.h"
#include "field/field_solver.h"
#include "tests/field/internal/field_test_util.h"
#include "tests/field/internal/roughness.h"

namespace shoal::field {
namespace {

using testing::Pair;

constexpr double kH = 0.004;         // the reported case: 4 mm cells
constexpr double kHalf = 0.03;       // 0.06 m box
constexpr int kSteps = 31;           // 3 cells in steps of h/10
constexpr double kSmoothness = 2.0;  // see the file comment (measured 1.24; staircase 6.1)

// The box moves towards the receiver, which spans it, so R(t) changes steadily.
const ElectrodePair kEmitter = Pair("E", {0.05, 0.09, 0.15}, {0.05, 0.21, 0.15});
const ElectrodePair kReceiver = Pair("R", {0.275, 0.093, 0.15}, {0.283, 0.207, 0.15});

FieldSpec Spec() {
  // 0.6 x 0.3 m tank, 0.3 m deep, sigma = 0.05 S/m (the reported scene).
  return testing::TankSpec({0.6, 0.3, 0.3}, kH, 0.05, /*two_d=*/true);
}

// A metal ball at the contrast cap far from the box: it makes the largest pivots about
// 1e4 times a water cell's, which is what turned a weak cell into a "singular" one when the
// pivot check compared every pivot with the largest.
Shape MetalBall() { return testing::Sphere("ball", {0.3, 0.255, 0.15}, 0.02, 1e3); }

Shape RotatedBox(double x, double angle_deg) {
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(angle_deg * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return testing::Box("box", {x, 0.1513, 0.15}, {kHalf, kHalf, kHalf}, 0.0, R);
}

using testing::Measure;
using testing::Roughness;

double Transfer(FieldSolver& solver, const std::vector<Shape>& shapes) {
  solver.Update(shapes);
  return solver.SolveTransfer({kEmitter}, {kReceiver}).R(0, 0);
}

std::vector<double> Sweep(FieldSolver& solver) {
  std::vector<double> v;
  for (int k = 0; k < kSteps; ++k) {
    v.push_back(Transfer(solver, {RotatedBox(0.2 + 0.1 * kH * k + 1.37e-5, 15.0), MetalBall()}));
  }
  return v;
}

TEST(MovingBox, InsulatingBoxRotated15DegMovesWithoutErrorOrJumpsIn2DThroughUpdowns) {
  FieldSolver solver(Spec());  // default CHOLMOD policy: up/downdates in 2D
  const std::vector<double> v = Sweep(solver);
  const Roughness r = Measure(v);
  std::printf("2D rotated box: max|D2| = %.3e, mean|D1| = %.3e, ratio %.3f\n", r.max_d2,
              r.mean_d1, r.ratio());
  EXPECT_LT(r.ratio(), kSmoothness);
  EXPECT_GE(solver.solver_stats().low_rank_updates, kSteps / 2);
  // The up/downdated factor agrees with a fresh one at the last pose.
  FieldSpec fresh_spec = Spec();
  CholmodOptions refactor;
  refactor.update_policy = CholmodUpdatePolicy::kRefactor;
  fresh_spec.solver_factory = MakeCholmodFactory(refactor);
  FieldSolver fresh(fresh_spec);
  constexpr double kUpdownTol = 1e-9;  // the solver's residual limit after up/downdates
  EXPECT_NEAR(
      Transfer(fresh, {RotatedBox(0.2 + 0.1 * kH * (kSteps - 1) + 1.37e-5, 15.0), MetalBall()}) /
          v.back(),
      1.0, kUpdownTol);
}

TEST(MovingBox, TheMeasureDetectsTheJumpsOfAStaircaseBox) {
  FieldSpec spec = Spec();
  spec.raster.method = RasterMethod::kStaircase;
  FieldSolver solver(spec);
  const Roughness r = Measure(Sweep(solver));
  std::printf("2D staircase box: ratio %.3f\n", r.ratio());
  EXPECT_GT(r.ratio(), 2 * kSmoothness);
}

// Axis-aligned box whose right edge lies a hair (eta = 1e-7 of the sample spacing delta)
// beyond the distance delta from an x-face: the column of cells left of that face keeps only
// that face, open by 0.5 eta^2 = 5e-15 of a water face. Exactly at distance delta the face is
// closed and those cells drop out; the two maps must give the same field to first order.
TEST(MovingBox, ABoxEdgeAHairFromAFaceSampleLineLeavesNoWeakCellAndMovesContinuously) {
  const FieldSpec spec = Spec();
  const double delta = kH / spec.raster.subsamples;
  const double x_face = 0.2;  // 50 cells from the origin: a face plane
  const double left = 0.14;   // the box's left edge stays put
  auto box = [&](double right) {
    return testing::Box("box", {0.5 * (left + right), 0.1513, 0.15},
                        {0.5 * (right - left), kHalf, kHalf}, 0.0);
  };
  constexpr double kEta = 1e-7;
  const double right_hair = x_face + delta * (1 - kEta);
  const double right_closed = x_face + delta;
  const double right_step = x_face + delta + 0.1 * kH;  // one motion step further

  FieldSolver solver(spec);
  const double r_hair = Transfer(solver, {box(right_hair), MetalBall()});
  // The cell left of the face (centre inside the box by delta + h/2) is dropped, not kept
  // with a 5e-15 conductance.
  const int cell = spec.grid.CellIndex(static_cast<int>(std::lround(x_face / kH)) - 1,
                                       static_cast<int>(0.1513 / kH), 0);
  EXPECT_EQ(solver.map().cell_state[cell], CellState::kInsulator);
  EXPECT_EQ(solver.map().system.active[cell], 0);

  const double r_closed = Transfer(solver, {box(right_closed), MetalBall()});
  const double r_step = Transfer(solver, {box(right_step), MetalBall()});
  // The poses differ by eta * delta = 1e-10 m against 4e-4 m for a step: to first order a
  // continuous R changes by 2.5e-7 of the step's change; 1e-5 allows 40 times that.
  constexpr double kContinuity = 1e-5;
  std::printf("hair %.12g closed %.12g step %.12g\n", r_hair, r_closed, r_step);
  EXPECT_LT(std::abs(r_hair - r_closed), kContinuity * std::abs(r_step - r_closed));
  EXPECT_GT(std::abs(r_step - r_closed), 0.0);
}

}  // namespace
}  // namespace shoal::field
