#include "render/slice_scene.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "common/error.h"

namespace shoal::render {
namespace {

double PolygonArea(const std::vector<std::array<double, 2>>& p) {
  double a = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const auto& q = p[i];
    const auto& r = p[(i + 1) % p.size()];
    a += q[0] * r[1] - r[0] * q[1];
  }
  return 0.5 * std::fabs(a);
}

TEST(CrossSection, SphereCutIsCircleOfChordRadius) {
  Body3D b;
  b.shape = ShapeKind::kSphere;
  b.radius = 0.1;
  b.p_W = {0.5, 0.2, 0.15};
  const auto s = CrossSection(b, SliceAxis::kZ, 0.21, 256);  // 0.06 m from the centre
  ASSERT_TRUE(s.has_value());
  const double r = std::sqrt(0.1 * 0.1 - 0.06 * 0.06);  // = 0.08
  for (const auto& p : s->outline) EXPECT_NEAR(std::hypot(p[0] - 0.5, p[1] - 0.2), r, 1e-6);
}

TEST(CrossSection, RotatedBoxCutHasBoxArea) {
  Body3D b;
  b.shape = ShapeKind::kBox;
  b.half_extents = {0.1, 0.05, 0.2};
  const double c = std::cos(0.4), s = std::sin(0.4);
  b.R_WB = {c, -s, 0, s, c, 0, 0, 0, 1};  // rotation about z: section in z is a 0.2 x 0.1 rectangle
  const auto sec = CrossSection(b, SliceAxis::kZ, 0.05, 720);
  ASSERT_TRUE(sec.has_value());
  // A polygon inscribed with 720 rays misses only the corners' slivers: area error < 0.5 %.
  EXPECT_NEAR(PolygonArea(sec->outline), 0.2 * 0.1, 0.2 * 0.1 * 5e-3);
}

TEST(CrossSection, CapsuleAlongCutPlaneIsStadium) {
  Body3D b;
  b.shape = ShapeKind::kCapsule;
  b.radius = 0.03;
  b.half_length = 0.08;
  const auto s = CrossSection(b, SliceAxis::kZ, 0.0, 720);
  ASSERT_TRUE(s.has_value());
  const double area = 2 * 0.08 * 2 * 0.03 + std::numbers::pi * 0.03 * 0.03;
  EXPECT_NEAR(PolygonArea(s->outline), area, area * 5e-3);
}

TEST(CrossSection, PlaneMissingBodyGivesNothing) {
  Body3D b;
  b.shape = ShapeKind::kSphere;
  b.radius = 0.1;
  EXPECT_FALSE(CrossSection(b, SliceAxis::kY, 0.11).has_value());
}

TEST(MakeSliceScene, KeepsNearbyElectrodesAndRejectsPlaneOutsideTank) {
  Scene3D scene;
  scene.tank_lo = {0, 0, 0};
  scene.tank_hi = {1, 0.5, 0.3};
  scene.electrodes = {{{0.3, 0.2, 0.15}, +1, "D1"}, {{0.4, 0.2, 0.25}, -1, "D1"}};
  const SliceScene s = MakeSliceScene(scene, SliceAxis::kZ, 0.16, 0.02);
  ASSERT_EQ(s.electrodes.size(), 1u);
  EXPECT_DOUBLE_EQ(s.electrodes[0].position[0], 0.3);
  EXPECT_DOUBLE_EQ(s.tank_hi[1], 0.5);
  try {
    MakeSliceScene(scene, SliceAxis::kZ, 0.31, 0.01);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("outside the tank"));
  }
}

TEST(ValidateBody, RejectsNonRotationAndNonPositiveSize) {
  Body3D b;
  b.R_WB = {2, 0, 0, 0, 1, 0, 0, 0, 1};
  EXPECT_THROW(ValidateBody(b), InputError);
  Body3D s;
  s.shape = ShapeKind::kSphere;
  s.radius = -1;
  EXPECT_THROW(ValidateBody(s), InputError);
}

}  // namespace
}  // namespace shoal::render
