// `shoal run SCENE -o OUT`: simulates a scene and writes the output folder
// (engine/run_output.h): the CSVs streamed while it runs, the fields of the map times as VTK,
// then summary.json, then the pictures (field maps at the start, the end and the scene's
// field_map times, and the scene's plots). Primary results are written before any picture: a
// picture that fails is a warning and an entry in summary.json, never a loss.
//
// Exit codes: 0 complete, 2 bad input, 3 numerical failure, 130 / 143 interrupted by SIGINT /
// SIGTERM at any moment (everything recorded up to then is written, RUN_INCOMPLETE stays and
// summary.json says "interrupted").
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <string>

#include "common/error.h"
#include "common/number_format.h"
#include "engine/run_observer.h"
#include "engine/run_output.h"
#include "engine/simulation.h"
#include "render/color_range.h"
#include "render/field_map.h"
#include "render/renderer.h"
#include "render/scalar_field.h"
#include "render/slice_scene.h"
#include "render/time_series_plot.h"
#include "tools/batch/progress.h"
#include "tools/command_registry.h"
#include "tools/render_bridge.h"
#include "tools/scene_args.h"

namespace shoal::tools {
namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};

extern "C" void OnSignal(int sig) {
  g_signal.store(sig);
  g_stop.store(true);
}

using engine::FieldSnapshot;
using Clock = std::chrono::steady_clock;

double Since(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }

render::Quantity ToRenderQuantity(engine::FieldQuantity q) {
  return q == engine::FieldQuantity::kPotential        ? render::Quantity::kPotential
         : q == engine::FieldQuantity::kFieldMagnitude ? render::Quantity::kFieldMagnitude
                                                       : render::Quantity::kCurrentDensity;
}

// One picture to draw after the run: a copy of what it shows, and the maps it shares a colour
// range with (same quantity, same device's unit drive or the superposed drive, same drive
// kind).
struct PendingMap {
  std::string file;
  FrameSlice slice;
  render::FieldMapOptions options;
  std::string range_group;
  bool explicit_range = false;  // the field_map gave vmin / vmax
};

// Watches the run: saves each snapshot's fields into the folder, keeps what the maps need, and
// shows progress (a line redrawn on a terminal, a line every ~10 s in a log).
class RunWatcher : public engine::RunObserver {
 public:
  RunWatcher(const engine::SceneSpec& scene, engine::RunFolder* folder, bool render, bool progress)
      : scene_(scene), folder_(folder), render_(render), progress_(progress),
        tty_(isatty(STDERR_FILENO)) {}

  void OnFieldSnapshot(const FieldSnapshot& s) override {
    if (save_fields_) {
      try {
        folder_->SaveSnapshot(s);
      } catch (const std::exception& e) {
        warnings_.push_back(std::string("fields at t = ") + FormatShortest(s.time) +
                            " s not saved: " + e.what() + "; field saving disabled for this run");
        save_fields_ = false;
      }
    }
    if (!render_ || !s.fields) return;
    try {
      if (s.reason == "field_map") {
        for (const engine::FieldMapSpec& m : scene_.output.field_maps) {
          for (double t : m.times) {
            if (t <= s.time + 1e-12 && t > s.time - scene_.simulation.dt - 1e-12) Keep(s, &m);
          }
        }
      } else {
        Keep(s, nullptr);
      }
    } catch (const std::exception& e) {
      warnings_.push_back(std::string("field map at t = ") + FormatShortest(s.time) +
                          " s not prepared: " + e.what());
    }
  }

  void OnProgress(const engine::ProgressInfo& p) override {
    if (!progress_ || p.wall_seconds < 2.0) return;
    const double frac = p.duration > 0 ? p.sim_time / p.duration : 0.0;
    const double eta = frac > 0 ? p.wall_seconds * (1 - frac) / frac : 0.0;
    if (tty_) {
      std::fprintf(stderr, "\r  t = %.3f / %.3f s (%3.0f%%), %ld field solves, %s wall, ETA %s   ",
                   p.sim_time, p.duration, 100.0 * frac, p.resolves,
                   batch::FormatDuration(p.wall_seconds).c_str(), batch::FormatDuration(eta).c_str());
      printed_ = true;
    } else if (p.wall_seconds - last_line_ >= 10.0) {
      last_line_ = p.wall_seconds;
      std::fprintf(stderr, "shoal run: t = %.3f / %.3f s (%.0f%%), %ld field solves, %s wall, "
                   "ETA %s\n", p.sim_time, p.duration, 100.0 * frac, p.resolves,
                   batch::FormatDuration(p.wall_seconds).c_str(), batch::FormatDuration(eta).c_str());
    }
    std::fflush(stderr);
  }

  void EndProgress() {
    if (printed_) std::fprintf(stderr, "\n");
    printed_ = false;
  }

