#include "render/scene_view.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.h"
#include "render/png_io.h"
#include "tests/render/test_support.h"

namespace shoal::render {
namespace {

using testing::FindPixels;
using testing::SharedRenderer;

Scene3D OneAuv() {
  Scene3D s;
  s.name = "view_test";
  s.tank_hi = {1.0, 0.5, 0.3};
  Body3D auv;
  auv.name = "D1";
  auv.shape = ShapeKind::kCapsule;
  auv.p_W = {0.5, 0.25, 0.15};
  auv.radius = 0.04;
  auv.half_length = 0.1;
  s.bodies = {auv};
  return s;
}

TEST(SceneView, ShowsLitBodyAndSlice) {
  SceneViewOptions o;
  o.frame.width = 480;
  o.frame.height = 320;
  ScalarField2D slice{20, 10, 0, 0, 0.05, 0.05, std::vector<double>(200, 1.0)};
  o.quantity = Quantity::kFieldMagnitude;
  const Image img = RenderSceneView(SharedRenderer(), OneAuv(), {{slice, SliceAxis::kZ, 0.05}}, o);
  // AUV orange (#f0b429) under lighting: red > green > blue, saturated.
  const auto auv = FindPixels(img, [](Rgba8 c) { return c.r > 150 && c.g > 80 && c.b < 60 && c.r > c.g; });
  EXPECT_GT(auv.count, 200);
  // Shading varies across the body: not one flat colour.
  int lo = 255, hi = 0;
  for (int y = auv.y0; y <= auv.y1; ++y)
    for (int x = auv.x0; x <= auv.x1; ++x) {
      const Rgba8 c = img.At(x, y);
      if (c.r > 150 && c.b < 60) {
        lo = std::min<int>(lo, c.g);
        hi = std::max<int>(hi, c.g);
      }
    }
  EXPECT_GT(hi - lo, 40);
}

TEST(SceneView, IsDeterministic) {
  SceneViewOptions o;
  o.frame.width = 400;
  o.frame.height = 300;
  const std::string a = EncodePng(RenderSceneView(SharedRenderer(), OneAuv(), {}, o));
  const std::string b = EncodePng(RenderSceneView(SharedRenderer(), OneAuv(), {}, o));
  EXPECT_EQ(a, b);
}

TEST(SceneView, BadCameraIsRejected) {
  SceneViewOptions o;
  o.elevation_deg = 95;
  EXPECT_THROW(RenderSceneView(SharedRenderer(), OneAuv(), {}, o), InputError);
  SceneViewOptions a;
  a.slice_alpha = 0;
  EXPECT_THROW(RenderSceneView(SharedRenderer(), OneAuv(), {}, a), InputError);
}

}  // namespace
}  // namespace shoal::render
