// Hydrodynamics integrated by the Bullet world, against closed forms.
#include "engine/hydrodynamics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "engine/body_world.h"

namespace shoal::engine {
namespace {

// Bullet stores state in single precision: relative velocity error ~1e-6 per step, accumulated
// over a few thousand substeps.
constexpr double kFloatRelTol = 2e-4;

WorldModel TallTank() {
  WorldModel w;
  w.tank.min_W = Eigen::Vector3d(-1, -1, -20);
  w.tank.max_W = Eigen::Vector3d(1, 1, 1);
  w.max_substep = 1e-3;
  return w;
}

BodyModel Sphere(double mass, double volume) {
  BodyModel b;
  b.name = "ball";
  b.shape.kind = ShapeKind::kSphere;
  b.shape.radius = 0.02;
  b.motion = MotionKind::kDynamic;
  b.mass = mass;
  b.hydro.displaced_volume = volume;
  return b;
}

TEST(Hydrodynamics, TerminalVelocityMatchesLinearPlusQuadraticDragClosedForm) {
  BodyWorld world(TallTank());
  BodyModel b = Sphere(1.0, 5e-4);  // net weight (1 - 0.5) kg * 9.81
  b.hydro.linear_drag_B = Eigen::Vector3d::Constant(2.0);
  b.hydro.quadratic_drag_B = Eigen::Vector3d::Constant(10.0);
  const int id = world.AddBody(b);
  world.Step(3.0);  // ~40 time constants m / (c1 + 2 c2 v)
  // Force balance c2 v^2 + c1 v = (m - rho V) g, positive root.
  const double f = (1.0 - 1000.0 * 5e-4) * 9.81, c1 = 2.0, c2 = 10.0;
  const double v_terminal = (-c1 + std::sqrt(c1 * c1 + 4 * c2 * f)) / (2 * c2);
  EXPECT_NEAR(-world.state(id).v_W.z(), v_terminal, kFloatRelTol * v_terminal);
}

TEST(Hydrodynamics, NeutrallyBuoyantBodyStaysAtRest) {
  BodyWorld world(TallTank());
  BodyModel b = Sphere(0.5, 5e-4);  // rho V = m
  b.start.p_W = Eigen::Vector3d(0, 0, -5);
  const int id = world.AddBody(b);
  world.Step(5.0);
  EXPECT_LT((world.state(id).pose.p_W - b.start.p_W).norm(), 1e-9);
}

TEST(Hydrodynamics, BuoyancyReducesFallAccelerationToArchimedesValue) {
  BodyWorld world(TallTank());
  const double m = 1.0, volume = 3e-4;
  const int id = world.AddBody(Sphere(m, volume));
  const double t = 0.5;
  world.Step(t);
  // No drag: constant force, the integrator's velocity is exact: v = (m - rho V) g t / m.
  const double v_expected = (m - 1000.0 * volume) * 9.81 * t / m;
  EXPECT_NEAR(-world.state(id).v_W.z(), v_expected, kFloatRelTol * v_expected);
}

TEST(Hydrodynamics, AddedMassSlowsAccelerationByMassRatioAlongEachBodyAxis) {
  WorldModel wm = TallTank();
  wm.water.gravity_W.setZero();
  BodyWorld world(wm);
  BodyModel b = Sphere(2.0, 0.0);
  b.start.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()));
  b.hydro.added_mass_B = Eigen::Vector3d(1.0, 3.0, 0.0);
  ActuationModel push;
  push.force = Eigen::Vector3d(4.0, 4.0, 0.0);  // body frame
  push.force_in_body_frame = true;
  b.actuations.push_back(push);
  const int id = world.AddBody(b);
  const double t = 0.25;
  world.Step(t);
  const BodyState s = world.state(id);
  const Eigen::Vector3d v_B = s.pose.q_WB.inverse() * s.v_W;
  // (m + m_a) dv/dt = F along each body axis.
  EXPECT_NEAR(v_B.x(), 4.0 * t / (2.0 + 1.0), kFloatRelTol);
  EXPECT_NEAR(v_B.y(), 4.0 * t / (2.0 + 3.0), kFloatRelTol);
}

TEST(Hydrodynamics, VelocityControllerSettlesAtProportionalSteadyState) {
  WorldModel wm = TallTank();
  wm.water.gravity_W.setZero();
  BodyWorld world(wm);
  BodyModel b = Sphere(1.0, 0.0);
  b.hydro.linear_drag_B = Eigen::Vector3d::Constant(1.5);
  ActuationModel ctrl;
  ctrl.kind = ActuationModel::Kind::kVelocitySetpoint;
  ctrl.velocity_W = Eigen::Vector3d(0.05, 0, 0);
  ctrl.gain = 6.0;
  b.actuations.push_back(ctrl);
  const int id = world.AddBody(b);
  world.Step(8.0);  // 60 time constants m / (K + c1)
  // K (v* - v) = c1 v  =>  v = K v* / (K + c1).
  EXPECT_NEAR(world.state(id).v_W.x(), 6.0 * 0.05 / 7.5, kFloatRelTol * 0.05);
}

TEST(Hydrodynamics, TooStiffDragIsRejectedAsInput) {
  BodyWorld world(TallTank());
  BodyModel b = Sphere(0.01, 0.0);
  b.hydro.linear_drag_B = Eigen::Vector3d::Constant(100.0);  // tau = 1e-4 s < 2 substeps
  EXPECT_THROW(world.AddBody(b), InputError);
}

}  // namespace
}  // namespace shoal::engine
