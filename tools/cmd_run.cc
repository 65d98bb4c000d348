// `shoal run SCENE -o OUT`: simulates a scene and writes the output folder
// (engine/run_output.h), field maps at the start, the end and the scene's field_map times,
// and the scene's plots. Exit codes: 0 complete, 2 bad input, 3 numerical failure,
// 130 / 143 interrupted by SIGINT / SIGTERM (outputs kept, marked incomplete).
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>

#include "common/error.h"
#include "engine/run_observer.h"
#include "engine/run_output.h"
#include "engine/scene_loader.h"
#include "engine/simulation.h"
#include "render/field_map.h"
#include "render/renderer.h"
#include "render/scalar_field.h"
#include "render/slice_scene.h"
#include "render/time_series_plot.h"
#include "tools/command_registry.h"
#include "tools/render_bridge.h"

namespace shoal::tools {
namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};

extern "C" void OnSignal(int sig) {
  g_signal.store(sig);
  g_stop.store(true);
}

using engine::FieldSnapshot;

// Renders field maps from engine snapshots; counts what it wrote.
class MapRenderer : public engine::RunObserver {
 public:
  MapRenderer(const engine::SceneSpec& scene, std::filesystem::path dir, bool render, bool progress)
      : scene_(scene), dir_(std::move(dir)), render_(render), progress_(progress) {}

  // A picture that cannot be drawn (no OSMesa, bad slice) must not lose the simulation: warn
  // once and stop rendering.
  void OnFieldSnapshot(const FieldSnapshot& s) override {
    if (!render_) return;
    try {
      if (!renderer_) renderer_ = std::make_unique<render::Renderer>();
      if (s.reason == "field_map") {
        for (const engine::FieldMapSpec& m : scene_.output.field_maps) {
          for (double t : m.times) {
            if (t <= s.time + 1e-12 && t > s.time - scene_.simulation.dt - 1e-12) Write(s, &m);
          }
        }
      } else {
        Write(s, nullptr);
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "shoal run: warning: field map at t = %.4f s not written: %s; "
                   "rendering disabled for this run\n", s.time, e.what());
      render_ = false;
    }
  }

  void OnProgress(const engine::ProgressInfo& p) override {
    if (!progress_ || p.wall_seconds < 2.0) return;
    std::fprintf(stderr, "\r  t = %.3f / %.3f s (%3.0f%%), %ld field solves, %.1f s wall   ",
                 p.sim_time, p.duration, 100.0 * p.sim_time / p.duration, p.resolves,
                 p.wall_seconds);
    std::fflush(stderr);
    printed_ = true;
  }

  void EndProgress() {
    if (printed_) std::fprintf(stderr, "\n");
  }
  int maps() const { return maps_; }

 private:
  void Write(const FieldSnapshot& s, const engine::FieldMapSpec* spec) {
    // A map of one device's unit drive replaces the superposed field.
    FieldSnapshot chosen = s;
    if (spec && !spec->device.empty()) {
      chosen.fields = nullptr;
      for (const auto& [name, f] : s.unit_fields) {
        if (name == spec->device) chosen.fields = f;
      }
    }
    if (!chosen.fields) return;
    const engine::FieldQuantity q = spec ? spec->quantity : engine::FieldQuantity::kPotential;
    const render::Quantity rq =
        q == engine::FieldQuantity::kPotential        ? render::Quantity::kPotential
        : q == engine::FieldQuantity::kFieldMagnitude ? render::Quantity::kFieldMagnitude
                                                      : render::Quantity::kCurrentDensity;
    render::SliceAxis axis = render::SliceAxis::kZ;
    double coordinate = 0.0;
    if (spec && !s.grid->is_2d()) {
      axis = spec->slice_axis == 'x'   ? render::SliceAxis::kX
             : spec->slice_axis == 'y' ? render::SliceAxis::kY
                                       : render::SliceAxis::kZ;
      coordinate = spec->slice_position;
    }
    const FrameSlice slice = SliceFrame(CaptureFrame(scene_, chosen, rq), axis, coordinate);
    render::FieldMapOptions o;
    if (spec) {
      o.width = spec->width;
      o.height = std::max(150, static_cast<int>(spec->width * 0.75));
      o.isolines = spec->isolines;
    }
    o.quantity = rq;
    char name[96];
    std::snprintf(name, sizeof name, "field_%s_t%.4f%s%s.png", s.reason.c_str(), s.time,
                  spec && !spec->device.empty() ? "_" : "",
                  spec ? spec->device.c_str() : "");
    render::WriteFieldMapPng(*renderer_, dir_ / name, slice.field, slice.overlay, o);
    ++maps_;
  }