  std::vector<PendingMap>& maps() { return maps_; }
  std::vector<std::string>& warnings() { return warnings_; }

 private:
  void Keep(const FieldSnapshot& s, const engine::FieldMapSpec* spec) {
    // A map of one device's unit drive replaces the superposed field.
    FieldSnapshot chosen = s;
    if (spec && !spec->device.empty()) {
      chosen.fields = nullptr;
      for (const auto& [name, f] : s.unit_fields) {
        if (name == spec->device) chosen.fields = f;
      }
    }
    if (!chosen.fields) return;
    const render::Quantity rq = ToRenderQuantity(spec ? spec->quantity : engine::FieldQuantity::kPotential);
    render::SliceAxis axis = render::SliceAxis::kZ;
    double coordinate = 0.0;
    if (spec && !s.grid->is_2d()) {
      axis = spec->slice_axis == 'x'   ? render::SliceAxis::kX
             : spec->slice_axis == 'y' ? render::SliceAxis::kY
                                       : render::SliceAxis::kZ;
      coordinate = spec->slice_position;
    }
    PendingMap m;
    m.slice = SliceFrame(CaptureFrame(scene_, chosen, rq), axis, coordinate);
    if (spec) {
      m.options.width = spec->width;
      m.options.isolines = spec->isolines;
      if (spec->vmin && spec->vmax) {
        m.options.vmin = *spec->vmin;
        m.options.vmax = *spec->vmax;
        m.explicit_range = true;
      }
    }
    m.options.quantity = rq;
    const bool unit = spec && !spec->device.empty();
    m.options.unit_current = unit;
    if (chosen.full_scale_drive && !unit) {
      m.options.caption = "all emitters silent at this instant: each shown at its full-scale "
                          "DAC drive";
    }
    m.range_group = std::string(render::ToString(rq)) + "|" + (unit ? spec->device : "") + "|" +
                    (chosen.full_scale_drive && !unit ? "full-scale" : "drive");
    // The name says what is shown, in full (no length cut): reason, time, quantity, device,
    // slice; a repeat gets a counter.
    std::string name = spec ? "field_t" : "field_" + s.reason + "_t";
    name += FormatShortest(s.time);
    if (spec) {
      name += "_" + std::string(engine::ToString(spec->quantity));
      if (!spec->device.empty()) name += "_" + spec->device;
      if (!s.grid->is_2d()) name += std::string("_") + spec->slice_axis + FormatShortest(coordinate);
    }
    std::string file = name + ".png";
    for (int k = 2; std::any_of(maps_.begin(), maps_.end(),
                                [&](const PendingMap& p) { return p.file == file; });
         ++k) {
      file = name + "_" + std::to_string(k) + ".png";
    }
    m.file = file;
    maps_.push_back(std::move(m));
  }

  const engine::SceneSpec& scene_;
  engine::RunFolder* folder_;
  bool render_, progress_, tty_;
  bool save_fields_ = true;
  bool printed_ = false;
  double last_line_ = 0.0;
  std::vector<PendingMap> maps_;
  std::vector<std::string> warnings_;
};

