#include "engine/run_output.h"

#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <system_error>

#include "common/atomic_file.h"
#include "common/error.h"
#include "common/version.h"
#include "engine/scene_writer.h"

namespace shoal::engine {
namespace {

using json = nlohmann::ordered_json;

void AppendNumber(std::string* s, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  *s += buf;
}

template <class T>
json Optional(const std::optional<T>& v) {
  return v ? json(*v) : json(nullptr);
}

}  // namespace

std::string TracesCsv(const SceneSpec& scene, const RunResult& result) {
  std::string s = "time,device,x,emitted,received,impedance\n";
  s.reserve(s.size() + result.traces.size() * 80);
  for (const TraceRow& r : result.traces) {
    AppendNumber(&s, r.time);
    s += ',';
    s += scene.devices[r.device].name;
    s += ',';
    if (!r.current_mode) AppendNumber(&s, r.x);
    s += ',';
    AppendNumber(&s, r.emitted);
    s += ',';
    AppendNumber(&s, r.received);
    s += ',';
    if (r.current_mode) AppendNumber(&s, r.impedance);
    s += '\n';
  }
  return s;
}

std::string SummaryJson(const SceneSpec& scene,
                        const RunOptions& /*options*/,
                        const RunResult& result,
                        const RunSummary& summary) {
  json j;
  j["status"] = result.status == RunStatus::kComplete ? "complete" : "incomplete";
  j["end"] = ToString(result.status);
  if (!result.message.empty()) j["message"] = result.message;
  j["shoal_version"] = kVersion;
  j["scene"] = scene.source;
  j["seed"] = scene.simulation.seed;
  j["coupling"] = std::string(ToString(scene.field.coupling));
  if (scene.field.coupling == CouplingModel::kPerDipole) {
    j["per_dipole_reduction"] = std::string(ToString(scene.field.reduction));
  }
  j["simulated_time"] = result.sim_time;
  j["duration"] = result.duration;
  j["physics"] = {{"dt", scene.simulation.dt},
                  {"steps", result.physics_steps},
                  {"substeps", result.physics_substeps},
                  {"max_contacts", result.max_contacts}};
  json devices = json::array();
  for (size_t i = 0; i < summary.devices.size(); ++i) {
    const DeviceSummary& s = summary.devices[i];
    const DeviceRecord& r = result.devices[i];
    json d;
    d["name"] = s.name;
    d["mode"] = s.mode;
    d["role"] = s.role;
    if (s.mode == "current") {
      d["impedance"] = {{"windows", s.impedance_windows}, {"mean", s.impedance_mean},
                        {"min", s.impedance_min},         {"max", s.impedance_max},
                        {"std", s.impedance_std}};
    } else {
      d["ticks"] = s.ticks;
      d["window"] = s.window;
      d["period"] = Optional(s.period);
      d["ratio"] = Optional(s.ratio);
      d["x"] = {{"max", s.x_max}, {"min", s.x_min}};
      d["received"] = {{"max", s.received_max}, {"min", s.received_min}};
      d["mirror_verdict"] = s.mirror_verdict;
      d["mirror_detector"] = {{"d2_over_d1", s.d2_over_d1}, {"d4_over_d1", s.d4_over_d1}};
      d["k1"] = {{"source", r.k1_source}, {"positive", r.k1_positive},
                 {"negative", r.k1_negative}, {"calibrations", r.calibrations},
                 {"residual_rms", r.calibration_residual_rms}};
      d["k_dac"] = r.k_dac;
      d["dac_clipped"] = r.dac_clipped;
      d["adc_saturated"] = r.saturated;
      if (s.role == "mirror") d["mirror_gain"] = r.mirror_gain;
    }
    devices.push_back(d);
  }
  j["devices"] = devices;
  json sync;
  sync["devices"] = summary.sync.names;
  sync["synchronised"] = summary.sync.synchronised;
  sync["sync_time"] = Optional(summary.sync.sync_time);
  sync["clusters"] = summary.sync.clusters;
  sync["cluster_of_device"] = summary.sync.cluster;
  j["sync"] = sync;
  const FieldRunStats& f = result.field;
  j["field"] = {{"dimension", f.dimension},
                {"cells", f.grid_cells},
                {"solver", f.solver},
                {"solver_reason", f.solver_reason},
                {"resolves", f.resolves},
                {"rhs_solved", f.rhs_solved},
                {"iterations", f.iterations},
                {"max_changed_cells", f.max_changed_cells},
                {"seconds", result.times.rasterisation + result.times.solve}};
  const StageTimes& t = result.times;
  j["wall_seconds"] = {{"physics", t.physics},         {"rasterisation", t.rasterisation},
                       {"solve", t.solve},             {"oscillators", t.oscillators},
                       {"io", t.io},                   {"render", t.render},
                       {"total", t.total}};
  return j.dump(2) + "\n";
}

void BeginRunOutput(const std::filesystem::path& dir, const SceneSpec& scene) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError("-o " + dir.string() + ": cannot create the folder: " + ec.message());
  WriteFileAtomic(dir / kIncompleteMarker,
                  "This run has not finished (or was interrupted, or failed); see summary.json.\n");
  // A stale complete run must not survive in a folder that is being rewritten.
  std::filesystem::remove(dir / "traces.csv", ec);
  json j;
  j["status"] = "incomplete";
  j["end"] = "running";
  j["scene"] = scene.source;
  WriteFileAtomic(dir / "summary.json", j.dump(2) + "\n");
  WriteFileAtomic(dir / "scene.resolved.toml", WriteResolvedScene(scene));
}

double FinishRunOutput(const std::filesystem::path& dir,
                       const SceneSpec& scene,
                       const RunOptions& options,
                       RunResult* result) {
  const auto t0 = std::chrono::steady_clock::now();
  if (scene.output.traces) WriteFileAtomic(dir / "traces.csv", TracesCsv(scene, *result));
  const RunSummary summary = Summarise(*result);
  result->times.io += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (scene.output.summary || result->status != RunStatus::kComplete) {
    WriteFileAtomic(dir / "summary.json", SummaryJson(scene, options, *result, summary));
  }
  if (result->status == RunStatus::kComplete) {
    std::error_code ec;
    std::filesystem::remove(dir / kIncompleteMarker, ec);
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace shoal::engine