  const engine::SceneSpec& scene_;
  std::filesystem::path dir_;
  bool render_, progress_;
  bool printed_ = false;
  int maps_ = 0;
  std::unique_ptr<render::Renderer> renderer_;
};

// The scene's [[output.plot]] entries as PNG time series.
void WritePlots(const engine::SceneSpec& scene, const engine::RunResult& r,
                const std::filesystem::path& dir) {
  if (scene.output.plots.empty()) return;
  render::Renderer renderer;
  for (const engine::PlotSpec& p : scene.output.plots) {
    std::vector<render::TimeSeries> series;
    for (size_t i = 0; i < r.devices.size(); ++i) {
      const engine::DeviceRecord& d = r.devices[i];
      if (!p.devices.empty() && std::find(p.devices.begin(), p.devices.end(), d.name) == p.devices.end()) continue;
      const size_t lane = series.size();
      const double offset = lane < p.offsets.size() ? p.offsets[lane] : 0.0;
      render::TimeSeries s;
      s.label = d.name;
      const double to = p.to.value_or(scene.simulation.duration);
      for (size_t k = 0; k < d.tick_time.size(); ++k) {
        const double t = d.tick_time[k];
        if (t < p.from || t > to) continue;
        double y = 0;
        switch (p.quantity) {
          case engine::TraceQuantity::kX: y = d.x.empty() ? 0 : d.x[k]; break;
          case engine::TraceQuantity::kEmitted: y = d.emitted.empty() ? 0 : d.emitted[k]; break;
          case engine::TraceQuantity::kReceived: y = d.received.empty() ? 0 : d.received[k]; break;
          case engine::TraceQuantity::kCompensated:
            y = d.received.empty() ? 0 : d.received[k] - d.k1_positive * d.emitted[k];
            if (!d.emitted.empty() && d.emitted[k] < 0) y = d.received[k] - d.k1_negative * d.emitted[k];
            break;
          case engine::TraceQuantity::kImpedance: y = d.impedance.empty() ? 0 : d.impedance[k]; break;
          case engine::TraceQuantity::kRatio:
            y = (d.emitted.empty() || d.emitted[k] == 0) ? std::numeric_limits<double>::quiet_NaN()
                                                          : d.received[k] / d.emitted[k];
            break;
        }
        s.t.push_back(t);
        s.y.push_back(y + offset);
      }
      if (!s.t.empty()) series.push_back(std::move(s));
    }
    if (series.empty()) continue;
    std::vector<render::PlotEvent> events;
    for (const engine::EventSpec& e : scene.events) {
      events.push_back({e.time, std::string(engine::ToString(e.action)) + " " + e.target});
    }
    render::TimeSeriesPlotOptions o;
    o.frame.title = p.name;
    o.quantity = std::string(engine::ToString(p.quantity));
    const render::Image img = render::RenderTimeSeriesPlot(renderer, series, events, o);
    render::WritePng(dir / (p.name + ".png"), img,
                     render::MakePngMetadata(scene.source, scene.simulation.duration, o.quantity));
  }
}

struct RunArgs {
  std::string scene;
  std::string out;
  std::string coupling;   // empty: the scene's field.coupling
  std::string reduction;  // empty: the scene's field.reduction
  bool no_render = false;
  bool quiet = false;
  double substep = 2e-3;
};