// The scene's [[output.plot]] entries as PNG time series; each plot that fails is noted.
void WritePlots(const engine::SceneSpec& scene, const engine::RunResult& r,
                const std::filesystem::path& dir, render::Renderer& renderer,
                engine::SummaryNotes* notes) {
  for (const engine::PlotSpec& p : scene.output.plots) {
    if (g_stop.load()) return;
    const std::string file = p.name + ".png";
    try {
      std::vector<render::TimeSeries> series;
      for (size_t i = 0; i < r.devices.size(); ++i) {
        const engine::DeviceRecord& d = r.devices[i];
        if (!p.devices.empty() &&
            std::find(p.devices.begin(), p.devices.end(), d.name) == p.devices.end())
          continue;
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
      o.unit = p.quantity == engine::TraceQuantity::kImpedance ? "Ohm"
               : p.quantity == engine::TraceQuantity::kRatio   ? ""
                                                               : "map units";
      const render::Image img = render::RenderTimeSeriesPlot(renderer, series, events, o);
      render::WritePng(dir / file, img,
                       render::MakePngMetadata(scene.source, scene.simulation.duration, o.quantity));
      notes->figures.push_back(file);
    } catch (const std::exception& e) {
      notes->figure_errors.push_back(file + ": " + e.what());
    }
  }
}

// The field maps kept during the run, each group of maps on one colour range (unless the scene
// gave the map its own vmin / vmax).
void WriteMaps(const engine::SceneSpec& scene, std::vector<PendingMap>& maps,
               const std::filesystem::path& dir, render::Renderer& renderer,
               engine::SummaryNotes* notes) {
  std::map<std::string, std::vector<PendingMap*>> groups;
  for (PendingMap& m : maps) {
    if (!m.explicit_range) groups[m.range_group].push_back(&m);
  }
  for (auto& [key, members] : groups) {
    std::vector<const render::ScalarField2D*> fields;
    for (const PendingMap* m : members) fields.push_back(&m->slice.field);
    try {
      const render::ColorScale common =
          render::CommonMapColorScale(fields, members.front()->options.quantity);
      for (PendingMap* m : members) m->options.color_scale = common;
    } catch (const std::exception&) {
      // No finite value to fit (e.g. a zero field): each map falls back to its own range.
    }
  }
  for (PendingMap& m : maps) {
    if (g_stop.load()) return;
    try {
      render::WriteFieldMapPng(renderer, dir / m.file, m.slice.field, m.slice.overlay, m.options);
      notes->figures.push_back(m.file);
    } catch (const std::exception& e) {
      notes->figure_errors.push_back(m.file + ": " + e.what());
    }
  }
  (void)scene;
}

struct RunArgs {
  std::string scene;
  std::string out;
  std::string coupling;   // empty: the scene's field.coupling
  std::string reduction;  // empty: the scene's field.reduction
  std::vector<std::string> sets;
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
  // Handlers stay installed until the process exits: a signal while the outputs are written
  // or the pictures drawn ends the run as interrupted, never kills it half-way.
  g_stop = false;
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);

  engine::RunOptions options;
  if (!(a.substep > 0 && a.substep <= 0.1)) {
    throw InputError("--physics-substep: " + std::to_string(a.substep) + "; must be in (0, 0.1] s");
  }
  options.physics_substep = a.substep;
  options.stop_requested = &g_stop;

  engine::SceneSpec scene = LoadSceneWithSets(a.scene, a.sets);
  ApplyCouplingOverrides(a, &scene);
  const std::filesystem::path dir(a.out);
  auto t_io = Clock::now();
  engine::RunFolder folder(dir, scene);
  const double begin_io = Since(t_io);

  RunWatcher watcher(scene, &folder, !a.no_render, !a.quiet);
  engine::SimulationOptions so;
  so.keep_rows = false;  // rows stream into the folder
  engine::Simulation sim(scene, options, so);
  sim.AddSink(&folder);
  sim.Run(&watcher);
  watcher.EndProgress();

  engine::RunResult result = sim.result();
  result.times.io += begin_io;
  engine::SummaryNotes notes;
  notes.warnings = watcher.warnings();
  // Primary results first: the CSVs and the field series, then an honest summary.
  result.times.io += folder.CommitData();
  result.times.io += folder.WriteSummary(options, result, notes);

  // Pictures, each on its own: a failure is noted, a signal stops them.
  if (!a.no_render && result.status == engine::RunStatus::kComplete && !g_stop.load() &&
      (!watcher.maps().empty() || !scene.output.plots.empty())) {
    auto t_r = Clock::now();
    try {
      render::Renderer renderer;
      WriteMaps(scene, watcher.maps(), dir, renderer, &notes);
      WritePlots(scene, result, dir, renderer, &notes);
    } catch (const std::exception& e) {
      notes.figure_errors.push_back(std::string("renderer: ") + e.what());
    }
    result.times.render += Since(t_r);
    for (const std::string& e : notes.figure_errors) {
      std::fprintf(stderr, "shoal run: warning: figure not written: %s\n", e.c_str());
      notes.warnings.push_back("figure not written: " + e);
    }
  }
  for (const std::string& w : watcher.warnings()) {
    std::fprintf(stderr, "shoal run: warning: %s\n", w.c_str());
  }
  notes.interrupted_after_run = result.status == engine::RunStatus::kComplete && g_stop.load();
  if (notes.interrupted_after_run) {
    result.message = "interrupted by a signal after the simulation completed (t = " +
                     FormatShortest(result.sim_time) + " s); pictures may be missing";
  }
  folder.WriteSummary(options, result, notes);
  const bool interrupted = result.status == engine::RunStatus::kInterrupted || notes.interrupted_after_run;
  if (result.status == engine::RunStatus::kComplete && !interrupted) folder.MarkComplete();

  if (interrupted) {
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
                 "shoal run: %s: %.3f s simulated in %.2f s wall (%ld field solves, %zu "
                 "pictures); outputs in %s\n",
                 scene.source.c_str(), result.sim_time, result.times.total, result.field.resolves,
                 notes.figures.size(), dir.c_str());
  }
  return 0;
}

CommandRegistrar reg("run", "Simulate a scene; write traces, couplings, bodies, fields, summary and pictures to a folder",
                     [](CLI::App& sub) -> CommandRun {
                       auto args = std::make_shared<RunArgs>();
                       sub.add_option("scene", args->scene, "Scene file (TOML)")->required();
                       sub.add_option("-o,--output", args->out, "Output folder")->required();
                       sub.add_option("--set", args->sets, kSetHelp);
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
