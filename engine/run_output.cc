#include "engine/run_output.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <system_error>

#include "common/atomic_file.h"
#include "common/error.h"
#include "common/number_format.h"
#include "common/version.h"
#include "engine/saved_snapshot.h"
#include "engine/scene_writer.h"
#include "field/vti_writer.h"

namespace shoal::engine {
namespace {

using json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a) {
  return std::chrono::duration<double>(Clock::now() - a).count();
}

template <class T>
json Optional(const std::optional<T>& v) {
  return v ? json(*v) : json(nullptr);
}

bool HasCurrentMode(const SceneSpec& scene) {
  for (const DeviceSpec& d : scene.devices) {
    if (d.mode == DeviceMode::kCurrent) return true;
  }
  return false;
}

// A finite number, or nothing (a blank CSV cell).
void AppendCell(std::string* out, double v) {
  if (std::isfinite(v)) AppendShortest(out, v);
}

}  // namespace

std::string TracesHeader(const SceneSpec& scene) {
  return HasCurrentMode(scene) ? "time,device,x,emitted,received,impedance\n"
                               : "time,device,x,emitted,received\n";
}

void AppendTraceRow(const SceneSpec& scene, const TraceRow& r, std::string* s) {
  AppendShortest(s, r.time);
  *s += ',';
  *s += scene.devices[r.device].name;
  *s += ',';
  if (!r.current_mode) AppendShortest(s, r.x);
  *s += ',';
  if (r.emits) AppendShortest(s, r.emitted);
  *s += ',';
  AppendShortest(s, r.received);
  if (HasCurrentMode(scene)) {
    *s += ',';
    if (r.current_mode) AppendShortest(s, r.impedance);
  }
  *s += '\n';
}

std::string TracesCsv(const SceneSpec& scene, const RunResult& result) {
  std::string s = TracesHeader(scene);
  s.reserve(s.size() + result.traces.size() * 64);
  for (const TraceRow& r : result.traces) AppendTraceRow(scene, r, &s);
  return s;
}

std::string CouplingsHeader(const SceneSpec& scene) {
  return scene.field.coupling == CouplingModel::kPerDipole
             ? "time,emitter,receiver,transfer_resistance_ohm,gain,dipole_gain\n"
             : "time,emitter,receiver,transfer_resistance_ohm,gain\n";
}

void AppendCouplingRow(const SceneSpec& scene, const CouplingRow& r, std::string* s) {
  AppendShortest(s, r.time);
  *s += ',';
  *s += scene.devices[r.emitter].name;
  *s += ',';
  *s += scene.devices[r.receiver].name;
  *s += ',';
  AppendShortest(s, r.transfer_resistance);
  *s += ',';
  AppendCell(s, r.gain);
  if (scene.field.coupling == CouplingModel::kPerDipole) {
    *s += ',';
    AppendCell(s, r.dipole_gain);
  }
  *s += '\n';
}

std::string BodiesHeader() { return "time,body,x,y,z,qw,qx,qy,qz,vx,vy,vz\n"; }

void AppendBodyRow(const SceneSpec& scene, const BodyRow& r, std::string* s) {
  AppendShortest(s, r.time);
  *s += ',';
  *s += scene.bodies[r.body].name;
  for (double v : {r.p_W.x(), r.p_W.y(), r.p_W.z(), r.q_WB.w(), r.q_WB.x(), r.q_WB.y(),
                   r.q_WB.z(), r.v_W.x(), r.v_W.y(), r.v_W.z()}) {
    *s += ',';
    AppendShortest(s, v);
  }
  *s += '\n';
}

std::string SummaryJson(const SceneSpec& scene,
                        const RunOptions& /*options*/,
                        const RunResult& result,
                        const RunSummary& summary,
                        const SummaryNotes& notes) {
  json j;
  const bool complete = result.status == RunStatus::kComplete && !notes.interrupted_after_run;
  j["status"] = complete ? "complete" : "incomplete";
  j["end"] = notes.interrupted_after_run ? "interrupted" : ToString(result.status);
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
  j["warnings"] = notes.warnings;
  j["figures"] = {{"written", notes.figures}, {"errors", notes.figure_errors}};
  return j.dump(2) + "\n";
}

