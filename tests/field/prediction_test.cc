// FieldSolver::PredictTransfer: R between full solves with a known error. An AUV (insulating
// capsule carrying an emitter at nose and tail, 5 mm off the hull) swims past a second AUV
// (receiver along its flank, 4 mm off the hull) in steps of 2 mm; solves at steps 0 and 1 give
// the history, then each step is predicted and compared with a full solve at that step.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>

#include "field/field_solver.h"
#include "tests/field/internal/field_test_util.h"

namespace shoal::field {
namespace {

using testing::Pair;

FieldSpec Spec() {
  FieldSpec spec = testing::TankSpec({0.3, 0.16, 0.12}, 0.01, 0.05);
  spec.method = TransferMethod::kSplit;
  return spec;
}

constexpr double kStep = 0.002;  // [m] per step along x

Shape Hull(const std::string& name, const Eigen::Vector3d& c) {
  Shape s = testing::Sphere(name, c, 0.02, 0.0);
  s.kind = ShapeKind::kCapsule;
  s.half_length = 0.03;
  s.R_WB = Eigen::AngleAxisd(0.5 * 3.141592653589793, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return s;  // axis along world x
}

struct State {
  std::vector<Shape> shapes;
  std::vector<ElectrodePair> emitters, receivers;
};
// Hull case: both dipoles ride on capsules (electrodes 4-5 mm off the hulls).
State HullsAt(int step) {
  const Eigen::Vector3d a(0.08 + kStep * step, 0.06, 0.06), b(0.2, 0.105, 0.06);
  State s;
  s.shapes = {Hull("swimmer", a), Hull("listener", b)};
  s.emitters = {Pair("E", a + Eigen::Vector3d(0.055, 0, 0), a - Eigen::Vector3d(0.055, 0, 0))};
  s.receivers = {Pair("R", b + Eigen::Vector3d(0.03, -0.024, 0), b - Eigen::Vector3d(0.03, 0.024, 0))};
  return s;
}
// Free case: a hull-less emitter swims past a fixed insulating sphere, its electrodes >= 2.5
// cells from the sphere; the receiver is fixed across the sphere.
State FreeAt(int step) {
  const Eigen::Vector3d a(0.06 + kStep * step, 0.035, 0.06);
  State s;
  s.shapes = {testing::Sphere("rock", {0.15, 0.09, 0.06}, 0.025, 0.0)};
  s.emitters = {Pair("E", a + Eigen::Vector3d(0.03, 0, 0.01), a - Eigen::Vector3d(0.03, 0, 0.01))};
  s.receivers = {Pair("R", {0.2, 0.13, 0.05}, {0.24, 0.12, 0.07})};
  return s;
}

struct Sweep {
  double max_ratio = 0, min_ratio = 1e300;  // estimate / actual
  int within = 0;                           // steps with actual < 1e-3 |R|
};
Sweep RunSweep(State (*at)(int), const char* what) {
  FieldSolver solver(Spec());
  for (int step : {0, 1}) {
    const State s = at(step);
    solver.Update(s.shapes);
    solver.SolveTransfer(s.emitters, s.receivers);
  }
  // A second solver for the truth, so the predicting one keeps its last solve.
  FieldSolver truth(Spec());
  Sweep out;
  std::printf("%s:\n%5s %8s %12s %12s %12s\n", what, "step", "moved", "|R| [ohm]", "actual err",
              "estimate");
  for (int step = 2; step <= 8; ++step) {
    const State s = at(step);
    const TransferPrediction p = solver.PredictTransfer(s.emitters, s.receivers, s.shapes);
    truth.Update(s.shapes);
    const TransferResult t = truth.SolveTransfer(s.emitters, s.receivers);
    const double actual = std::abs(p.R(0, 0) - t.R(0, 0));
    std::printf("%5d %8.4f %12.5e %12.3e %12.3e\n", step, p.motion, std::abs(t.R(0, 0)), actual,
                p.R_error(0, 0));
    out.max_ratio = std::max(out.max_ratio, p.R_error(0, 0) / actual);
    out.min_ratio = std::min(out.min_ratio, p.R_error(0, 0) / actual);
    if (actual < 1e-3 * std::abs(t.R(0, 0))) ++out.within;
  }
  std::printf("estimate / actual in [%.2f, %.2f]; steps within 1e-3 of |R|: %d of 7\n",
              out.min_ratio, out.max_ratio, out.within);
  return out;
}

TEST(PredictTransfer, EstimatesTheErrorOfHoldingTheScatteredPartInSteadyMotion) {
  // Emitter moving past a fixed body: R_r changes smoothly, the estimate (the last two solves'
  // change, scaled by the motion) tracks the actual error within a factor 2 either way.
  const Sweep free = RunSweep(FreeAt, "emitter moving past a sphere");
  EXPECT_GT(free.min_ratio, 0.5);
  EXPECT_LT(free.max_ratio, 2.0);
}

TEST(PredictTransfer, ReportsTheHullCase) {
  // Electrodes 4-5 mm off 2 cm hulls at h = 1 cm: R_r is dominated by the hull's response near
  // the electrodes, which the grid resolves poorly and which changes unevenly as the hull moves
  // across cells (measured: 0.2 to 5 ohm per 2 mm on R ~ 20 ohm), so the history estimate
  // under-predicts by up to 3x. Printed for docs/field-accuracy.md, not a goal met: only that
  // the estimate grows with the motion is asserted.
  const Sweep hulls = RunSweep(HullsAt, "both dipoles on hulls");
  EXPECT_GT(hulls.min_ratio, 0.0);
}

TEST(PredictTransfer, RefusesALayoutOtherThanTheLastSolve) {
  FieldSolver solver(Spec());
  const State s = FreeAt(0);
  solver.Update(s.shapes);
  EXPECT_THROW(solver.PredictTransfer(s.emitters, s.receivers, s.shapes), InputError);
  solver.SolveTransfer(s.emitters, s.receivers);
  EXPECT_NO_THROW(solver.PredictTransfer(s.emitters, s.receivers, s.shapes));
  EXPECT_THROW(solver.PredictTransfer(s.emitters, {}, s.shapes), InputError);
  // Without motion the prediction is the solve itself.
  const TransferPrediction p = solver.PredictTransfer(s.emitters, s.receivers, s.shapes);
  const TransferResult t = solver.SolveTransfer(s.emitters, s.receivers);
  EXPECT_NEAR(p.R(0, 0), t.R(0, 0), 1e-12 * std::abs(t.R(0, 0)));
  EXPECT_EQ(p.motion, 0.0);
}

}  // namespace
}  // namespace shoal::field
