// The exact convex predicates behind ValidateSceneGeometry, against closed-form distances:
// two primitives intersect iff their separation is <= 0, so each case is probed just inside
// and just outside the analytic contact distance.

#include "engine/internal/convex_geometry.h"

#include <cmath>

#include <gtest/gtest.h>

#include "engine/scene_validation.h"

namespace shoal::engine::internal {
namespace {

// Probe offset either side of contact [m]: far above rounding (1e-16 m at 0.1 m scales) and
// far below any geometric feature of the shapes (>= 1 mm).
constexpr double kProbe = 1e-7;

PlacedPrimitive Sphere(double r, const Eigen::Vector3d& c) {
  PlacedPrimitive p;
  p.type = ShapeType::kSphere;
  p.radius = r;
  p.p_W = c;
  return p;
}

PlacedPrimitive Box(const Eigen::Vector3d& half, const Eigen::Vector3d& c, double yaw_deg = 0) {
  PlacedPrimitive p;
  p.type = ShapeType::kBox;
  p.half = half;
  p.p_W = c;
  p.R_WP = BodyRotation(Eigen::Vector3d(0, 0, yaw_deg));
  return p;
}

PlacedPrimitive Capsule(double r, double len, const Eigen::Vector3d& c, double yaw_deg = 0) {
  PlacedPrimitive p;
  p.type = ShapeType::kCapsule;
  p.radius = r;
  p.length = len;
  p.p_W = c;
  p.R_WP = BodyRotation(Eigen::Vector3d(0, 0, yaw_deg));
  return p;
}

PlacedPrimitive Cylinder(double r, double len, const Eigen::Vector3d& c) {
  PlacedPrimitive p;
  p.type = ShapeType::kCylinder;
  p.radius = r;
  p.length = len;
  p.p_W = c;
  return p;
}

TEST(ConvexGeometry, SpheresIntersectExactlyWithinTheSumOfRadii) {
  const double contact = 0.03 + 0.02;
  EXPECT_TRUE(Intersect(Sphere(0.03, {0, 0, 0}), Sphere(0.02, {contact - kProbe, 0, 0})));
  EXPECT_FALSE(Intersect(Sphere(0.03, {0, 0, 0}), Sphere(0.02, {contact + kProbe, 0, 0})));
  // Off-axis direction: same distance along (1, 2, 2)/3.
  const Eigen::Vector3d u = Eigen::Vector3d(1, 2, 2) / 3.0;
  EXPECT_TRUE(Intersect(Sphere(0.03, {0, 0, 0}), Sphere(0.02, (contact - kProbe) * u)));
  EXPECT_FALSE(Intersect(Sphere(0.03, {0, 0, 0}), Sphere(0.02, (contact + kProbe) * u)));
}

TEST(ConvexGeometry, RotatedBoxCornerTouchesAFaceAtHalfDiagonal) {
  // A 45-degree box presents its corner at half_x * sqrt(2) from its centre along x.
  const Eigen::Vector3d h(0.05, 0.05, 0.05);
  const double contact = 0.05 + 0.05 * std::sqrt(2.0);
  EXPECT_TRUE(Intersect(Box(h, {0, 0, 0}), Box(h, {contact - kProbe, 0.01, 0}, 45)));
  EXPECT_FALSE(Intersect(Box(h, {0, 0, 0}), Box(h, {contact + kProbe, 0.01, 0}, 45)));
}

TEST(ConvexGeometry, CapsuleEndCapAndFlankDistances) {
  const PlacedPrimitive c = Capsule(0.03, 0.2, {0, 0, 0});
  // End cap: half length + radius + sphere radius along the axis.
  EXPECT_TRUE(Intersect(c, Sphere(0.02, {0.1 + 0.05 - kProbe, 0, 0})));
  EXPECT_FALSE(Intersect(c, Sphere(0.02, {0.1 + 0.05 + kProbe, 0, 0})));
  // Flank: radius + sphere radius normal to the axis.
  EXPECT_TRUE(Intersect(c, Sphere(0.02, {0.03, 0.05 - kProbe, 0})));
  EXPECT_FALSE(Intersect(c, Sphere(0.02, {0.03, 0.05 + kProbe, 0})));
}

TEST(ConvexGeometry, CylinderRimIsSharpUnlikeACapsule) {
  // Sphere diagonal to the rim point (0.1, 0.05, 0): contact at rim distance = its radius.
  const PlacedPrimitive cyl = Cylinder(0.05, 0.2, {0, 0, 0});
  const Eigen::Vector3d rim(0.1, 0.05, 0.0);
  const Eigen::Vector3d diag = Eigen::Vector3d(1, 1, 0).normalized();
  EXPECT_TRUE(Intersect(cyl, Sphere(0.01, rim + (0.01 - kProbe) * diag)));
  EXPECT_FALSE(Intersect(cyl, Sphere(0.01, rim + (0.01 + kProbe) * diag)));
}

TEST(ConvexGeometry, CrossedCapsulesTouchAtTheSumOfRadii) {
  // One capsule along x at z = 0, one along y (yaw 90) at height z: their axes cross, so the
  // closest distance is |z| and contact is at z = r1 + r2.
  const double contact = 0.02 + 0.015;
  const PlacedPrimitive a = Capsule(0.02, 0.2, {0, 0, 0});
  EXPECT_TRUE(Intersect(a, Capsule(0.015, 0.2, {0, 0, contact - kProbe}, 90)));
  EXPECT_FALSE(Intersect(a, Capsule(0.015, 0.2, {0, 0, contact + kProbe}, 90)));
}

TEST(ConvexGeometry, SignedDistanceMatchesClosedForms) {
  constexpr double kTol = 1e-15;  // a few roundings of 0.1 m quantities
  // Box: outside a corner the distance is Euclidean to the corner.
  const PlacedPrimitive b = Box({0.05, 0.04, 0.03}, {0, 0, 0});
  EXPECT_NEAR(SignedDistance(b, {0.08, 0.08, 0.03}), std::hypot(0.03, 0.04), kTol);
  EXPECT_NEAR(SignedDistance(b, {0.0, 0.0, 0.0}), -0.03, kTol);  // nearest face: z
  // Cylinder: beyond the rim diagonally.
  const PlacedPrimitive c = Cylinder(0.05, 0.2, {0, 0, 0});
  EXPECT_NEAR(SignedDistance(c, {0.13, 0.09, 0.0}), std::hypot(0.03, 0.04), kTol);
  EXPECT_NEAR(SignedDistance(c, {0.0, 0.0, 0.01}), -0.04, kTol);
  // Capsule: the distance to the axis segment minus the radius.
  const PlacedPrimitive k = Capsule(0.02, 0.1, {0, 0, 0});
  EXPECT_NEAR(SignedDistance(k, {0.08, 0.04, 0.0}), std::hypot(0.03, 0.04) - 0.02, kTol);
}

TEST(ConvexGeometry, SupportOfARotatedBoxIsItsFarthestCorner) {
  const PlacedPrimitive b = Box({0.05, 0.02, 0.01}, {1, 2, 3}, 90);  // x axis -> world y
  const Eigen::Vector3d s = Support(b, {0, 1, 0});
  EXPECT_NEAR(s.y(), 2.05, 1e-15);
  const Eigen::Vector3d t = Support(b, {1, 0, 0});
  EXPECT_NEAR(t.x(), 1.02, 1e-15);
}

TEST(ElectrodeWorldPosition, FollowsTheBodyPose) {
  SceneSpec scene;
  BodySpec body;
  body.name = "A";
  body.position = {0.1, 0.2, 0.0};
  body.orientation_deg = {0, 0, 90};  // body x -> world y
  scene.bodies.push_back(body);
  DeviceSpec on_body;
  on_body.body = "A";
  const Eigen::Vector3d p = ElectrodeWorldPosition(scene, on_body, {0.05, 0, 0});
  EXPECT_NEAR(p.x(), 0.1, 1e-15);
  EXPECT_NEAR(p.y(), 0.25, 1e-15);
  DeviceSpec fixed;  // body-less: already world-frame
  EXPECT_EQ(ElectrodeWorldPosition(scene, fixed, {0.05, 0, 0}), Eigen::Vector3d(0.05, 0, 0));
}

}  // namespace
}  // namespace shoal::engine::internal
