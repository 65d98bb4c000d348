// Scripted paths, evaluated directly and followed by kinematic bodies in the Bullet world.
#include "engine/motion_script.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/body_world.h"

namespace shoal::engine {
namespace {

constexpr double kExact = 1e-12;   // pure arithmetic on doubles
constexpr double kFloat = 2e-6;    // Bullet stores kinematic poses in single precision [m]

PathModel ThreeWaypoints() {
  PathModel p;
  p.kind = PathKind::kWaypoints;
  p.waypoints = {{1.0, {0.1, 0.1, 0.05}}, {3.0, {0.5, 0.1, 0.05}}, {4.0, {0.5, 0.3, 0.05}}};
  p.orient_along_path = true;
  return p;
}

TEST(MotionScript, WaypointPathPassesThroughEachWaypointAtItsTime) {
  const PathModel p = ThreeWaypoints();
  for (const auto& w : p.waypoints) {
    EXPECT_LT((EvaluatePath(p, {}, w.time).p_W - w.p_W).norm(), kExact);
  }
  // Halfway along the first segment: the mean of its ends, heading along +x; then along +y.
  const Pose mid = EvaluatePath(p, {}, 2.0);
  EXPECT_LT((mid.p_W - Eigen::Vector3d(0.3, 0.1, 0.05)).norm(), kExact);
  EXPECT_NEAR(Eigen::AngleAxisd(mid.q_WB).angle(), 0.0, 1e-12);
  const Eigen::Vector3d x_W = EvaluatePath(p, {}, 3.5).q_WB * Eigen::Vector3d::UnitX();
  EXPECT_LT((x_W - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  // Holds the ends outside the scripted times.
  EXPECT_LT((EvaluatePath(p, {}, 0.0).p_W - p.waypoints[0].p_W).norm(), kExact);
  EXPECT_LT((EvaluatePath(p, {}, 9.0).p_W - p.waypoints[2].p_W).norm(), kExact);
  EXPECT_LT((PathVelocity(p, {}, 2.0) - Eigen::Vector3d(0.2, 0, 0)).norm(), kExact);
}

TEST(MotionScript, KinematicBodyFollowsWaypointsInTheWorld) {
  WorldModel wm;
  wm.tank.max_W = Eigen::Vector3d(1, 1, 0.2);
  BodyWorld world(wm);
  BodyModel b;
  b.name = "auv";
  b.shape.kind = ShapeKind::kCapsule;
  b.shape.radius = 0.01;
  b.shape.length = 0.05;
  b.motion = MotionKind::kKinematic;
  b.path = ThreeWaypoints();
  const int id = world.AddBody(b);
  for (int step = 1; step <= 40; ++step) {
    world.Step(0.1);
    const double t = 0.1 * step;
    EXPECT_LT((world.state(id).pose.p_W - EvaluatePath(b.path, {}, t).p_W).norm(), kFloat)
        << "t = " << t;
  }
}

TEST(MotionScript, CircleKeepsRadiusAndAngularSpeed) {
  PathModel p;
  p.kind = PathKind::kCircle;
  p.center_W = Eigen::Vector3d(0.5, 0.5, 0.1);
  p.orient_along_path = true;
  p.radius = 0.2;
  p.angular_speed = 0.5;
  Pose start;
  for (double t : {0.0, 1.0, 2.5, 7.0}) {
    const Pose q = EvaluatePath(p, start, t);
    const Eigen::Vector3d r = q.p_W - p.center_W;
    EXPECT_NEAR(r.z(), 0.0, kExact);
    EXPECT_NEAR(std::hypot(r.x(), r.y()), 0.2, kExact);
    EXPECT_NEAR(std::atan2(r.y(), r.x()), std::remainder(0.5 * t, 2 * M_PI), 1e-12);
    // Facing along the tangent: body x is parallel to the velocity.
    const Eigen::Vector3d x_W = q.q_WB * Eigen::Vector3d::UnitX();
    EXPECT_NEAR(x_W.dot(PathVelocity(p, start, t).normalized()), 1.0, 1e-12);
  }
}

TEST(MotionScript, ConstantVelocityStartsAtItsStartTime) {
  PathModel p;
  p.kind = PathKind::kConstantVelocity;
  p.velocity_W = Eigen::Vector3d(0.01, -0.02, 0);
  p.start_time = 2.0;
  Pose start;
  start.p_W = Eigen::Vector3d(0.1, 0.2, 0.3);
  EXPECT_LT((EvaluatePath(p, start, 1.0).p_W - start.p_W).norm(), kExact);
  EXPECT_LT((EvaluatePath(p, start, 5.0).p_W - Eigen::Vector3d(0.13, 0.14, 0.3)).norm(), kExact);
}

TEST(MotionScript, ActuationForceIsActiveOnlyInItsWindow) {
  ActuationModel a;
  a.force = Eigen::Vector3d(1, 0, 0);
  a.start_time = 1.0;
  a.end_time = 2.0;
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  EXPECT_EQ(ActuationForce({a}, 0.5, q, Eigen::Vector3d::Zero()).x(), 0.0);
  EXPECT_EQ(ActuationForce({a}, 1.5, q, Eigen::Vector3d::Zero()).x(), 1.0);
  EXPECT_EQ(ActuationForce({a}, 2.0, q, Eigen::Vector3d::Zero()).x(), 0.0);
}

}  // namespace
}  // namespace shoal::engine
