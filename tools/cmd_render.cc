// `shoal render OUT --at T -o map.png`: draws one picture of the field that the finished run in
// folder OUT saved at time T (OUT/fields/*.vti, engine/run_output.h), without simulating.
// `shoal render SCENE --at T -o map.png`: simulates the scene up to time T first.
// The picture: a field map of a slice (--slice axis=coordinate, world frame; 2D scenes: the
// sheet) or, with --view3d, the 3D view of the tank with that slice placed in it. Difference
// quantities (dphi, dE, dJ) need a scene: it is simulated twice, with and without its
// obstacles, and the map shows "with minus without". All options are checked before anything
// is simulated or read; bad input throws InputError naming the option (exit 2).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "common/error.h"
#include "engine/run_observer.h"
#include "engine/run_options.h"
#include "common/number_format.h"
#include "engine/saved_snapshot.h"
#include "engine/scene_loader.h"
#include "engine/simulation.h"
#include "field/vti_reader.h"
#include "render/field_map.h"
#include "render/png_io.h"
#include "render/renderer.h"
#include "render/scene_view.h"
#include "tools/command_registry.h"
#include "tools/render_bridge.h"
#include "tools/scene_args.h"

namespace shoal::tools {
namespace {

// Longest time `--at` accepts [s]: the scene format's limit on simulation.duration.
constexpr double kMaxTime = 3600.0;

struct RenderArgs {
  std::string scene;
  std::vector<std::string> sets;
  double at = 0.0;
  std::string slice;
  std::string quantity = "potential";
  std::string scale;
  bool isolines = false;
  bool arrows = false;
  bool view3d = false;
  int width = 1024;
  int height = 768;
  std::string output;
};

// --quantity names: render's own (phi, E, J, dphi, dE, dJ) plus spelled-out aliases.
render::Quantity ParseQuantityOption(const std::string& name) {
  struct Alias {
    std::string_view alias, name;
  };
  static constexpr Alias kAliases[] = {
      {"potential", "phi"}, {"field", "E"}, {"current", "J"},
      {"field_magnitude", "E"}, {"current_density", "J"},
      {"potential-diff", "dphi"}, {"field-diff", "dE"}, {"current-diff", "dJ"},
  };
  std::string_view n = name;
  for (const Alias& a : kAliases) {
    if (n == a.alias) n = a.name;
  }
  try {
    return render::ParseQuantity(n);
  } catch (const InputError&) {
    throw InputError(fmt::format(
        "--quantity = '{}'; must be one of potential|phi, field|field_magnitude|E, "
        "current|current_density|J, "
        "potential-diff|dphi, field-diff|dE, current-diff|dJ",
        name));
  }
}

bool IsDifference(render::Quantity q) {
  return q == render::Quantity::kPotentialDiff || q == render::Quantity::kFieldMagnitudeDiff ||
         q == render::Quantity::kCurrentDensityDiff;
}

struct SlicePlane {
  render::SliceAxis axis = render::SliceAxis::kZ;
  double coordinate = 0.0;  // [m]
};

// "--slice axis=coordinate", checked against the tank [-L/2, L/2] of the scene.
SlicePlane ParseSliceOption(const std::string& text, const engine::SceneSpec& scene) {
  SlicePlane p;
  if (text.empty()) return p;  // z = 0: the tank's mid-depth (2D: the sheet)
  const size_t eq = text.find('=');
  const std::string bad = fmt::format("--slice = '{}'", text);
  if (eq == std::string::npos) throw InputError(bad + "; must be axis=coordinate, e.g. z=0.05");
  try {
    p.axis = render::ParseSliceAxis(text.substr(0, eq));
  } catch (const InputError&) {
    throw InputError(bad + "; the axis must be x, y or z");
  }
  const std::string num = text.substr(eq + 1);
  size_t used = 0;
  try {
    p.coordinate = std::stod(num, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (num.empty() || used != num.size() || !std::isfinite(p.coordinate)) {
    throw InputError(bad + "; the coordinate must be a number in metres");
  }
  const int a = static_cast<int>(p.axis);
  if (scene.field.dimension == 2) {
    if (p.axis != render::SliceAxis::kZ) {
      throw InputError(bad + "; a 2D scene has only its sheet: use a z slice or leave --slice out");
    }
    return p;
  }
  const double half = 0.5 * scene.tank.size[a];
  if (p.coordinate < -half || p.coordinate > half) {
    throw InputError(fmt::format("{}; outside the tank: {} must be in [{:g}, {:g}] m", bad,
                                 render::ToString(p.axis), -half, half));
  }
  return p;
}

// The output file must be creatable: its folder exists and is writable.
void CheckOutputPath(const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty()) throw InputError("-o/--output: empty path");
  const fs::path p(path);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw InputError(fmt::format("-o/--output = '{}': folder '{}' does not exist", path,
                                 dir.string()));
  }
  if (fs::is_directory(p, ec)) {
    throw InputError(fmt::format("-o/--output = '{}' is a folder; give a .png file", path));
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    throw InputError(fmt::format("-o/--output = '{}': folder '{}' is not writable", path,
                                 dir.string()));
  }
}

// Keeps the snapshot at the end of the run (or at its start for T = 0).
class FrameCatcher : public engine::RunObserver {
 public:
  FrameCatcher(const engine::SceneSpec& scene, std::string reason, render::Quantity q)
      : scene_(scene), reason_(std::move(reason)), quantity_(q) {}
  void OnFieldSnapshot(const engine::FieldSnapshot& s) override {
    if (s.reason == reason_) frame_ = CaptureFrame(scene_, s, quantity_);
  }
  std::optional<SnapshotFrame>& frame() { return frame_; }

