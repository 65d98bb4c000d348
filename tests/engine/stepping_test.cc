// The engine driven step by step (engine/simulation.h): the same run as Run(), an interrupt
// that keeps everything up to the physics time reached, and controllers acting between steps.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "engine/run_output.h"
#include "engine/scene_loader.h"
#include "engine/simulation.h"

namespace shoal::engine {
namespace {

// Two devices and a scripted mover in a small 2D tank.
SceneSpec Scene(double duration = 0.2) {
  return ParseScene(R"(
[simulation]
duration = )" + std::to_string(duration) + R"(
dt = 0.01
seed = 5

[tank]
size = [0.4, 0.2, 0.1]

[field]
dimension = 2
cell_size = 0.01

[[auv]]
name = "mover"
shape = { kind = "sphere", radius = 0.02 }
position = [-0.1, 0.06, 0.0]
motion = { kind = "constant_velocity", velocity = [0.05, 0.0, 0.0] }

[[device]]
name = "D1"
position = [-0.06, -0.04, 0.0]
emitter = { plus = [0.03, 0.01, 0.0], minus = [-0.03, 0.01, 0.0] }
receiver = { plus = [0.03, -0.01, 0.0], minus = [-0.03, -0.01, 0.0] }
oscillator = { alpha = 3.1, x0 = 0.1, k2 = 0.3 }

[[device]]
name = "D2"
position = [0.06, -0.04, 0.0]
emitter = { plus = [0.03, 0.01, 0.0], minus = [-0.03, 0.01, 0.0] }
receiver = { plus = [0.03, -0.01, 0.0], minus = [-0.03, -0.01, 0.0] }
oscillator = { alpha = 3.1, x0 = 0.1, k2 = 0.3 }
clock = { start_phase = 0.4 }
)",
                    "stepping.toml");
}

TEST(Stepping, StepByStepGivesTheSameRecordingsAsRun) {
  const SceneSpec scene = Scene();
  Simulation a(scene, {});
  a.Run(nullptr);
  Simulation b(scene, {});
  b.Begin();
  while (!b.done()) b.Step();
  b.Finish();
  ASSERT_EQ(a.result().status, RunStatus::kComplete);
  EXPECT_EQ(TracesCsv(scene, a.result()), TracesCsv(scene, b.result()));
  EXPECT_EQ(a.result().couplings.size(), b.result().couplings.size());
  EXPECT_EQ(a.result().field.resolves, b.result().field.resolves);
}

TEST(Stepping, InterruptedRunRecordsTicksUpToThePhysicsTimeReached) {
  const SceneSpec scene = Scene(1.0);
  Simulation sim(scene, {});
  sim.Begin();
  for (int k = 0; k < 37; ++k) sim.Step();
  sim.Finish(RunStatus::kInterrupted, "test");
  const RunResult& r = sim.result();
  EXPECT_EQ(r.status, RunStatus::kInterrupted);
  EXPECT_EQ(r.exit_code, 130);
  // The devices were brought up to t = 0.37 s (not left at the last field solve).
  for (const DeviceRecord& d : r.devices) {
    ASSERT_FALSE(d.tick_time.empty());
    EXPECT_GT(d.tick_time.back(), 0.37 - 0.002 - 1e-9) << d.name;
    EXPECT_LE(d.tick_time.back(), 0.37 + 1e-12) << d.name;
  }
  EXPECT_DOUBLE_EQ(r.sim_time, 0.37);
}

TEST(Stepping, CommandedVelocityMovesAKinematicBodyFromItsCurrentPose) {
  Simulation sim(Scene(), {});
  sim.Begin();
  for (int k = 0; k < 10; ++k) sim.Step();  // 0.1 s at 5 cm/s along x
  const int b = sim.model().scene.FindBody("mover");
  const Eigen::Vector3d p0 = sim.state().bodies[b].now.pose.p_W;
  EXPECT_NEAR(p0.x(), -0.1 + 0.05 * 0.1, 1e-6);
  sim.CommandBodyVelocity("mover", Eigen::Vector3d(0.0, -0.1, 0.0));
  for (int k = 0; k < 5; ++k) sim.Step();
  const Eigen::Vector3d p1 = sim.state().bodies[b].now.pose.p_W;
  constexpr double kBulletFloat = 1e-6;  // [m] Bullet keeps poses in single precision
  EXPECT_NEAR(p1.x(), p0.x(), kBulletFloat);
  EXPECT_NEAR(p1.y(), p0.y() - 0.1 * 0.05, kBulletFloat);
  EXPECT_THROW(sim.CommandBodyVelocity("nobody", Eigen::Vector3d::Zero()), InputError);
}

TEST(Stepping, GainsBetweenStepsAreThoseOfTheLatestSolve) {
  Simulation sim(Scene(), {});
  sim.Begin();
  const Eigen::MatrixXd g = sim.Gains();
  const Eigen::MatrixXd R = sim.TransferResistances();
  ASSERT_EQ(g.rows(), 2);
  // g_21 = 10 R_21 / R_11 for identical chains (engine/coupling.h).
  EXPECT_NEAR(g(1, 0), 10 * R(1, 0) / R(0, 0), 1e-12 * std::abs(g(1, 0)));
  EXPECT_GT(R(0, 0), 0.0);
  const RunResult& r = sim.result();
  ASSERT_FALSE(r.couplings.empty());
  for (const CouplingRow& row : r.couplings) {
    if (row.emitter == 0 && row.receiver == 1) {
      EXPECT_EQ(row.gain, g(1, 0));
    }
  }
}

TEST(Stepping, DeviceParameterSetBetweenStepsTakesEffect) {
  Simulation sim(Scene(), {});
  sim.Begin();
  sim.SetDeviceParameter("D1", "oscillator.k2", 0.0);
  EXPECT_EQ(sim.state().devices[0].params.oscillator.k2, 0.0);
  EXPECT_EQ(sim.state().devices[0].derived.map.k2, 0.0);
  EXPECT_THROW(sim.SetDeviceParameter("D1", "oscillator.nope", 1.0), InputError);
  EXPECT_THROW(sim.SetDeviceParameter("D9", "oscillator.k2", 1.0), InputError);
}

}  // namespace
}  // namespace shoal::engine
