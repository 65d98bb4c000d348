#include "field/shape.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace shoal::field {
namespace {

using ::testing::HasSubstr;

Shape Rotated(ShapeKind kind) {
  Shape s;
  s.name = "s";
  s.kind = kind;
  s.p_W = Eigen::Vector3d(0.1, 0.2, 0.3);
  s.R_WB = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  s.radius = 0.05;
  s.half_extents = Eigen::Vector3d(0.03, 0.04, 0.05);
  s.half_length = 0.08;
  return s;
}

// Distances are checked at body-frame points with a known answer, mapped to the world.
double DistanceAtBodyPoint(const Shape& s, const Eigen::Vector3d& p_B) {
  return SignedDistance(s, s.p_W + s.R_WB * p_B);
}

constexpr double kTol = 1e-12;

TEST(SignedDistance, SphereIsDistanceToTheCentreMinusRadius) {
  const Shape s = Rotated(ShapeKind::kSphere);
  EXPECT_NEAR(DistanceAtBodyPoint(s, {0.0, 0.0, 0.0}), -0.05, kTol);
  EXPECT_NEAR(DistanceAtBodyPoint(s, {0.06, 0.08, 0.0}), 0.05, kTol);
}

TEST(SignedDistance, BoxMeasuresToFacesEdgesAndCorners) {
  const Shape s = Rotated(ShapeKind::kBox);
  EXPECT_NEAR(DistanceAtBodyPoint(s, {0.0, 0.0, 0.0}), -0.03, kTol);
  EXPECT_NEAR(DistanceAtBodyPoint(s, {0.05, 0.0, 0.0}), 0.02, kTol);
  EXPECT_NEAR(DistanceAtBodyPoint(s, {0.06, 0.08, 0.05}), 0.05, kTol);  // edge: (0.03, 0.04)
  EXPECT_NEAR(DistanceAtBodyPoint(s, {0.04, 0.05, 0.06}), std::sqrt(3e-4), kTol);  // corner
}

TEST(SignedDistance, CapsuleIsDistanceToItsSegment) {
  const Shape s = Rotated(ShapeKind::kCapsule);
  EXPECT_NEAR(DistanceAtBodyPoint(s, {0.0, 0.07, 0.05}), 0.02, kTol);
  EXPECT_NEAR(DistanceAtBodyPoint(s, {0.0, 0.0, 0.16}), 0.03, kTol);  // beyond the cap
}

TEST(SignedDistance, CylinderHasFlatCapsAndSharpRims) {
  const Shape s = Rotated(ShapeKind::kCylinder);
  EXPECT_NEAR(DistanceAtBodyPoint(s, {0.0, 0.0, 0.1}), 0.02, kTol);
  EXPECT_NEAR(DistanceAtBodyPoint(s, {0.0, 0.08, 0.0}), 0.03, kTol);
  EXPECT_NEAR(DistanceAtBodyPoint(s, {0.08, 0.0, 0.12}), 0.05, kTol);  // rim (0.03, 0.04)
  EXPECT_NEAR(DistanceAtBodyPoint(s, {0.0, 0.0, 0.0}), -0.05, kTol);
}

TEST(BoundingBox, ContainsSurfacePointsOfEveryKind) {
  for (ShapeKind kind :
       {ShapeKind::kSphere, ShapeKind::kBox, ShapeKind::kCapsule, ShapeKind::kCylinder}) {
    const Shape s = Rotated(kind);
    auto [lo, hi] = BoundingBox_W(s);
    // Walk rays from the centre to the surface (SDF = 0) and check they stay inside.
    for (int t = 0; t < 200; ++t) {
      const Eigen::Vector3d dir =
          Eigen::Vector3d(std::sin(t * 1.3), std::cos(t * 2.1), std::sin(t * 0.7 + 1)).normalized();
      double r = 0;
      while (SignedDistance(s, s.p_W + r * dir) < 0) r += 1e-4;
      const Eigen::Vector3d p = s.p_W + r * dir;
      EXPECT_TRUE((p.array() >= lo.array() - 1e-3).all() && (p.array() <= hi.array() + 1e-3).all())
          << ToString(kind);
    }
  }
}

TEST(ValidateShape, RejectsNegativeConductivityWithItsLocation) {
  Shape s = Rotated(ShapeKind::kSphere);
  s.conductivity = -2;
  s.where = {"scene.toml", 7, 3};
  try {
    ValidateShape(s);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("scene.toml:7:3:"));
    EXPECT_THAT(e.what(), HasSubstr("conductivity = -2"));
  }
}

TEST(ValidateShape, RejectsANonRotation) {
  Shape s = Rotated(ShapeKind::kBox);
  s.R_WB(0, 0) = 2;
  EXPECT_THROW(ValidateShape(s), InputError);
}

TEST(ParseShapeKind, RoundTripsAndListsTheNames) {
  EXPECT_EQ(ParseShapeKind("capsule"), ShapeKind::kCapsule);
  try {
    ParseShapeKind("cone");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("sphere, box, capsule, cylinder"));
  }
}

}  // namespace
}  // namespace shoal::field
