// Field maps per second for a 1024x768 map of a slice through a 100x50x30 cell-centred field
// (phi of two dipoles in a 1 x 0.5 x 0.3 m tank), with and without PNG encoding; plus PNG
// encoding alone, a bifurcation diagram of one million points and the 3D setup view.
#include <benchmark/benchmark.h>

#include <cmath>

#include "render/bifurcation_plot.h"
#include "render/field_map.h"
#include "render/png_io.h"
#include "render/scene_view.h"

namespace shoal::render {
namespace {

ScalarField3D DipoleField() {
  ScalarField3D f{100, 50, 30, 0, 0, 0, 0.01, 0.01, 0.01, {}};
  f.values.resize(100 * 50 * 30);
  auto inv_r = [](double x, double y, double z, double ex, double ey, double ez) {
    return 1.0 / std::sqrt((x - ex) * (x - ex) + (y - ey) * (y - ey) + (z - ez) * (z - ez) + 1e-4);
  };
  for (int k = 0; k < 30; ++k)
    for (int j = 0; j < 50; ++j)
      for (int i = 0; i < 100; ++i) {
        const double x = (i + 0.5) * 0.01, y = (j + 0.5) * 0.01, z = (k + 0.5) * 0.01;
        f.values[static_cast<size_t>(i + 100 * (j + 50 * k))] =
            0.01 / (4 * M_PI * 0.05) *
            (inv_r(x, y, z, 0.3, 0.25, 0.15) - inv_r(x, y, z, 0.4, 0.25, 0.15) +
             0.5 * inv_r(x, y, z, 0.7, 0.3, 0.15) - 0.5 * inv_r(x, y, z, 0.7, 0.2, 0.15));
      }
  return f;
}

Scene3D DipoleScene() {
  Scene3D s;
  s.name = "bench";
  s.tank_hi = {1.0, 0.5, 0.3};
  Body3D auv;
  auv.name = "D1";
  auv.shape = ShapeKind::kCapsule;
  auv.p_W = {0.35, 0.25, 0.15};
  auv.radius = 0.03;
  auv.half_length = 0.08;
  Body3D rock;
  rock.name = "rock";
  rock.kind = BodyKind::kObstacle;
  rock.p_W = {0.55, 0.38, 0.15};
  rock.half_extents = {0.05, 0.04, 0.1};
  s.bodies = {auv, rock};
  s.electrodes = {{{0.3, 0.25, 0.15}, +1, "D1"}, {{0.4, 0.25, 0.15}, -1, "D1"},
                  {{0.7, 0.3, 0.15}, +1, "D2"}, {{0.7, 0.2, 0.15}, -1, "D2"}};
  return s;
}

Renderer& SharedRenderer() {
  static Renderer* r = new Renderer();
  return *r;
}

void BM_FieldMapRender(benchmark::State& state) {
  const ScalarField3D f = DipoleField();
  const SliceScene scene = MakeSliceScene(DipoleScene(), SliceAxis::kZ, 0.15, 0.02);
  FieldMapOptions o;
  o.height = 768;  // the documented 1024 x 768 map (the default height is automatic)
  o.arrows = state.range(0) != 0;
  RenderFieldMap(SharedRenderer(), ExtractSlice(f, SliceAxis::kZ, 0.15), scene, o);  // warm-up
  for (auto _ : state) {
    Image img = RenderFieldMap(SharedRenderer(), ExtractSlice(f, SliceAxis::kZ, 0.15), scene, o);
    benchmark::DoNotOptimize(img.pixels.data());
  }
  state.counters["maps_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                    benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FieldMapRender)->Arg(0)->Arg(1)->ArgName("arrows")->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FieldMapEndToEnd(benchmark::State& state) {
  const ScalarField3D f = DipoleField();
  const SliceScene scene = MakeSliceScene(DipoleScene(), SliceAxis::kZ, 0.15, 0.02);
  FieldMapOptions o;
  o.height = 768;  // the documented 1024 x 768 map (the default height is automatic)
  const PngEncodeOptions png{static_cast<int>(state.range(0))};
  size_t bytes = 0;
  for (auto _ : state) {
    const Image img = RenderFieldMap(SharedRenderer(), ExtractSlice(f, SliceAxis::kZ, 0.15), scene, o);
    const std::string out = EncodePng(img, FieldMapMetadata(scene, o), png);
    bytes = out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["maps_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                    benchmark::Counter::kIsRate);
  state.counters["png_kB"] = static_cast<double>(bytes) / 1000.0;
}
BENCHMARK(BM_FieldMapEndToEnd)->Arg(1)->Arg(3)->Arg(6)->ArgName("zlib")->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PngEncode(benchmark::State& state) {
  const ScalarField3D f = DipoleField();
  const SliceScene scene = MakeSliceScene(DipoleScene(), SliceAxis::kZ, 0.15, 0.02);
  const Image img = RenderFieldMap(SharedRenderer(), ExtractSlice(f, SliceAxis::kZ, 0.15), scene, {});
  const PngEncodeOptions png{static_cast<int>(state.range(0))};
  for (auto _ : state) benchmark::DoNotOptimize(EncodePng(img, {}, png).size());
}
BENCHMARK(BM_PngEncode)->Arg(1)->Arg(3)->Arg(6)->ArgName("zlib")->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Bifurcation1M(benchmark::State& state) {
  std::vector<double> p(1'000'000), x(1'000'000);
  for (size_t i = 0; i < p.size(); ++i) {
    const double a = 2.8 + 1.2 * static_cast<double>(i / 1000) / 1000.0;
    p[i] = a;
    x[i] = std::fmod(static_cast<double>(i) * 0.618034, 1.0);
  }
  BifurcationPlotOptions o;
  for (auto _ : state) {
    Image img = RenderBifurcationPlot(SharedRenderer(), p, x, o);
    benchmark::DoNotOptimize(img.pixels.data());
  }
}
BENCHMARK(BM_Bifurcation1M)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SceneView(benchmark::State& state) {
  const ScalarField3D f = DipoleField();
  const std::vector<PlacedSlice> slices = {{ExtractSlice(f, SliceAxis::kZ, 0.15), SliceAxis::kZ, 0.15}};
  SceneViewOptions o;
  for (auto _ : state) {
    Image img = RenderSceneView(SharedRenderer(), DipoleScene(), slices, o);
    benchmark::DoNotOptimize(img.pixels.data());
  }
}
BENCHMARK(BM_SceneView)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ContextCreation(benchmark::State& state) {
  for (auto _ : state) {
    Renderer r;
    benchmark::DoNotOptimize(&r);
  }
}
BENCHMARK(BM_ContextCreation)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace
}  // namespace shoal::render

BENCHMARK_MAIN();
