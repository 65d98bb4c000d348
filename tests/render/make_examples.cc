// Writes the example pictures of docs/rendering.md and the README into the folder given as
// the first argument (default docs/img):
//   field_map_phi.png   phi of two dipoles at z = 0.15 m with an AUV, two obstacles, E arrows
//   scene_view.png      the same setup in 3D with two semi-transparent phi slices
//   time_series.png     x of four logistic-map devices in lanes with event markers
// Run from the repository root: build-*/tests/render/shoal_render_examples docs/img
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "render/field_map.h"
#include "render/png_io.h"
#include "render/scene_view.h"
#include "render/time_series_plot.h"

using namespace shoal::render;

namespace {

// phi of two current dipoles in an unbounded medium (sigma = 0.05 S/m, I = 10 mA), sampled
// at the cell centres of a 100 x 50 x 30 grid over a 1 x 0.5 x 0.3 m tank.
ScalarField3D TwoDipoles() {
  ScalarField3D f{100, 50, 30, 0, 0, 0, 0.01, 0.01, 0.01, {}};
  f.values.resize(100 * 50 * 30);
  const double k = 0.01 / (4 * std::numbers::pi * 0.05);
  auto inv_r = [](double x, double y, double z, double ex, double ey, double ez) {
    return 1.0 / std::sqrt((x - ex) * (x - ex) + (y - ey) * (y - ey) + (z - ez) * (z - ez) + 1e-4);
  };
  for (int kz = 0; kz < 30; ++kz)
    for (int j = 0; j < 50; ++j)
      for (int i = 0; i < 100; ++i) {
        const double x = (i + 0.5) * 0.01, y = (j + 0.5) * 0.01, z = (kz + 0.5) * 0.01;
        f.values[static_cast<size_t>(i + 100 * (j + 50 * kz))] =
            k * (inv_r(x, y, z, 0.27, 0.25, 0.15) - inv_r(x, y, z, 0.43, 0.25, 0.15) +
                 0.5 * inv_r(x, y, z, 0.7, 0.31, 0.15) - 0.5 * inv_r(x, y, z, 0.7, 0.19, 0.15));
      }
  return f;
}

Scene3D Setup() {
  Scene3D s;
  s.name = "two_dipoles";
  s.time = 1.25;
  s.tank_hi = {1.0, 0.5, 0.3};
  Body3D d1;
  d1.name = "D1";
  d1.shape = ShapeKind::kCapsule;
  d1.p_W = {0.35, 0.25, 0.15};
  d1.radius = 0.025;
  d1.half_length = 0.09;
  Body3D d2 = d1;
  d2.name = "D2";
  d2.p_W = {0.7, 0.25, 0.15};
  d2.R_WB = {0, -1, 0, 1, 0, 0, 0, 0, 1};  // turned 90 degrees about z
  Body3D rock;
  rock.name = "rock";
  rock.kind = BodyKind::kObstacle;
  rock.p_W = {0.53, 0.4, 0.1};
  rock.half_extents = {0.05, 0.035, 0.1};
  const double c = std::cos(0.5), sn = std::sin(0.5);
  rock.R_WB = {c, -sn, 0, sn, c, 0, 0, 0, 1};
  Body3D ball;
  ball.name = "ball";
  ball.kind = BodyKind::kObstacle;
  ball.shape = ShapeKind::kSphere;
  ball.p_W = {0.87, 0.11, 0.16};
  ball.radius = 0.06;
  s.bodies = {d1, d2, rock, ball};
  // D1 emits through its end electrodes and senses with a receiver pair between them.
  s.electrodes = {{{0.27, 0.25, 0.15}, +1, "D1"}, {{0.43, 0.25, 0.15}, -1, "D1"},
                  {{0.32, 0.25, 0.15}, +1, "D1", ElectrodeRole::kReceiver},
                  {{0.38, 0.25, 0.15}, -1, "D1", ElectrodeRole::kReceiver},
                  {{0.7, 0.31, 0.15}, +1, "D2"}, {{0.7, 0.19, 0.15}, -1, "D2"}};
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "docs/img";
  Renderer r;
  const PngEncodeOptions small{9};
  const ScalarField3D f = TwoDipoles();
  const Scene3D scene = Setup();

  FieldMapOptions o;
  o.width = 740;  // height automatic: as tall as the map needs
  o.arrows = true;
  o.subtitle = "slice z = 0.150 m, two dipoles (I = 10 mA, σ = 0.05 S/m)";
  const SliceScene slice = MakeSliceScene(scene, SliceAxis::kZ, 0.15, 0.02);
  WritePng(dir + "/field_map_phi.png", RenderFieldMap(r, ExtractSlice(f, SliceAxis::kZ, 0.15), slice, o),
           FieldMapMetadata(slice, o), small);

  SceneViewOptions v;
  v.frame = {900, 560, "two_dipoles — setup with φ slices z = 0.15 m and y = 0.45 m", ""};
  WritePng(dir + "/scene_view.png",
           RenderSceneView(r, scene,
                           {{ExtractSlice(f, SliceAxis::kZ, 0.15), SliceAxis::kZ, 0.15},
                            {ExtractSlice(f, SliceAxis::kY, 0.45), SliceAxis::kY, 0.45}},
                           v),
           MakePngMetadata(scene.name, scene.time, "phi"), small);

  // Four devices running the transformed logistic map x' = x(2 - a x - a)... shown here as the
  // plain logistic map a x (1 - x) at a = 3.1 + 0.2 i, switched on one after another.
  std::vector<TimeSeries> series;
  for (int d = 0; d < 4; ++d) {
    TimeSeries s{"D" + std::to_string(d + 1), {}, {}};
    double x = 0.1;
    const double a = 3.1 + 0.2 * d;
    for (int n = 0; n < 160; ++n) {
      const double t = n * 0.0125;
      if (t >= 0.25 * d) x = a * x * (1 - x);
      s.t.push_back(t);
      s.y.push_back(t >= 0.25 * d ? x : 0.0);
    }
    series.push_back(s);
  }
  TimeSeriesPlotOptions t;
  t.frame = {900, 520, "x of four devices (logistic map, α = 3.1 … 3.7)", "one lane per device"};
  t.unit = "map units";
  WritePng(dir + "/time_series.png",
           RenderTimeSeriesPlot(r, series, {{0.25, "D2 on"}, {0.5, "D3 on"}, {0.75, "D4 on"}, {1.2, "mirror on"}}, t),
           MakePngMetadata("examples", 2.0, "x"), small);
  std::printf("wrote %s/field_map_phi.png, scene_view.png, time_series.png\n", dir.c_str());
  return 0;
}
