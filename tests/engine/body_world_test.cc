// Collisions, walls and failure detection of the Bullet world.
#include "common/error.h"
#include "engine/body_world.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace shoal::engine {
namespace {

// Contact penetration allowed by Bullet's solver plus the 0.5 mm margin.
constexpr double kContactTol = 3e-3;

WorldModel FlatTank() {
  WorldModel w;
  w.tank.min_W = Eigen::Vector3d(0, 0, 0);
  w.tank.max_W = Eigen::Vector3d(1, 0.5, 0.3);
  w.water.gravity_W.setZero();
  return w;
}

BodyModel Ball(const std::string& name, Eigen::Vector3d p, double radius) {
  BodyModel b;
  b.name = name;
  b.shape.kind = ShapeKind::kSphere;
  b.shape.radius = radius;
  b.motion = MotionKind::kDynamic;
  b.mass = 0.2;
  b.start.p_W = p;
  b.restitution = 0.0;
  return b;
}

TEST(BodyWorld, WallStopsABodyPushedIntoIt) {
  BodyWorld world(FlatTank());
  BodyModel b = Ball("auv", {0.5, 0.25, 0.15}, 0.03);
  ActuationModel push;
  push.force = Eigen::Vector3d(0.5, 0, 0);
  b.actuations.push_back(push);
  b.hydro.linear_drag_B = Eigen::Vector3d::Constant(0.5);
  const int id = world.AddBody(b);
  double max_x = 0;
  for (int k = 0; k < 300; ++k) {
    world.Step(0.01);
    max_x = std::max(max_x, world.state(id).pose.p_W.x());
  }
  EXPECT_LT(max_x, 1.0 - 0.03 + kContactTol);
  EXPECT_GT(world.state(id).pose.p_W.x(), 1.0 - 0.03 - kContactTol);  // resting on the wall
  EXPECT_GE(world.num_contacts(), 1);
}

TEST(BodyWorld, KinematicObstaclePushesDynamicBody) {
  BodyWorld world(FlatTank());
  const int ball = world.AddBody(Ball("auv", {0.5, 0.25, 0.15}, 0.03));
  BodyModel wall;
  wall.name = "plate";
  wall.shape.kind = ShapeKind::kBox;
  wall.shape.half_extents = Eigen::Vector3d(0.01, 0.1, 0.1);
  wall.motion = MotionKind::kKinematic;
  wall.start.p_W = Eigen::Vector3d(0.3, 0.25, 0.15);
  wall.path.kind = PathKind::kConstantVelocity;
  wall.path.velocity_W = Eigen::Vector3d(0.1, 0, 0);
  world.AddBody(wall);
  world.Step(3.0);  // the plate reaches x = 0.6; the ball must be ahead of it
  EXPECT_GT(world.state(ball).pose.p_W.x(), 0.6 + 0.01 + 0.03 - kContactTol);
}

TEST(BodyWorld, DynamicBodiesCollideWithEachOther) {
  BodyWorld world(FlatTank());
  BodyModel a = Ball("a", {0.3, 0.25, 0.15}, 0.03);
  a.velocity_W = Eigen::Vector3d(0.2, 0, 0);
  const int ia = world.AddBody(a);
  const int ib = world.AddBody(Ball("b", {0.5, 0.25, 0.15}, 0.03));
  world.Step(2.0);
  // Equal masses, inelastic: b moves on, they never interpenetrate by more than the tolerance.
  const double gap = world.state(ib).pose.p_W.x() - world.state(ia).pose.p_W.x();
  EXPECT_GT(gap, 0.06 - kContactTol);
  EXPECT_GT(world.state(ib).v_W.x(), 0.05);
}

TEST(BodyWorld, RemovedBodyNoLongerCollides) {
  BodyWorld world(FlatTank());
  BodyModel a = Ball("a", {0.3, 0.25, 0.15}, 0.03);
  a.velocity_W = Eigen::Vector3d(0.2, 0, 0);
  const int ia = world.AddBody(a);
  const int ib = world.AddBody(Ball("b", {0.5, 0.25, 0.15}, 0.03));
  world.RemoveBody(ib);
  EXPECT_FALSE(world.Contains(ib));
  world.Step(1.5);
  EXPECT_NEAR(world.state(ia).pose.p_W.x(), 0.3 + 0.2 * 1.5, 1e-4);  // free flight
}

TEST(BodyWorld, AbsurdSpeedIsANumericalError) {
  WorldModel wm = FlatTank();
  wm.max_speed = 1.0;
  BodyWorld world(wm);
  BodyModel b = Ball("rocket", {0.5, 0.25, 0.15}, 0.03);
  ActuationModel push;
  push.force = Eigen::Vector3d(0, 0, 100);  // 500 m/s^2
  b.actuations.push_back(push);
  world.AddBody(b);
  try {
    world.Step(0.1);
    FAIL() << "no error";
  } catch (const NumericalError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("'rocket'"));
  }
}

TEST(BodyWorld, InvertedTankIsRejected) {
  WorldModel wm;
  wm.tank.max_W = Eigen::Vector3d(1, -1, 1);
  EXPECT_THROW(BodyWorld{wm}, InputError);
}

}  // namespace
}  // namespace shoal::engine