// --coupling / --reduction override the scene's field.coupling / field.reduction (the resolved
// scene and summary.json then record the values actually run). Says so on stderr.
void ApplyCouplingOverrides(const RunArgs& a, engine::SceneSpec* scene) {
  engine::FieldSpec& f = scene->field;
  if (!a.coupling.empty()) {
    const engine::CouplingModel m = engine::ParseCouplingModel(a.coupling, "--coupling");
    std::fprintf(stderr,
                 "shoal run: --coupling %s overrides the scene's field.coupling = \"%s\"\n",
                 a.coupling.c_str(), std::string(engine::ToString(f.coupling)).c_str());
    f.coupling = m;
  }
  if (!a.reduction.empty()) {
    const engine::PerDipoleReduction r = engine::ParsePerDipoleReduction(a.reduction, "--reduction");
    if (f.coupling != engine::CouplingModel::kPerDipole) {
      throw InputError("--reduction " + a.reduction +
                       ": applies to coupling \"per-dipole\" only (coupling is \"" +
                       std::string(engine::ToString(f.coupling)) + "\")");
    }
    std::fprintf(stderr,
                 "shoal run: --reduction %s overrides the scene's field.reduction = \"%s\"\n",
                 a.reduction.c_str(), std::string(engine::ToString(f.reduction)).c_str());
    f.reduction = r;
  }
}

int RunCommand(const RunArgs& a) {
  using Clock = std::chrono::steady_clock;
  engine::RunOptions options;
  if (!(a.substep > 0 && a.substep <= 0.1)) {
    throw InputError("--physics-substep: " + std::to_string(a.substep) + "; must be in (0, 0.1] s");
  }
  options.physics_substep = a.substep;
  options.stop_requested = &g_stop;

  engine::SceneSpec scene = engine::LoadScene(a.scene);
  ApplyCouplingOverrides(a, &scene);
  const std::filesystem::path dir(a.out);
  auto t_io = Clock::now();
  engine::BeginRunOutput(dir, scene);
  const double begin_io = std::chrono::duration<double>(Clock::now() - t_io).count();

  g_stop = false;
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  MapRenderer observer(scene, dir, !a.no_render, !a.quiet && isatty(STDERR_FILENO));
  engine::Simulation sim(scene, options);
  sim.Run(&observer);
  observer.EndProgress();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);

  engine::RunResult result = sim.result();
  result.times.io += begin_io;
  if (!a.no_render && result.status == engine::RunStatus::kComplete) {
    auto t_r = Clock::now();
    WritePlots(scene, result, dir);
    result.times.render += std::chrono::duration<double>(Clock::now() - t_r).count();
  }
  engine::FinishRunOutput(dir, scene, options, &result);

  if (result.status == engine::RunStatus::kInterrupted) {
    std::fprintf(stderr, "shoal run: %s; outputs in %s are marked incomplete\n",
                 result.message.c_str(), dir.c_str());
    return g_signal.load() == SIGTERM ? 143 : 130;
  }
  if (result.status == engine::RunStatus::kFailed) {
    std::fprintf(stderr, "shoal run: %s: %s\nshoal run: outputs so far are in %s, marked incomplete\n",
                 result.exit_code == 3 ? "numerical failure" : "error", result.message.c_str(),
                 dir.c_str());
    return result.exit_code;
  }
  if (!a.quiet) {
    std::fprintf(stderr,
                 "shoal run: %s: %.3f s simulated in %.2f s wall (%ld field solves, %d maps); "
                 "outputs in %s\n",
                 scene.source.c_str(), result.sim_time, result.times.total, result.field.resolves,
                 observer.maps(), dir.c_str());
  }
  return 0;
}

CommandRegistrar reg("run", "Simulate a scene; write traces, summary and field maps to a folder",
                     [](CLI::App& sub) -> CommandRun {
                       auto args = std::make_shared<RunArgs>();
                       sub.add_option("scene", args->scene, "Scene file (TOML)")->required();
                       sub.add_option("-o,--output", args->out, "Output folder")->required();
                       sub.add_option("--coupling", args->coupling,
                                      "override field.coupling: hardware (full chain), matrix "
                                      "(g_ij) or per-dipole (g^j)");
                       sub.add_option("--reduction", args->reduction,
                                      "override field.reduction: per-dipole g^j = mean or max of "
                                      "g_ij over receivers i != j");
                       sub.add_option("--physics-substep", args->substep,
                                      "longest Bullet substep [s] (default 0.002)");
                       sub.add_flag("--no-render", args->no_render, "skip PNG field maps and plots");
                       sub.add_flag("-q,--quiet", args->quiet, "no progress or final line");
                       return [args]() { return RunCommand(*args); };
                     });

}  // namespace
}  // namespace shoal::tools
