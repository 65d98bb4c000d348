// Scene bodies -> rigid-body world: the BodySpec / MotionSpec keys reach the integrated motion.
// Each test parses a scene, builds the body with MakeBodyModel and steps it in a BodyWorld, and
// compares with a closed form.
#include "engine/scene_bodies.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "engine/body_world.h"
#include "engine/scene_loader.h"

namespace shoal::engine {
namespace {

// Bullet keeps positions and velocities in single precision (~1e-7 relative per substep, a few
// thousand substeps): 2e-4 relative on velocities, as in hydrodynamics_test.cc.
constexpr double kFloatRelTol = 2e-4;
// A position held or moved exactly by a kinematic path is stored in float: ~1e-7 relative of a
// coordinate of ~0.1 m, with margin.
constexpr double kFloatPositionTol = 1e-6;  // [m]
constexpr double kSubstep = 2e-4;           // [s] Bullet substep used here

constexpr double kRadius = 0.02;  // [m] the sphere of every scene below
constexpr double kRho = 1000.0;   // [kg/m^3] default water density

// Neutrally buoyant sphere (mass auto = rho V) with added mass C_a rho V, C_a = 0.5 (the
// RunOptions default for spheres, exact in potential flow): effective mass 1.5 rho V.
double EffectiveMass() { return 1.5 * kRho * 4.0 / 3.0 * M_PI * std::pow(kRadius, 3); }

// One sphere body with `body_keys` (after [[obstacle]]) and `motion` (an inline table).
SceneSpec SphereScene(const std::string& body_keys, const std::string& motion) {
  const std::string text = R"([simulation]
duration = 2.0

[[obstacle]]
name = "ball"
shape = { kind = "sphere", radius = 0.02 }
drag_coefficient = 0.0
angular_damping = 0.0
)" + body_keys + "\nmotion = " + motion + "\n";
  return ParseScene(text, "ball.toml");
}

struct World {
  explicit World(const SceneSpec& scene) : world(MakeWorldModel(scene, Options())) {
    id = world.AddBody(MakeBodyModel(scene, scene.bodies[0], Options()));
  }
  static RunOptions Options() {
    RunOptions o;
    o.physics_substep = kSubstep;
    return o;
  }
  BodyWorld world;
  int id = -1;
};

TEST(SceneBodies, InitialVelocityDecaysUnderLinearDragAsTheExponentialClosedForm) {
  const double c1 = 0.05, v0 = 0.04;  // [N s/m], [m/s]
  World w(SphereScene("linear_damping = 0.05\nvelocity = [0.04, 0.0, 0.0]", "{ kind = \"static\" }"));
  const double t = 1.0;
  w.world.Step(t);
  // (m + m_a) dv/dt = -c1 v  =>  v = v0 exp(-c1 t / (m + m_a)). Semi-implicit Euler with the
  // drag explicit adds t h / (2 tau^2) ~ 1e-4 relative (tau ~ 1 s, h = 2e-4 s).
  constexpr double kEulerRelTol = 3e-4;
  const double expected = v0 * std::exp(-c1 * t / EffectiveMass());
  EXPECT_NEAR(w.world.state(w.id).v_W.x(), expected, kEulerRelTol * v0);
  EXPECT_LT(expected, 0.5 * v0);  // the drag really acted (tau = (m + m_a) / c1 ~ 1 s)
}

TEST(SceneBodies, InitialVelocityIsTheBodysVelocityAtTimeZero) {
  World w(SphereScene("velocity = [0.0, -0.03, 0.01]", "{ kind = \"static\" }"));
  const BodyState s = w.world.state(w.id);
  EXPECT_NEAR(s.v_W.y(), -0.03, kFloatRelTol * 0.03);
  EXPECT_NEAR(s.v_W.z(), 0.01, kFloatRelTol * 0.03);
}

TEST(SceneBodies, ConstantVelocityMotionDoesNotMoveBeforeItsStartTime) {
  World w(SphereScene("position = [0.1, 0.0, 0.0]",
                      "{ kind = \"constant_velocity\", velocity = [0.02, 0.0, 0.0], "
                      "start_time = 0.5 }"));
  w.world.Step(0.4);
  EXPECT_NEAR(w.world.state(w.id).pose.p_W.x(), 0.1, kFloatPositionTol);
  w.world.Step(0.6);  // t = 1.0: 0.5 s of travel
  EXPECT_NEAR(w.world.state(w.id).pose.p_W.x(), 0.1 + 0.02 * 0.5, kFloatPositionTol);
}

TEST(SceneBodies, CircleMotionHoldsItsStartPointBeforeItsStartTime) {
  // center (0, 0), radius 0.1, start angle 0: starts at (0.1, 0); period 4 s.
  World w(SphereScene("", "{ kind = \"circle\", center = [0.0, 0.0, 0.0], radius = 0.1, "
                          "period = 4.0, start_time = 1.0 }"));
  w.world.Step(0.8);
  EXPECT_NEAR(w.world.state(w.id).pose.p_W.x(), 0.1, kFloatPositionTol);
  EXPECT_NEAR(w.world.state(w.id).pose.p_W.y(), 0.0, kFloatPositionTol);
  w.world.Step(1.2);  // t = 2.0: a quarter turn since t = 1.0 -> (0, 0.1)
  EXPECT_NEAR(w.world.state(w.id).pose.p_W.x(), 0.0, kFloatPositionTol);
  EXPECT_NEAR(w.world.state(w.id).pose.p_W.y(), 0.1, kFloatPositionTol);
}

TEST(SceneBodies, ForceActsOnlyBetweenStartTimeAndStopTime) {
  const double f = 0.01;  // [N]
  World w(SphereScene("", "{ kind = \"force\", force = [0.01, 0.0, 0.0], start_time = 0.5, "
                          "stop_time = 0.8 }"));
  w.world.Step(0.5);
  EXPECT_EQ(w.world.state(w.id).v_W.x(), 0.0);  // nothing acted before start_time
  w.world.Step(0.5);                             // t = 1.0, force on during [0.5, 0.8)
  // No drag: (m + m_a) v = F (stop - start), then constant.
  const double expected = f * 0.3 / EffectiveMass();
  EXPECT_NEAR(w.world.state(w.id).v_W.x(), expected, kFloatRelTol * expected);
}

TEST(SceneBodies, VelocitySetpointActuationWaitsForItsStartTime) {
  World w(SphereScene("", "{ kind = \"velocity_setpoint\", velocity = [0.02, 0.0, 0.0], "
                          "start_time = 0.3 }"));
  w.world.Step(0.3);
  EXPECT_EQ(w.world.state(w.id).v_W.x(), 0.0);
  w.world.Step(0.3);
  EXPECT_GT(w.world.state(w.id).v_W.x(), 0.0);
}

TEST(SceneBodies, BodyFrameForceTurnsWithTheBody) {
  // Yawed by 90 deg: body x is world +y. A body-frame force along x pushes along world +y.
  const double f = 0.01, t = 0.5;
  World w(SphereScene("orientation_deg = [0.0, 0.0, 90.0]",
                      "{ kind = \"force\", force = [0.01, 0.0, 0.0], force_in_body_frame = true }"));
  w.world.Step(t);
  const Eigen::Vector3d v = w.world.state(w.id).v_W;
  const double expected = f * t / EffectiveMass();
  EXPECT_NEAR(v.y(), expected, kFloatRelTol * expected);
  EXPECT_NEAR(v.x(), 0.0, kFloatRelTol * expected);
}

TEST(SceneBodies, WorldFrameForceIgnoresTheBodyOrientation) {
  const double f = 0.01, t = 0.5;
  World w(SphereScene("orientation_deg = [0.0, 0.0, 90.0]",
                      "{ kind = \"force\", force = [0.01, 0.0, 0.0] }"));
  w.world.Step(t);
  const Eigen::Vector3d v = w.world.state(w.id).v_W;
  const double expected = f * t / EffectiveMass();
  EXPECT_NEAR(v.x(), expected, kFloatRelTol * expected);
  EXPECT_NEAR(v.y(), 0.0, kFloatRelTol * expected);
}

TEST(SceneBodies, BodyFrameTorqueTurnsWithTheBody) {
  // Rolled by 90 deg about x: body z is world -y. A body-frame torque about z spins the sphere
  // about world -y (a rotation about its own z keeps that axis fixed).
  World w(SphereScene("orientation_deg = [90.0, 0.0, 0.0]",
                      "{ kind = \"force\", torque = [0.0, 0.0, 1e-5], force_in_body_frame = true }"));
  w.world.Step(0.2);
  const Eigen::Vector3d omega = w.world.state(w.id).w_W;
  ASSERT_GT(omega.norm(), 0.0);
  constexpr double kDirectionTol = 1e-5;  // float rotation of the axis
  EXPECT_NEAR(omega.normalized().dot(-Eigen::Vector3d::UnitY()), 1.0, kDirectionTol);
}

}  // namespace
}  // namespace shoal::engine
