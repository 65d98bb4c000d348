#include "engine/field_coupling.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "common/error.h"
#include "engine/scene_bodies.h"

namespace shoal::engine {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a) {
  return std::chrono::duration<double>(Clock::now() - a).count();
}

field::Electrode MakeElectrode(const Model& m,
                               const State& s,
                               int i,
                               const Eigen::Vector3d& p_local,
                               const std::string& tag) {
  const DeviceSpec& spec = m.scene.devices[i];
  const int b = m.devices[i].body;
  field::Electrode e;
  e.name = spec.name + "." + tag;
  Eigen::Vector3d p_W = p_local;
  if (b >= 0 && s.bodies[b].world_id >= 0) {
    const Pose& pose = s.bodies[b].now.pose;
    p_W = pose.p_W + pose.q_WB * p_local;
  }
  e.p_W = ProjectToField(m.field.grid, p_W);
  e.radius = spec.electrode_radius;
  e.contact_resistance = s.devices[i].params.hardware.contact_resistance;
  e.where = spec.loc.table;
  return e;
}

field::ElectrodePair Pair(const Model& m,
                          const State& s,
                          int i,
                          const ElectrodePairSpec& p,
                          const std::string& role) {
  field::ElectrodePair pair;
  pair.name = m.scene.devices[i].name + "." + role;
  pair.plus = MakeElectrode(m, s, i, p.plus, role + "+");
  pair.minus = MakeElectrode(m, s, i, p.minus, role + "-");
  return pair;
}

double WallDistance(const Model& m, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d half = m.scene.tank.size / 2;
  double dist = std::numeric_limits<double>::infinity();
  for (int a = 0; a < (m.field.grid.is_2d() ? 2 : 3); ++a) {
    dist = std::min({dist, p_W[a] + half[a], half[a] - p_W[a]});
  }
  return std::max(0.0, dist);
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// couplings.csv rows of the solve just made (see CouplingRow).
std::vector<CouplingRow> CouplingRows(const Model& m, const State& s, double t) {
  const FieldCouplingState& f = s.field;
  const Eigen::MatrixXd g = SmallSignalGains(f.next, CurrentScales(m, s));
  const bool per_dipole = m.scene.field.coupling == CouplingModel::kPerDipole;
  Eigen::VectorXd gj;
  if (per_dipole) gj = PerDipoleGains(g, m.has_receiver, m.scene.field.reduction);
  std::vector<CouplingRow> rows;
  for (size_t e = 0; e < f.emitter_dev.size(); ++e) {
    const int j = f.emitter_dev[e];
    const bool potential = m.devices[j].p >= 0;
    for (size_t r = 0; r < f.receiver_dev.size(); ++r) {
      const int i = f.receiver_dev[r];
      CouplingRow row;
      row.time = t;
      row.emitter = j;
      row.receiver = i;
      row.transfer_resistance = i == j ? f.self_R[e] : f.R(r, e);
      const bool has_gain = potential && m.devices[i].q >= 0;
      row.gain = !has_gain ? kNaN : (per_dipole && i != j) ? gj[j] : g(i, j);
      row.dipole_gain = per_dipole && potential ? gj[j] : kNaN;
      rows.push_back(row);
    }
    // An emitter without a receiver of its own: its self-resistance row.
    if (std::find(f.receiver_dev.begin(), f.receiver_dev.end(), j) == f.receiver_dev.end()) {
      CouplingRow row;
      row.time = t;
      row.emitter = row.receiver = j;
      row.transfer_resistance = f.self_R[e];
      row.gain = kNaN;
      row.dipole_gain = per_dipole && potential ? gj[j] : kNaN;
      rows.push_back(row);
    }
  }
  return rows;
}

}  // namespace

Eigen::Vector3d ProjectToField(const field::Grid& grid, Eigen::Vector3d p_W) {
  if (grid.is_2d()) p_W.z() = 0.0;  // 2D: the z = 0 cross-section, depth-averaged
  return p_W;
}

std::unique_ptr<field::FieldSolver> MakeFieldSolver(const Model& m, double sigma) {
  field::SolverStrategyOptions forced = m.field.strategy;
  forced.kind = m.field.choice.kind;
  field::FieldSpec fs;
  fs.grid = m.field.grid;
  fs.water_conductivity = sigma;
  fs.raster.ground_point_W = ProjectToField(m.field.grid, m.scene.tank.ground_position);
  fs.solver_factory = field::MakeSolverFactory(forced);
  fs.calibration = m.scene.field.calibration == FieldCalibration::kHomogeneousTank
                       ? field::TransferCalibration::kHomogeneousTank
                       : field::TransferCalibration::kNone;
  fs.where = m.scene.field.loc.table;
  return std::make_unique<field::FieldSolver>(fs);
}

void RebuildFieldSolver(const Model& m, State* s, Workspace* ws, Recorder* rec) {
  ws->field = MakeFieldSolver(m, s->field.water_conductivity);
  s->field.dirty = true;
  (void)rec;
}