 private:
  const engine::SceneSpec& scene_;
  std::string reason_;
  render::Quantity quantity_;
  std::optional<SnapshotFrame> frame_;
};

// `scene` run up to time t (the field at t = 0 for t = 0).
SnapshotFrame SimulateTo(engine::SceneSpec scene, double t, render::Quantity q) {
  const bool at_start = t == 0.0;
  scene.simulation.duration = at_start ? scene.simulation.dt : t;
  std::erase_if(scene.events, [&](const engine::EventSpec& e) { return e.time > t; });
  // Only the end state is drawn; field maps before it still force their re-solves as in `run`.
  for (engine::FieldMapSpec& m : scene.output.field_maps) {
    std::erase_if(m.times, [&](double mt) { return mt > t; });
  }
  std::erase_if(scene.output.field_maps,
                [](const engine::FieldMapSpec& m) { return m.times.empty(); });
  engine::Simulation sim(scene, engine::RunOptions{});
  FrameCatcher catcher(scene, at_start ? "start" : "end", q);
  sim.Run(&catcher);
  const engine::RunResult& r = sim.result();
  if (r.status == engine::RunStatus::kFailed) {
    if (r.exit_code == 3) throw NumericalError(r.message);
    throw InputError(r.message);
  }
  if (!catcher.frame()) throw NumericalError("the run ended without a field snapshot");
  return std::move(*catcher.frame());
}

// The scene without its obstacles (the reference of a difference map).
engine::SceneSpec WithoutObstacles(const engine::SceneSpec& scene) {
  engine::SceneSpec s = scene;
  std::vector<std::string> removed;
  for (const engine::BodySpec& b : scene.bodies) {
    if (b.kind == engine::BodyKind::kObstacle) removed.push_back(b.name);
  }
  if (removed.empty()) {
    throw InputError(fmt::format("--quantity: a difference map needs an obstacle; {} has none",
                                 scene.source));
  }
  auto is_removed = [&](const std::string& name) {
    return std::find(removed.begin(), removed.end(), name) != removed.end();
  };
  std::erase_if(s.bodies, [](const engine::BodySpec& b) {
    return b.kind == engine::BodyKind::kObstacle;
  });
  std::erase_if(s.events, [&](const engine::EventSpec& e) { return is_removed(e.target); });
  return s;
}

// A finished run's folder (it holds the resolved scene and the saved fields)?
bool IsRunFolder(const std::string& path) {
  std::error_code ec;
  return std::filesystem::is_directory(path, ec) &&
         std::filesystem::exists(std::filesystem::path(path) / "scene.resolved.toml", ec);
}

// The field the run in `dir` saved at `t`, as a frame showing `q`.
SnapshotFrame SavedFrame(const std::string& dir, const engine::SceneSpec& scene, double t,
                         render::Quantity q) {
  namespace fs = std::filesystem;
  const fs::path fields = fs::path(dir) / "fields";
  std::vector<fs::path> paths;
  std::error_code ec;
  if (fs::is_directory(fields, ec)) {
    for (const auto& e : fs::directory_iterator(fields)) {
      if (e.path().extension() == ".json") paths.push_back(e.path());
    }
  }
  std::vector<engine::SavedSnapshot> saved;
  for (const fs::path& p : paths) saved.push_back(engine::ReadSavedSnapshot(p));
  std::vector<size_t> order(saved.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(),
            [&](size_t x, size_t y) { return saved[x].time < saved[y].time; });
  {
    std::vector<engine::SavedSnapshot> s2;
    std::vector<fs::path> p2;
    for (size_t k : order) {
      s2.push_back(saved[k]);
      p2.push_back(paths[k]);
    }
    saved.swap(s2);
    paths.swap(p2);
  }
  std::string times;
  int best = -1;
  for (size_t k = 0; k < saved.size(); ++k) {
    times += (times.empty() ? "" : ", ") + FormatShortest(saved[k].time);
    if (std::abs(saved[k].time - t) <= 1e-9 * std::max(1.0, t)) best = static_cast<int>(k);
  }
  if (best < 0) {
    throw InputError(fmt::format("--at = {} s: the run in {} saved no field then; saved times: "
                                 "{} (set [[output.field_map]] times, and output.fields = true, "
                                 "in the scene to save others)",
                                 FormatShortest(t), dir, times.empty() ? "none" : times));
  }
  fs::path vti = paths[best];
  vti.replace_extension(".vti");
  const field::VtiImage img = field::ReadVti(vti);
  field::Grid grid;
  grid.nx = img.nx;
  grid.ny = img.ny;
  grid.nz = img.nz;
  grid.h = img.spacing.x();
  grid.origin_W = img.origin;
  if (scene.field.dimension == 2) grid.sheet_depth = img.spacing.z();
  const size_t n = static_cast<size_t>(grid.num_cells());
  auto array = [&](const char* name, int components) -> const std::vector<double>& {
    const field::VtiCellArray* a = img.Find(name);
    if (!a || a->components != components || a->values.size() != n * components) {
      throw InputError(fmt::format("{}: no {}-component array '{}'", vti.string(), components, name));
    }
    return a->values;
  };
  field::CellFields f;
  f.phi = Eigen::Map<const Eigen::VectorXd>(array("potential", 1).data(), n);
  f.E = Eigen::Map<const Eigen::Matrix3Xd>(array("field", 3).data(), 3, n);
  f.J = Eigen::Map<const Eigen::Matrix3Xd>(array("current_density", 3).data(), 3, n);
  field::ConductivityMap map;
  map.cell_sigma = array("conductivity", 1);
  map.system.active.resize(n);
  const std::vector<double>& active = array("active", 1);
  for (size_t c = 0; c < n; ++c) map.system.active[c] = active[c] != 0;
  engine::FieldSnapshot s;
  s.time = saved[best].time;
  s.reason = saved[best].reason;
  s.grid = &grid;
  s.map = &map;
  s.fields = &f;
  s.full_scale_drive = saved[best].full_scale_drive;
  s.shapes = &saved[best].shapes;
  s.electrodes = saved[best].electrodes;
  return CaptureFrame(scene, s, q);
}

int RenderCommand(const RenderArgs& a) {
  const render::Quantity quantity = ParseQuantityOption(a.quantity);
  std::optional<render::ScaleKind> scale;
  if (!a.scale.empty()) {
    try {
      scale = render::ParseScaleKind(a.scale);
    } catch (const InputError&) {
      throw InputError(fmt::format("--scale = '{}'; must be linear, symlog or log", a.scale));
    }
  }
  if (!(std::isfinite(a.at) && a.at >= 0 && a.at <= kMaxTime)) {
    throw InputError(fmt::format("--at = {}; must be in [0, {:g}] s", a.at, kMaxTime));
  }
  CheckOutputPath(a.output);
  const bool from_run = IsRunFolder(a.scene);
  if (from_run && !a.sets.empty()) {
    throw InputError("--set: " + a.scene + " is a finished run; --set applies to scene files");
  }
  if (from_run && IsDifference(quantity)) {
    throw InputError(fmt::format("--quantity {}: a difference map simulates the scene with and "
                                 "without its obstacles; give the scene file, not the run "
                                 "folder {}", a.quantity, a.scene));
  }
  const engine::SceneSpec scene =
      from_run ? engine::LoadScene((std::filesystem::path(a.scene) / "scene.resolved.toml").string())
               : LoadSceneWithSets(a.scene, a.sets);
  const SlicePlane plane = ParseSliceOption(a.slice, scene);
  if (!from_run && a.at > 0 && a.at < scene.simulation.dt) {
    throw InputError(fmt::format("--at = {:g} s; must be 0 or at least one step ({:g} s)", a.at,
                                 scene.simulation.dt));
  }
  // Size and arrow checks are render's; run them before the simulation by building the options.
  render::FieldMapOptions o;
  o.width = a.width;
  o.height = a.height;
  o.quantity = quantity;
  o.scale = scale;
  o.isolines = a.isolines;
  o.arrows = a.arrows;
  if (a.width < 200 || a.height < 150 || a.width > 8192 || a.height > 8192) {
    throw InputError(fmt::format("--width x --height = {} x {}; must be in [200, 8192] x [150, 8192] px",
                                 a.width, a.height));
  }

  SnapshotFrame frame =
      from_run ? SavedFrame(a.scene, scene, a.at, quantity) : SimulateTo(scene, a.at, quantity);
  FrameSlice slice = SliceFrame(frame, plane.axis, plane.coordinate);
  if (IsDifference(quantity)) {
    const SnapshotFrame ref = SimulateTo(WithoutObstacles(scene), a.at, quantity);
    const FrameSlice ref_slice = SliceFrame(ref, plane.axis, plane.coordinate);
    slice.field = render::Difference(slice.field, ref_slice.field);
  }
  o.subtitle = frame.is_2d ? "2D sheet"
                           : fmt::format("slice {} = {:.3f} m", render::ToString(slice.axis),
                                         slice.coordinate);

  render::Renderer renderer;
  try {
    if (a.view3d) {
      render::SceneViewOptions v;
      v.frame.width = a.width;
      v.frame.height = a.height;
      v.frame.title = fmt::format("{} — {}, t = {:.4g} s", frame.scene.name,
                                  render::Info(quantity).title, frame.time);
      v.frame.subtitle = o.subtitle;
      v.quantity = quantity;
      v.scale = scale;
      render::PlacedSlice placed{slice.field, slice.axis, slice.coordinate};
      const render::Image img = render::RenderSceneView(renderer, frame.scene, {placed}, v);
      render::WritePng(a.output, img,
                       render::MakePngMetadata(frame.scene.name, frame.time,
                                               render::ToString(quantity)));
    } else {
      // Arrows show the in-plane E of the field itself; a difference map draws -grad(dphi).
      const bool own_arrows = a.arrows && !IsDifference(quantity);
      render::WriteFieldMapPng(renderer, a.output, slice.field, slice.overlay, o,
                               own_arrows ? &slice.e_in_plane : nullptr);
    }
  } catch (const InputError& e) {
    throw InputError(fmt::format("rendering {}: {}", a.output, e.what()));
  }
  std::fprintf(stderr, "wrote %s: %s at t = %g s\n", a.output.c_str(),
               render::ToString(quantity).c_str(), frame.time);
  return 0;
}

CommandRegistrar reg(
    "render", "Draw one field map (or 3D view) as PNG from a finished run's saved fields, or "
              "from a scene simulated up to a time",
    [](CLI::App& sub) -> CommandRun {
      auto a = std::make_shared<RenderArgs>();
      sub.add_option("source", a->scene,
                     "A finished run's output folder (draws its saved fields), or a scene file "
                     "(TOML; simulated up to --at)")
          ->required();
      sub.add_option("--set", a->sets, kSetHelp);
      sub.add_option("--at", a->at, "Simulation time T [s] of the picture (0: the start)")
          ->required();
      sub.add_option("--slice", a->slice,
                     "Plane axis=coordinate in metres, world frame (tank centred at 0), e.g. "
                     "z=0.05; default z=0. 2D scenes: the sheet (z only)");
      sub.add_option("--quantity", a->quantity,
                     "potential|phi, field|E, current|J, or the obstacle differences (with minus "
                     "without) potential-diff|dphi, field-diff|dE, current-diff|dJ")
          ->capture_default_str();
      sub.add_option("--scale", a->scale,
                     "Colour scale linear | symlog | log (default: the quantity's own)");
      sub.add_flag("--isolines", a->isolines, "Draw isolines at round values");
      sub.add_flag("--arrows", a->arrows, "Draw E direction arrows");
      sub.add_flag("--view3d", a->view3d, "Write the 3D view of the tank with the slice instead");
      sub.add_option("--width", a->width, "Picture width [px]")->capture_default_str();
      sub.add_option("--height", a->height, "Picture height [px]")->capture_default_str();
      sub.add_option("-o,--output", a->output, "PNG file to write")->required();
      return [a]() { return RenderCommand(*a); };
    });

}  // namespace
}  // namespace shoal::tools