RunFolder::RunFolder(const std::filesystem::path& dir, const SceneSpec& scene)
    : dir_(dir), scene_(scene) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError("-o " + dir.string() + ": cannot create the folder: " + ec.message());
  WriteFileAtomic(dir / kIncompleteMarker,
                  "This run has not finished (or was interrupted, or failed); see summary.json.\n");
  // Files of an earlier run that this one may not rewrite must not survive beside it.
  for (const char* f : {"traces.csv", "couplings.csv", "bodies.csv", "fields.pvd"}) {
    std::filesystem::remove(dir / f, ec);
  }
  std::filesystem::remove_all(dir / "fields", ec);
  json j;
  j["status"] = "incomplete";
  j["end"] = "running";
  j["scene"] = scene.source;
  WriteFileAtomic(dir / "summary.json", j.dump(2) + "\n");
  WriteFileAtomic(dir / "scene.resolved.toml", WriteResolvedScene(scene));
  const OutputSpec& o = scene.output;
  if (o.traces) {
    traces_ = std::make_unique<AtomicFileWriter>(dir / "traces.csv");
    traces_->Write(TracesHeader(scene));
  }
  if (o.couplings) {
    couplings_ = std::make_unique<AtomicFileWriter>(dir / "couplings.csv");
    couplings_->Write(CouplingsHeader(scene));
  }
  if (o.bodies) {
    bodies_ = std::make_unique<AtomicFileWriter>(dir / "bodies.csv");
    bodies_->Write(BodiesHeader());
  }
}

RunFolder::~RunFolder() = default;

void RunFolder::OnTrace(const TraceRow& row) {
  if (!traces_) return;
  line_.clear();
  AppendTraceRow(scene_, row, &line_);
  traces_->Write(line_);
}

void RunFolder::OnCoupling(const CouplingRow& row) {
  if (!couplings_) return;
  line_.clear();
  AppendCouplingRow(scene_, row, &line_);
  couplings_->Write(line_);
}

void RunFolder::OnBody(const BodyRow& row) {
  if (!bodies_) return;
  line_.clear();
  AppendBodyRow(scene_, row, &line_);
  bodies_->Write(line_);
}

SavedField RunFolder::SaveSnapshot(const FieldSnapshot& s) {
  SavedField saved{s.time, s.reason, ""};
  if (!scene_.output.fields || !s.fields || !s.grid || !s.map) return saved;
  for (const SavedField& f : saved_) {
    if (f.time == s.time) return f;
  }
  saved.stem = "field_t" + FormatShortest(s.time);
  std::vector<field::VtiCellArray> extra;
  for (const auto& [name, f] : s.unit_fields) {
    for (field::VtiCellArray& a : field::FieldArrays(*s.grid, *f, *s.map)) {
      if (a.name == "conductivity" || a.name == "active") continue;
      a.name += "_unit_" + name;
      extra.push_back(std::move(a));
    }
  }
  field::WriteFieldsVti(dir_ / "fields" / (saved.stem + ".vti"), *s.grid, *s.fields, *s.map, extra);
  WriteFileAtomic(dir_ / "fields" / (saved.stem + ".json"), SavedSnapshotJson(s));
  saved_.push_back(saved);
  return saved;
}

double RunFolder::CommitData() {
  const auto t0 = Clock::now();
  for (auto* w : {&traces_, &couplings_, &bodies_}) {
    if (*w) (*w)->Commit();
  }
  if (!saved_.empty()) {
    std::string pvd =
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
    for (const SavedField& f : saved_) {
      pvd += "    <DataSet timestep=\"" + FormatShortest(f.time) + "\" part=\"0\" file=\"fields/" +
             f.stem + ".vti\"/>\n";
    }
    pvd += "  </Collection>\n</VTKFile>\n";
    WriteFileAtomic(dir_ / "fields.pvd", pvd);
  }
  return Seconds(t0);
}

double RunFolder::WriteSummary(const RunOptions& options, const RunResult& result,
                               const SummaryNotes& notes) {
  const auto t0 = Clock::now();
  if (scene_.output.summary || result.status != RunStatus::kComplete ||
      notes.interrupted_after_run) {
    const RunSummary summary = Summarise(result);
    WriteFileAtomic(dir_ / "summary.json", SummaryJson(scene_, options, result, summary, notes));
  } else {
    std::error_code ec;  // output.summary = false: no stale "running" summary either
    std::filesystem::remove(dir_ / "summary.json", ec);
  }
  return Seconds(t0);
}

void RunFolder::MarkComplete() {
  std::error_code ec;
  std::filesystem::remove(dir_ / kIncompleteMarker, ec);
}

}  // namespace shoal::engine