bool DevicePresent(const Model& m, const State& s, int i) {
  const int b = m.devices[i].body;
  return b < 0 || s.bodies[b].world_id >= 0;
}

field::ElectrodePair PlaceEmitter(const Model& m, const State& s, int i) {
  return Pair(m, s, i, *m.scene.devices[i].emitter, "emitter");
}

field::ElectrodePair PlaceReceiver(const Model& m, const State& s, int i) {
  return Pair(m, s, i, *m.scene.devices[i].receiver, "receiver");
}

std::vector<ChainScales> CurrentScales(const Model& m, const State& s) {
  std::vector<ChainScales> scales(m.devices.size());
  for (int i = 0; i < m.num_devices(); ++i) {
    const DerivedDevice& d = s.devices[i].derived;
    ChainScales& c = scales[i];
    c.emitter = m.devices[i].p;
    c.receiver = m.devices[i].q;
    c.volts_per_unit = d.volts_per_unit;
    c.receive_scale = d.receive_scale;
    c.mean_gain = d.mean_gain;
  }
  return scales;
}

Eigen::MatrixXd CurrentGains(const Model& m, const State& s) {
  return SmallSignalGains(s.field.now, CurrentScales(m, s));
}

bool GeometryMoved(const Model& m, const State& s) {
  for (int b = 0; b < m.num_bodies(); ++b) {
    const BodyRunState& body = s.bodies[b];
    if (body.world_id < 0) continue;
    const Pose& pose = body.now.pose;
    const double shift = (pose.p_W - body.solved_pose.p_W).norm() +
                         pose.q_WB.angularDistance(body.solved_pose.q_WB) * m.bounding_radius[b];
    if (shift > m.scene.field.resolve_distance) return true;
  }
  return false;
}

void SolveField(const Model& m, double t, State* s, Workspace* ws, Recorder* rec) {
  RunResult& result = rec->result();
  FieldCouplingState& f = s->field;
  auto t0 = Clock::now();
  f.shapes.clear();
  for (int b = 0; b < m.num_bodies(); ++b) {
    BodyRunState& body = s->bodies[b];
    if (body.world_id < 0) continue;
    body.solved_pose = body.now.pose;
    Pose pose = body.now.pose;
    pose.p_W = ProjectToField(m.field.grid, pose.p_W);
    BodySpec spec = m.scene.bodies[b];
    spec.insulating = body.insulating;
    spec.conductivity = body.conductivity;
    AppendFieldShapes(spec, pose, &f.shapes);
  }
  const field::SolverStats before = ws->field->solver_stats();
  const int changed = ws->field->Update(f.shapes);
  const field::SolverStats mid = ws->field->solver_stats();
  const double update_wall = Seconds(t0);
  const double factor = (mid.setup_seconds - before.setup_seconds) +
                        (mid.update_seconds - before.update_seconds);
  result.times.rasterisation += std::max(0.0, update_wall - factor);
  result.times.solve += std::min(update_wall, factor);
  result.field.max_changed_cells = std::max<double>(result.field.max_changed_cells, changed);

  // Present ports: emitters P then C, receivers Q then C.
  auto t1 = Clock::now();
  std::vector<field::ElectrodePair> emitters, receivers;
  std::vector<int> q, p, c;
  f.emitter_dev.clear();
  f.receiver_dev.clear();
  for (size_t k = 0; k < m.p_dev.size(); ++k) {
    const int i = m.p_dev[k];
    if (!DevicePresent(m, *s, i)) continue;
    emitters.push_back(PlaceEmitter(m, *s, i));
    f.emitter_dev.push_back(i);
    p.push_back(static_cast<int>(k));
  }
  for (size_t k = 0; k < m.c_dev.size(); ++k) {
    const int i = m.c_dev[k];
    if (!DevicePresent(m, *s, i)) continue;
    emitters.push_back(PlaceEmitter(m, *s, i));
    f.emitter_dev.push_back(i);
    c.push_back(static_cast<int>(k));
  }
  for (size_t k = 0; k < m.q_dev.size(); ++k) {
    const int i = m.q_dev[k];
    if (!DevicePresent(m, *s, i)) continue;
    receivers.push_back(PlaceReceiver(m, *s, i));
    f.receiver_dev.push_back(i);
    q.push_back(static_cast<int>(k));
    const field::ElectrodePair& rp = receivers.back();
    f.noise_sigma[k] = NoiseSigma(s->devices[i].derived.hw.receiver.noise,
                                  WallDistance(m, 0.5 * (rp.plus.p_W + rp.minus.p_W)));
  }
  for (size_t k = 0; k < c.size(); ++k) {
    receivers.push_back(emitters[p.size() + k]);
    f.receiver_dev.push_back(m.c_dev[c[k]]);
  }
  f.emitters = emitters;
  f.receivers = receivers;
  const int nq = static_cast<int>(m.q_dev.size()), np = static_cast<int>(m.p_dev.size()),
            nc = static_cast<int>(m.c_dev.size());
  LinkMatrices links = ZeroLinks(nq, np, nc);
  links.time = t;
  f.R.resize(static_cast<Eigen::Index>(receivers.size()), static_cast<Eigen::Index>(emitters.size()));
  f.self_R.resize(static_cast<Eigen::Index>(emitters.size()));
  if (!emitters.empty()) {
    const field::TransferResult tr = receivers.empty()
                                         ? ws->field->SolveTransfer(emitters, emitters)
                                         : ws->field->SolveTransfer(emitters, receivers);
    const Eigen::MatrixXd r = receivers.empty() ? Eigen::MatrixXd(0, emitters.size()) : tr.R;
    links = MakeLinks(r, tr.self_R, q, p, c, nq, np, nc, t);
    f.R = r;
    f.self_R = tr.self_R;
    result.field.rhs_solved += static_cast<long>(emitters.size());
  }
  const field::SolverStats after = ws->field->solver_stats();
  result.field.iterations = after.iterations;
  if (!after.name.empty()) result.field.solver = after.name;
  result.times.solve += Seconds(t1);
  ++result.field.resolves;
  f.steps_since_solve = 0;
  f.dirty = false;
  f.solve_time = t;
  f.next = links;
  rec->Couplings(CouplingRows(m, *s, t));
}

