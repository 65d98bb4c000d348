// The coupled loop on the paper's Part 3 triangle (three devices 15 cm apart, alpha = 3.1,
// k2 = 0.7, k1 self-calibrated, 2 ms device steps) with D3 carried by an AUV that circles
// slowly, 10 s simulated: 2D 5 mm grid and 3D 1 cm grid. Counters: simulated seconds per wall
// second ("speed", goal >= 10 in 2D and >= 1 in 3D) and the wall seconds of each stage.
#include <benchmark/benchmark.h>

#include <string>

#include "engine/scene_loader.h"
#include "engine/simulation.h"

namespace {

std::string TriangleScene(int dimension, double cell, double duration, double resolve) {
  return R"(
[simulation]
duration = )" + std::to_string(duration) + R"(
dt = 0.02
seed = 6

[tank]
size = [0.6, 0.3, 0.3]
water_conductivity = 0.05

[field]
dimension = )" + std::to_string(dimension) + R"(
cell_size = )" + std::to_string(cell) + R"(
resolve_distance = )" + std::to_string(resolve) + R"(

[[auv]]
name = "A3"
shape = { kind = "capsule", radius = 0.006, length = 0.05 }
position = [0.03, 0.064952, 0.0]
motion = { kind = "circle", center = [0.0, 0.064952, 0.0], radius = 0.03, period = 20.0, orient = "path" }

[[device]]
name = "D1"
position = [-0.075, -0.064952, 0.0]
emitter = { plus = [0.0375, 0.01, 0.0], minus = [-0.0375, 0.01, 0.0] }
receiver = { plus = [0.0375, -0.01, 0.0], minus = [-0.0375, -0.01, 0.0] }
oscillator = { alpha = 3.1, x0 = 0.1, k2 = 0.7 }

[[device]]
name = "D2"
position = [0.075, -0.064952, 0.0]
emitter = { plus = [0.0375, 0.01, 0.0], minus = [-0.0375, 0.01, 0.0] }
receiver = { plus = [0.0375, -0.01, 0.0], minus = [-0.0375, -0.01, 0.0] }
oscillator = { alpha = 3.1, x0 = 0.1, k2 = 0.7 }
clock = { start_phase = 0.3, frequency_offset = 0.2 }

[[device]]
name = "D3"
body = "A3"
emitter = { plus = [0.0375, 0.012, 0.0], minus = [-0.0375, 0.012, 0.0] }
receiver = { plus = [0.0375, -0.012, 0.0], minus = [-0.0375, -0.012, 0.0] }
oscillator = { alpha = 3.1, x0 = 0.1, k2 = 0.7 }
clock = { start_phase = 0.6, frequency_offset = -0.2 }
)";
}

void RunTriangle(benchmark::State& state, int dimension, double cell, double resolve) {
  const double duration = 10.0;
  const shoal::engine::SceneSpec scene =
      shoal::engine::ParseScene(TriangleScene(dimension, cell, duration, resolve), "bench-triangle.toml");
  shoal::engine::RunResult r;
  for (auto _ : state) {
    shoal::engine::Simulation sim(scene, {});
    sim.Run(nullptr);
    r = sim.result();
    if (r.status != shoal::engine::RunStatus::kComplete) state.SkipWithError(r.message.c_str());
  }
  const auto& t = r.times;
  state.counters["sim_s"] = r.sim_time;
  state.counters["wall_s"] = t.total;
  state.counters["speed"] = r.sim_time / t.total;
  state.counters["physics_s"] = t.physics;
  state.counters["raster_s"] = t.rasterisation;
  state.counters["solve_s"] = t.solve;
  state.counters["osc_s"] = t.oscillators;
  state.counters["io_s"] = t.io;
  state.counters["resolves"] = static_cast<double>(r.field.resolves);
  state.counters["cells"] = static_cast<double>(r.field.grid_cells);
  long ticks = 0;
  for (const auto& d : r.devices) ticks += static_cast<long>(d.x.size());
  state.counters["device_ticks"] = static_cast<double>(ticks);
  state.SetLabel(r.field.solver + ": " + r.field.solver_reason);
}

// Re-solve tolerance 2 mm everywhere, and one cell (1 cm) for the 3D grid: with G interpolated
// linearly between solves the coupling error is second order in the motion between solves.
void BM_Triangle2D_5mm_resolve2mm(benchmark::State& s) { RunTriangle(s, 2, 0.005, 0.002); }
void BM_Triangle3D_1cm_resolve2mm(benchmark::State& s) { RunTriangle(s, 3, 0.01, 0.002); }
void BM_Triangle3D_1cm_resolve1cm(benchmark::State& s) { RunTriangle(s, 3, 0.01, 0.01); }
BENCHMARK(BM_Triangle2D_5mm_resolve2mm)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_Triangle3D_1cm_resolve2mm)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_Triangle3D_1cm_resolve1cm)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