void LinksAt(const Model& m, double t, State* s) {
  if (m.scene.field.interpolate) {
    InterpolateLinks(s->field.prev, s->field.next, t, &s->field.now);
  } else {
    s->field.now = s->field.prev;
  }
}

field::CellFields DriveFields(const Model& m, State* s, Workspace* ws, double t, bool* full_scale) {
  const FieldCouplingState& f = s->field;
  SHOAL_CHECK(!f.emitters.empty());
  LinksAt(m, t, s);
  Eigen::VectorXd currents = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(f.emitters.size()));
  for (size_t k = 0; k < f.emitter_dev.size(); ++k) {
    const int i = f.emitter_dev[k];
    const DeviceState& d = s->devices[i];
    const int p = m.devices[i].p;
    currents[k] = m.devices[i].current ? d.current_i
                                       : (s->field.now.self_p[p] > 0 ? d.drive / s->field.now.self_p[p] : 0.0);
  }
  *full_scale = currents.cwiseAbs().maxCoeff() == 0;
  if (*full_scale) {
    for (size_t k = 0; k < f.emitter_dev.size(); ++k) {
      const int i = f.emitter_dev[k];
      const DeviceState& d = s->devices[i];
      const double volts = m.devices[i].current ? d.params.current.amplitude
                                                : d.params.hardware.dac_voltage;
      currents[k] = volts / f.self_R[static_cast<Eigen::Index>(k)];
    }
  }
  return ws->field->ComputeFields(f.emitters, currents);
}

void MakeSnapshot(const Model& m,
                  State* s,
                  Workspace* ws,
                  double t,
                  const char* reason,
                  field::CellFields* storage,
                  std::vector<field::CellFields>* units,
                  FieldSnapshot* snap) {
  snap->time = t;
  snap->reason = reason;
  snap->grid = &m.field.grid;
  snap->map = &ws->field->map();
  snap->shapes = &s->field.shapes;
  snap->fields = nullptr;
  snap->unit_fields.clear();
  snap->electrodes.clear();
  snap->full_scale_drive = false;
  const FieldCouplingState& f = s->field;
  if (!f.emitters.empty()) {
    *storage = DriveFields(m, s, ws, t, &snap->full_scale_drive);
    snap->fields = storage;
    std::vector<std::string> wanted;
    for (const FieldMapSpec& map : m.scene.output.field_maps) {
      if (!map.device.empty()) wanted.push_back(map.device);
    }
    units->clear();
    units->reserve(f.emitters.size());
    for (size_t k = 0; k < f.emitters.size(); ++k) {
      const std::string& name = m.scene.devices[f.emitter_dev[k]].name;
      if (std::find(wanted.begin(), wanted.end(), name) == wanted.end()) continue;
      units->push_back(ws->field->ComputeFields({f.emitters[k]}, Eigen::VectorXd::Ones(1)));
      snap->unit_fields.push_back({name, &units->back()});
    }
  }
  for (int i = 0; i < m.num_devices(); ++i) {
    if (!DevicePresent(m, *s, i)) continue;
    const DeviceSpec& spec = m.scene.devices[i];
    if (spec.emitter) {
      const field::ElectrodePair p = PlaceEmitter(m, *s, i);
      snap->electrodes.push_back({spec.name, "emitter", p.plus.p_W, p.minus.p_W});
    }
    if (spec.receiver && !m.devices[i].current) {
      const field::ElectrodePair p = PlaceReceiver(m, *s, i);
      snap->electrodes.push_back({spec.name, "receiver", p.plus.p_W, p.minus.p_W});
    }
  }
}

}  // namespace shoal::engine
