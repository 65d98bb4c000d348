#include "engine/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "common/error.h"
#include "common/random.h"
#include "engine/body_world.h"
#include "engine/coupling.h"
#include "engine/event_queue.h"
#include "engine/hardware_chain.h"
#include "engine/scene_bodies.h"
#include "engine/self_calibration.h"
#include "field/field_solver.h"
#include "field/grid.h"
#include "field/solver_strategy.h"
#include "oscillators/clock.h"
#include "oscillators/device.h"

namespace shoal::engine {

const char* ToString(RunStatus s) {
  switch (s) {
    case RunStatus::kComplete: return "complete";
    case RunStatus::kInterrupted: return "interrupted";
    case RunStatus::kFailed: return "failed";
  }
  return "?";
}

CouplingModel ParseCouplingModel(std::string_view name, std::string_view where) {
  if (auto m = ParseEnum<CouplingModel>(name)) return *m;
  throw InputError(std::string(where) + ": coupling = '" + std::string(name) +
                   "'; allowed: hardware, matrix, per-dipole");
}

PerDipoleReduction ParsePerDipoleReduction(std::string_view name, std::string_view where) {
  if (auto r = ParseEnum<PerDipoleReduction>(name)) return *r;
  throw InputError(std::string(where) + ": per-dipole reduction = '" + std::string(name) +
                   "'; allowed: mean, max");
}

namespace {

using Clock = std::chrono::steady_clock;

// `oscillator.k1_offset`: added to every k1 the compensation can use (constant, both signs,
// every table node), so that k1(xi^o) becomes k1(xi^o) + offset for all xi^o.
void OffsetK1(double offset, osc::K1Compensation* k1) {
  k1->k1 += offset;
  k1->k1_positive += offset;
  k1->k1_negative += offset;
  for (double& v : k1->table_k1) v += offset;
}
constexpr double kInf = std::numeric_limits<double>::infinity();

double Seconds(Clock::time_point a) {
  return std::chrono::duration<double>(Clock::now() - a).count();
}

// Random streams per device (StreamSeed(seed, {device, stream})).
enum Stream : uint64_t { kNoiseStream = 1, kJitterStream = 2, kCalibrationStream = 3 };

// Order of simultaneous actions.
enum Rank { kRankEvent = 0, kRankPulseEnd = 1, kRankTick = 2, kRankRead = 3, kRankSample = 4 };

// Runtime state of one device.
struct Dev {
  DeviceSpec spec;  // copy: `set` events change it
  int index = 0;
  bool current = false;  // current mode
  bool mirror = false;   // mirror role
  int body = -1;         // scene body index, -1 = fixed in the world
  int p = -1, c = -1, q = -1;  // port indices (emitter, current port, receiver)
  osc::DeviceSpec map;
  HardwareModel hw;
  double volts_per_unit = 1, receive_scale = 1;
  std::optional<Receiver> receiver;
  Rng jitter_rng{0};
  bool k1_auto = false;

  bool on = false;
  bool mirror_active = true;
  std::optional<osc::Clock> clock;
  int64_t tick_index = 0;
  double next_tick = kInf, pending_read = kInf, pulse_end = kInf, last_tick = -kInf;
  double x = 0, x1 = 0, x2 = 0;
  double emitted = 0;       // emitted map value (DAC-quantised) of the current tick
  double drive = 0;         // volts across the emitter now
  bool signal_on = false;   // the emitter outputs `emitted` now (ideal coupling modes)
  std::vector<double> store;  // mirror: received values per tick
  int calibrations = 0;

  // Current mode.
  double sample_v = 0, current_i = 0;
  double window_start = 0, sum_v2 = 0, sum_i2 = 0;
  long window_samples = 0;
};

}  // namespace

struct Simulation::Impl {
  SceneSpec scene;
  RunOptions options;
  RunResult result;
  std::unique_ptr<BodyWorld> world;
  std::vector<int> body_id;  // scene body -> world id (-1: not in the water)
  std::vector<Pose> solved_pose;  // pose at the last solve (per scene body)
  std::vector<double> bounding_radius;
  std::unique_ptr<field::FieldSolver> field;
  field::SolverStrategyOptions strategy;
  field::Grid grid;
  std::vector<Dev> devs;
  std::vector<int> p_dev, c_dev, q_dev;  // port -> device
  std::vector<ChainScales> scales;
  std::vector<bool> has_receiver;
  LinkMatrices prev, next, now;  // solve nodes and the interpolated links
  std::vector<double> noise_sigma;  // per receiver port [V]
  std::vector<field::Shape> shapes;
  std::vector<field::ElectrodePair> solved_emitters;  // present emitters at the last solve
  std::vector<int> solved_emitter_dev;
  bool field_dirty = true;  // geometry changed by an event: re-solve at the next boundary
  double time = 0;          // devices have been processed up to here
  long steps_since_solve = 0;
  std::vector<EventSpec> device_events;  // device-level events, time order
  size_t next_device_event = 0;
  std::vector<EventSpec> body_events;    // body and tank events, time order
  size_t next_body_event = 0;
  std::vector<double> map_times;         // output.field_map times still due
  double sample_period = kInf, next_sample = kInf, sample_origin = 0;
  long sample_count = 0;
  RunObserver* observer = nullptr;
  Eigen::VectorXd v_p, v_c, i_c, u_q;

  Impl(const SceneSpec& s, const RunOptions& o) : scene(s), options(o) {}

  // ---------------------------------------------------------------------------------------
  // Setup

  void Build() {
    result.duration = scene.simulation.duration;
    world = std::make_unique<BodyWorld>(MakeWorldModel(scene, options));
    body_id.assign(scene.bodies.size(), -1);
    solved_pose.resize(scene.bodies.size());
    for (size_t b = 0; b < scene.bodies.size(); ++b) {
      bounding_radius.push_back(BoundingRadius(scene.bodies[b].shape));
      if (scene.bodies[b].present) InsertBody(static_cast<int>(b), std::nullopt, std::nullopt);
    }
    BuildField();
    BuildDevices();
    for (const EventSpec& e : scene.events) {
      const bool body_level = e.action == EventAction::kInsertBody ||
                              e.action == EventAction::kRemoveBody ||
                              (e.action == EventAction::kSet && scene.FindDevice(e.target) < 0);
      (body_level ? body_events : device_events).push_back(e);
    }
    for (const FieldMapSpec& m : scene.output.field_maps) {
      for (double t : m.times) map_times.push_back(t);
    }
    std::sort(map_times.begin(), map_times.end());
  }

  void InsertBody(int b, std::optional<Eigen::Vector3d> position,
                  std::optional<Eigen::Vector3d> orientation_deg) {
    BodySpec spec = scene.bodies[b];
    if (position) spec.position = *position;
    if (orientation_deg) spec.orientation_deg = *orientation_deg;
    try {
      body_id[b] = world->AddBody(MakeBodyModel(scene, spec, options));
    } catch (const InputError& e) {
      throw InputError(spec.loc.table, e.what());
    }
    scene.bodies[b].position = spec.position;
    scene.bodies[b].orientation_deg = spec.orientation_deg;
    field_dirty = true;
  }

  void BuildField() {
    const FieldSpec& f = scene.field;
    const bool two_d = f.dimension == 2;
    Eigen::Vector3d size = scene.tank.size;
    if (two_d) size.z() = f.water_depth;
    grid = field::MakeTankGrid(-size / 2, size, f.cell_size, two_d, f.loc.Of("cell_size"));
    // Solver choice: the strategy of field/solver_strategy.h with this scene's load.
    strategy.kind = f.solver == FieldSolver::kCholmod     ? field::SolverKind::kCholmod
                    : f.solver == FieldSolver::kPfmg      ? field::SolverKind::kPfmg
                    : f.solver == FieldSolver::kMultigrid ? field::SolverKind::kMultigrid
                                                          : field::SolverKind::kAuto;
    strategy.pfmg.relative_tolerance = f.tolerance;
    strategy.multigrid.relative_tolerance = f.tolerance;
    int emitters = 0;
    for (const DeviceSpec& d : scene.devices) emitters += (d.mode == DeviceMode::kCurrent || d.emit);
    strategy.rhs_per_update = std::max(1, emitters);
    long moving = 0;
    for (const BodySpec& b : scene.bodies) {
      if (b.motion.kind != MotionType::kStatic) {
        // Cells swept per update: the body's surface in cells (2D: its outline).
        const double r = BoundingRadius(b.shape);
        moving += static_cast<long>(two_d ? 2 * M_PI * r / f.cell_size
                                          : 4 * M_PI * r * r / (f.cell_size * f.cell_size)) + 1;
      }
    }
    strategy.changed_cells_per_update = moving;
    const field::SolverChoice choice = field::ChooseSolver(strategy, grid.nx, grid.ny, grid.nz);
    result.field.solver_reason = choice.reason;
    result.field.solver = field::ToString(choice.kind);
    result.field.grid_cells = grid.num_cells();
    result.field.dimension = f.dimension;
    field::SolverStrategyOptions forced = strategy;
    forced.kind = choice.kind;
    field::FieldSpec fs;
    fs.grid = grid;
    fs.water_conductivity = scene.tank.water_conductivity;
    fs.raster.ground_point_W = ProjectToField(scene.tank.ground_position);
    fs.solver_factory = field::MakeSolverFactory(forced);
    fs.calibration = f.calibration == FieldCalibration::kHomogeneousTank
                         ? field::TransferCalibration::kHomogeneousTank
                         : field::TransferCalibration::kNone;
    fs.where = scene.field.loc.table;
    field = std::make_unique<field::FieldSolver>(fs);
  }

  Eigen::Vector3d ProjectToField(Eigen::Vector3d p) const {
    if (grid.is_2d()) p.z() = 0.0;  // 2D: the z = 0 cross-section, depth-averaged
    return p;
  }

  void BuildDevices() {
    const int m = static_cast<int>(scene.devices.size());
    devs.resize(m);
    result.devices.resize(m);
    scales.resize(m);
    has_receiver.assign(m, false);
    for (int i = 0; i < m; ++i) {
      Dev& d = devs[i];
      d.spec = scene.devices[i];
      d.index = i;
      d.current = d.spec.mode == DeviceMode::kCurrent;
      d.mirror = d.spec.role == DeviceRole::kMirror;
      d.body = d.spec.body.empty() ? -1 : scene.FindBody(d.spec.body);
      if (d.current) {
        d.c = static_cast<int>(c_dev.size());
        c_dev.push_back(i);
        sample_period = std::min(sample_period, 1.0 / d.spec.current.sample_rate);
      } else {
        if (d.spec.emit) {
          d.p = static_cast<int>(p_dev.size());
          p_dev.push_back(i);
        }
        if (d.spec.receive) {
          d.q = static_cast<int>(q_dev.size());
          q_dev.push_back(i);
          has_receiver[i] = true;
        }
      }
      ApplyDeviceSpec(d);
      d.jitter_rng = Rng(StreamSeed(scene.simulation.seed, {uint64_t(i), kJitterStream}));
      d.receiver.emplace(d.hw.receiver, d.receive_scale,
                         StreamSeed(scene.simulation.seed, {uint64_t(i), kNoiseStream}));
      DeviceRecord& r = result.devices[i];
      r.name = d.spec.name;
      r.mode = d.current ? "current" : "potential";
      r.role = d.mirror ? "mirror" : "oscillator";
      r.k1_source = d.k1_auto ? "self-calibration" : "scene";
    }
    prev = next = now = ZeroLinks(static_cast<int>(q_dev.size()), static_cast<int>(p_dev.size()),
                                  static_cast<int>(c_dev.size()));
    noise_sigma.assign(q_dev.size(), 0.0);
    v_p = Eigen::VectorXd::Zero(p_dev.size());
    v_c = Eigen::VectorXd::Zero(c_dev.size());
    i_c = Eigen::VectorXd::Zero(c_dev.size());
    u_q = Eigen::VectorXd::Zero(q_dev.size());
  }

  // Derived models from the (possibly changed) device spec.
  void ApplyDeviceSpec(Dev& d) {
    const DeviceSpec& s = d.spec;
    const HardwareSpec& h = s.hardware;
    d.map.alpha = s.oscillator.alpha;
    d.map.k2 = s.oscillator.k2;
    d.k1_auto = !s.oscillator.k1.has_value();
    if (!d.k1_auto) {
      if (s.oscillator.k1_negative) {
        d.map.k1.strategy = osc::K1Strategy::kSignDependent;
        d.map.k1.k1_positive = *s.oscillator.k1;
        d.map.k1.k1_negative = *s.oscillator.k1_negative;
      } else {
        d.map.k1.strategy = osc::K1Strategy::kConstant;
        d.map.k1.k1 = *s.oscillator.k1;
      }
      OffsetK1(s.oscillator.k1_offset, &d.map.k1);
    }
    d.hw.dac.bits = h.dac_bits;
    d.hw.dac.output_max = h.dac_voltage;
    d.hw.dac.k_dac = h.k_dac ? *h.k_dac : AutoKdac(d);
    ReceiverModel& r = d.hw.receiver;
    r.highpass_cutoff = h.highpass_cutoff;
    r.gain = h.amplifier_gain;
    r.gain_positive = h.gain_positive;
    r.gain_negative = h.gain_negative;
    r.offset = h.offset;
    r.noise.sigma_mid = h.noise_rms;
    r.noise.sigma_wall = h.noise_rms * options.wall_noise_factor;
    r.noise.mid_distance = options.noise_mid_distance;
    r.input_range = h.input_range;
    r.adc_bits = h.adc_bits;
    r.adc_range = h.adc_range;
    d.hw.receive_scale = h.receive_scale.value_or(0.0);
    ValidateHardware(d.hw, s.hardware.loc.table.ToString() + ": device '" + s.name + "'");
    d.volts_per_unit = VoltsPerUnit(d.hw.dac);
    d.receive_scale = d.hw.receive_scale > 0 ? d.hw.receive_scale : d.volts_per_unit;
    if (d.receiver) d.receiver->SetModel(d.hw.receiver, d.receive_scale);
    ChainScales& cs = scales[d.index];
    cs.emitter = d.p;
    cs.receiver = d.q;
    cs.volts_per_unit = d.volts_per_unit;
    cs.receive_scale = d.receive_scale;
    cs.mean_gain = r.gain * 0.5 * (r.gain_positive + r.gain_negative);
  }

  // k_dac "auto": 0.95 * 2^(bits-1) / max |x| of the lone orbit over the calibration steps.
  double AutoKdac(const Dev& d) const {
    double x = d.spec.oscillator.x0, peak = std::abs(x);
    const int n = std::max(64, d.spec.calibration.steps);
    for (int k = 0; k < n; ++k) {
      x = osc::DeviceEmission(d.map, x);
      if (!std::isfinite(x) || std::abs(x) > d.spec.oscillator.divergence_limit) break;
      peak = std::max(peak, std::abs(x));
    }
    if (!(peak > 0)) {
      throw InputError(d.spec.hardware.loc.Of("k_dac"),
                       "device '" + d.spec.name + "': k_dac = auto needs a non-zero orbit (x0 = 0 "
                       "stays at 0); give k_dac");
    }
    return 0.95 * std::ldexp(1.0, d.spec.hardware.dac_bits - 1) / peak;
  }

  // ---------------------------------------------------------------------------------------
  // Field

  field::Electrode MakeElectrode(const Dev& d, const Eigen::Vector3d& p_local, const char* tag) const {
    field::Electrode e;
    e.name = d.spec.name + "." + tag;
    Eigen::Vector3d p_W = p_local;
    if (d.body >= 0 && body_id[d.body] >= 0) {
      const Pose pose = world->state(body_id[d.body]).pose;
      p_W = pose.p_W + pose.q_WB * p_local;
    }
    e.p_W = ProjectToField(p_W);
    e.radius = d.spec.electrode_radius;
    e.contact_resistance = d.spec.hardware.contact_resistance;
    e.where = d.spec.loc.table;
    return e;
  }

  field::ElectrodePair Pair(const Dev& d, const ElectrodePairSpec& s, const char* role) const {
    field::ElectrodePair p;
    p.name = d.spec.name + "." + role;
    p.plus = MakeElectrode(d, s.plus, (std::string(role) + "+").c_str());
    p.minus = MakeElectrode(d, s.minus, (std::string(role) + "-").c_str());
    return p;
  }

  bool Present(const Dev& d) const { return d.body < 0 || body_id[d.body] >= 0; }

  double WallDistance(const Eigen::Vector3d& p_W) const {
    const Eigen::Vector3d half = scene.tank.size / 2;
    double dist = kInf;
    for (int a = 0; a < (grid.is_2d() ? 2 : 3); ++a) {
      dist = std::min({dist, p_W[a] + half[a], half[a] - p_W[a]});
    }
    return std::max(0.0, dist);
  }

  // Re-rasterises and re-solves at time t; the result becomes the `next` node.
  void Solve(double t) {
    auto t0 = Clock::now();
    shapes.clear();
    for (size_t b = 0; b < scene.bodies.size(); ++b) {
      if (body_id[b] < 0) continue;
      Pose pose = world->state(body_id[b]).pose;
      solved_pose[b] = pose;
      pose.p_W = ProjectToField(pose.p_W);
      AppendFieldShapes(scene.bodies[b], pose, &shapes);
    }
    const field::SolverStats before = field->solver_stats();
    const int changed = field->Update(shapes);
    const field::SolverStats mid = field->solver_stats();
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
    solved_emitter_dev.clear();
    for (size_t k = 0; k < p_dev.size(); ++k) {
      const Dev& d = devs[p_dev[k]];
      if (!Present(d)) continue;
      emitters.push_back(Pair(d, *d.spec.emitter, "emitter"));
      solved_emitter_dev.push_back(d.index);
      p.push_back(static_cast<int>(k));
    }
    for (size_t k = 0; k < c_dev.size(); ++k) {
      const Dev& d = devs[c_dev[k]];
      if (!Present(d)) continue;
      emitters.push_back(Pair(d, *d.spec.emitter, "emitter"));
      solved_emitter_dev.push_back(d.index);
      c.push_back(static_cast<int>(k));
    }
    for (size_t k = 0; k < q_dev.size(); ++k) {
      const Dev& d = devs[q_dev[k]];
      if (!Present(d)) continue;
      receivers.push_back(Pair(d, *d.spec.receiver, "receiver"));
      q.push_back(static_cast<int>(k));
      const auto& rp = receivers.back();
      noise_sigma[k] = NoiseSigma(d.hw.receiver.noise, WallDistance(0.5 * (rp.plus.p_W + rp.minus.p_W)));
    }
    for (size_t k = 0; k < c.size(); ++k) receivers.push_back(emitters[p.size() + k]);
    solved_emitters = emitters;
    LinkMatrices links = ZeroLinks(static_cast<int>(q_dev.size()), static_cast<int>(p_dev.size()),
                                   static_cast<int>(c_dev.size()));
    links.time = t;
    if (!emitters.empty()) {
      const field::TransferResult tr =
          receivers.empty() ? field->SolveTransfer(emitters, emitters)
                            : field->SolveTransfer(emitters, receivers);
      Eigen::MatrixXd r = receivers.empty() ? Eigen::MatrixXd(0, emitters.size()) : tr.R;
      links = MakeLinks(r, tr.self_R, q, p, c, static_cast<int>(q_dev.size()),
                        static_cast<int>(p_dev.size()), static_cast<int>(c_dev.size()), t);
      result.field.rhs_solved += static_cast<long>(emitters.size());
    }
    const field::SolverStats after = field->solver_stats();
    result.field.iterations = after.iterations;
    result.field.solver = after.name.empty() ? result.field.solver : after.name;
    result.times.solve += Seconds(t1);
    ++result.field.resolves;
    steps_since_solve = 0;
    field_dirty = false;
    next = links;
  }

  // Moved enough since the last solve?
  bool GeometryMoved() const {
    for (size_t b = 0; b < scene.bodies.size(); ++b) {
      if (body_id[b] < 0) continue;
      const Pose pose = world->state(body_id[b]).pose;
      const double shift = (pose.p_W - solved_pose[b].p_W).norm() +
                           pose.q_WB.angularDistance(solved_pose[b].q_WB) * bounding_radius[b];
      if (shift > scene.field.resolve_distance) return true;
    }
    return false;
  }

  // ---------------------------------------------------------------------------------------
  // Devices

  void LinksAt(double t) {
    if (scene.field.interpolate) {
      InterpolateLinks(prev, next, t, &now);
    } else {
      now = prev;
    }
  }

  // Receiver inputs after any drive change: I_C = Y (V_C - B V_P), u_Q = A V_P + R_QC I_C.
  void RefreshInputs(double t) {
    LinksAt(t);
    for (size_t k = 0; k < p_dev.size(); ++k) v_p[k] = devs[p_dev[k]].drive;
    for (size_t k = 0; k < c_dev.size(); ++k) v_c[k] = devs[c_dev[k]].sample_v;
    if (!c_dev.empty()) {
      i_c = now.y_cc * (v_c - now.b_cp * v_p);
      for (size_t k = 0; k < c_dev.size(); ++k) devs[c_dev[k]].current_i = i_c[k];
    }
    if (scene.field.coupling != CouplingModel::kHardware) return;
    u_q = now.a_qp * v_p;
    if (!c_dev.empty()) u_q += now.r_qc * i_c;
    for (size_t k = 0; k < q_dev.size(); ++k) devs[q_dev[k]].receiver->SetInput(t, u_q[k]);
  }

  // The emitter outputs `emitted` (DAC-quantised) from t on, or nothing (on = false; the
  // tick's emitted value is kept for the k1 term and the trace).
  void SetDrive(Dev& d, double t, double emitted, bool on) {
    d.signal_on = on;
    if (on) d.emitted = emitted;
    double v = 0;
    if (on && d.p >= 0) {
      bool clipped = false;
      const int code = DacCode(d.hw.dac, emitted, &clipped);
      if (clipped) ++result.devices[d.index].dac_clipped;
      v = DacVoltage(d.hw.dac, code);
      d.emitted = code / d.hw.dac.k_dac;
    }
    if (v != d.drive || d.p < 0) {
      d.drive = v;
      RefreshInputs(t);
    }
  }

  double Receive(Dev& d, double t) {
    if (d.q < 0) return 0.0;
    if (scene.field.coupling == CouplingModel::kHardware) {
      RefreshInputs(t);
      const ReceiverSample s = d.receiver->Sample(t, noise_sigma[d.q]);
      if (s.saturated) ++result.devices[d.index].saturated;
      return s.value;
    }
    // Ideal coupling: xi^w_i = sum_j c_ij s_j(t).
    LinksAt(t);
    const Eigen::MatrixXd g = SmallSignalGains(now, scales);
    Eigen::VectorXd gj;
    if (scene.field.coupling == CouplingModel::kPerDipole)
      gj = PerDipoleGains(g, has_receiver, scene.field.reduction);
    double sum = 0;
    for (const Dev& e : devs) {
      if (!e.signal_on || e.p < 0) continue;
      const double gain = (scene.field.coupling == CouplingModel::kPerDipole && e.index != d.index)
                              ? gj[e.index]
                              : g(d.index, e.index);
      sum += gain * e.emitted;
    }
    return sum;
  }

  void Calibrate(Dev& d, double t) {
    const DeviceSpec& s = d.spec;
    SelfCalibrationSetup cs;
    cs.device = d.map;
    cs.x0 = s.oscillator.x0;
    cs.dac = d.hw.dac;
    cs.receiver = d.hw.receiver;
    cs.receive_scale = d.receive_scale;
    LinksAt(t);
    cs.self_transfer = (d.p >= 0 && d.q >= 0) ? now.a_qp(d.q, d.p) : 0.0;
    cs.ideal = scene.field.coupling != CouplingModel::kHardware;
    if (cs.ideal) cs.ideal_gain = SmallSignalGains(now, scales)(d.index, d.index);
    cs.period = s.clock.period;
    cs.pulse_duration = s.clock.pulse_duration.value_or(s.clock.period);
    cs.read_delay = s.clock.read_delay;
    cs.noise_sigma = d.q >= 0 ? noise_sigma[d.q] : 0.0;
    cs.seed = StreamSeed(scene.simulation.seed, {uint64_t(d.index), kCalibrationStream,
                                                 uint64_t(d.calibrations)});
    cs.strategy = s.calibration.strategy;
    cs.steps = s.calibration.steps;
    cs.discard = s.calibration.discard;
    cs.working_region_min = s.calibration.working_region_min;
    cs.working_region_max = s.calibration.working_region_max;
    cs.table_bins = s.calibration.table_bins;
    const SelfCalibrationResult r = SelfCalibrate(cs);
    d.map.k1 = r.k1;
    OffsetK1(d.spec.oscillator.k1_offset, &d.map.k1);
    ++d.calibrations;
    DeviceRecord& rec = result.devices[d.index];
    rec.calibrations = d.calibrations;
    rec.calibration_residual_rms = r.residual_rms;
  }

  double MirrorGain(const Dev& d, double t) {
    if (d.spec.mirror.gain) return *d.spec.mirror.gain;
    // -1 / g_hat, g_hat = the small-signal gain from the strongest emitter to the mirror.
    LinksAt(t);
    const Eigen::MatrixXd g = SmallSignalGains(now, scales);
    double best = 0;
    for (int j = 0; j < g.cols(); ++j) {
      if (j != d.index && std::abs(g(d.index, j)) > std::abs(best)) best = g(d.index, j);
    }
    if (best == 0) {
      throw InputError(d.spec.mirror.loc.Of("gain"), "mirror '" + d.spec.name +
                       "': gain = auto, but no emitter reaches its receiver; give mirror.gain");
    }
    return -1.0 / best;
  }

  void SwitchOn(Dev& d, double t) {
    if (d.on || !Present(d)) return;
    d.on = true;
    if (d.current) {
      d.window_start = t;
      d.sum_v2 = d.sum_i2 = 0;
      d.window_samples = 0;
      if (next_sample == kInf) {
        next_sample = sample_origin = t;
        sample_count = 0;
      }
      return;
    }
    if (d.k1_auto && !d.mirror && d.p >= 0 && d.q >= 0 &&
        (d.calibrations == 0 || d.spec.calibration.on_switch_on)) {
      Calibrate(d, t);
    }
    d.x = d.x1 = d.x2 = d.spec.oscillator.x0;
    d.store.clear();
    osc::ClockSpec cs;
    cs.period = d.spec.clock.period;
    cs.frequency_offset = d.spec.clock.frequency_offset;
    cs.drift = d.spec.clock.drift;
    cs.start_time = t + d.spec.clock.start_phase * d.spec.clock.period;
    cs.pulse_duration = d.spec.clock.pulse_duration.value_or(d.spec.clock.period);
    d.clock.emplace(cs);
    d.tick_index = 0;
    ScheduleTick(d);
    if (d.mirror) result.devices[d.index].mirror_gain = MirrorGain(d, t);
  }

  void SwitchOff(Dev& d, double t) {
    if (!d.on) return;
    d.on = false;
    d.next_tick = d.pending_read = d.pulse_end = kInf;
    d.sample_v = 0;
    SetDrive(d, t, 0.0, false);
    if (d.current) RefreshInputs(t);
  }

  // Next tick from the clock (plus jitter), never before the previous tick's ADC read.
  void ScheduleTick(Dev& d) {
    double t = d.clock->TickTime(d.tick_index);
    if (d.spec.clock.jitter > 0) t += d.spec.clock.jitter * d.jitter_rng.Normal();
    d.next_tick = std::max(t, d.last_tick + d.spec.clock.read_delay);
  }

  void Tick(Dev& d, double t) {
    if (d.pending_read != kInf) Read(d, t);  // a jittered tick met its previous read
    d.last_tick = t;
    ++d.tick_index;
    ScheduleTick(d);
    const double pulse = d.spec.clock.pulse_duration.value_or(d.spec.clock.period);
    if (d.mirror) {
      if (d.spec.mirror.off_while_reading) SetDrive(d, t, 0.0, false);
    } else {
      // Write f(x_n) to the DAC: the pulse starts.
      d.emitted = osc::DeviceEmission(d.map, d.x);
      SetDrive(d, t, d.emitted, d.spec.emit);
      if (pulse < d.next_tick - t) d.pulse_end = t + pulse;
    }
    d.pending_read = t + d.spec.clock.read_delay;
  }

  void Read(Dev& d, double t) {
    d.pending_read = kInf;
    const double w = d.spec.receive ? Receive(d, t) : 0.0;
    DeviceRecord& rec = result.devices[d.index];
    if (d.mirror) {
      // Store, then emit gain * xi^w[n - delay] until the next tick (or the pulse end).
      d.store.push_back(w);
      const int n = static_cast<int>(d.store.size()) - 1;
      const int k = n - d.spec.mirror.delay;
      const double out = (d.mirror_active && k >= 0) ? rec.mirror_gain * d.store[k] : 0.0;
      d.emitted = out;
      SetDrive(d, t, out, d.mirror_active && d.spec.emit);
      const double pulse = d.spec.clock.pulse_duration.value_or(d.spec.clock.period);
      if (d.last_tick + pulse < d.next_tick) d.pulse_end = d.last_tick + pulse;
      Record(d, d.last_tick, out, d.emitted, w);
      if (d.store.size() > 4096) d.store.erase(d.store.begin(), d.store.end() - 2048);
      return;
    }
    const double exact = osc::DeviceEmission(d.map, d.x);
    const double e = d.spec.emit ? d.emitted : exact;
    double xn = osc::DeviceUpdate(d.map, d.x, e, w);
    xn += d.spec.oscillator.k3 * d.x1 + d.spec.oscillator.k4 * d.x2;
    Record(d, d.last_tick, d.x, e, w);
    if (!std::isfinite(xn) || std::abs(xn) > d.spec.oscillator.divergence_limit) {
      std::ostringstream os;
      os << "device '" << d.spec.name << "' diverged at t = " << t << " s: |x| = " << std::abs(xn)
         << " exceeds oscillator.divergence_limit = " << d.spec.oscillator.divergence_limit
         << "; reduce |k2| or move the devices apart";
      throw NumericalError(os.str());
    }
    d.x2 = d.x1;
    d.x1 = d.x;
    d.x = xn;
  }

  void Record(const Dev& d, double t, double x, double emitted, double received) {
    DeviceRecord& rec = result.devices[d.index];
    rec.tick_time.push_back(t);
    rec.x.push_back(x);
    rec.emitted.push_back(emitted);
    rec.received.push_back(received);
    if (scene.output.traces && (rec.x.size() - 1) % scene.output.trace_every == 0) {
      result.traces.push_back({t, d.index, x, emitted, received, 0.0, false});
    }
  }

  // One current-mode sample: drives, port currents, and the RMS windows (each window holds
  // round(rms_window / sample_period) samples, i.e. whole periods when the window allows).
  void Sample(double t) {
    next_sample = sample_origin + static_cast<double>(++sample_count) * sample_period;
    bool any = false;
    for (int k : c_dev) {
      Dev& d = devs[k];
      if (!d.on) continue;
      any = true;
      const CurrentModeSpec& c = d.spec.current;
      d.sample_v = c.amplitude * std::sin(2 * M_PI * c.frequency * t + c.phase_deg * M_PI / 180);
    }
    if (!any) {
      next_sample = kInf;
      sample_count = 0;
      return;
    }
    RefreshInputs(t);
    for (int k : c_dev) {
      Dev& d = devs[k];
      if (!d.on) continue;
      d.sum_v2 += d.sample_v * d.sample_v;
      d.sum_i2 += d.current_i * d.current_i;
      ++d.window_samples;
      const long per_window = std::max(1L, std::lround(d.spec.current.rms_window / sample_period));
      if (d.window_samples >= per_window) {
        const double end = t + sample_period;  // the window ends where the next one starts
        const double v = std::sqrt(d.sum_v2 / d.window_samples);
        const double i = std::sqrt(d.sum_i2 / d.window_samples);
        if (!(i > 0)) {
          throw NumericalError("current-mode device '" + d.spec.name + "' carries no current at t = " +
                               std::to_string(t) + " s; check its electrodes");
        }
        result.devices[k].impedance.push_back(v / i);
        result.devices[k].tick_time.push_back(end);
        result.traces.push_back({end, k, 0.0, v, i, v / i, true});
        d.window_start = end;
        d.sum_v2 = d.sum_i2 = 0;
        d.window_samples = 0;
      }
    }
  }

  void ApplyDeviceEvent(const EventSpec& e, double t) {
    const int i = scene.FindDevice(e.target);
    SHOAL_CHECK(i >= 0) << e.target;
    Dev& d = devs[i];
    switch (e.action) {
      case EventAction::kDeviceOn: SwitchOn(d, t); break;
      case EventAction::kDeviceOff: SwitchOff(d, t); break;
      case EventAction::kMirrorOn:
        // "The mirror device D1 is turned on" (fig:3DevMirror): a mirror that is switched off
        // is switched on as well, then reflects from this instant.
        d.mirror_active = true;
        if (!d.on) SwitchOn(d, t);
        if (d.on) result.devices[i].mirror_gain = MirrorGain(d, t);
        break;
      case EventAction::kMirrorOff:
        d.mirror_active = false;
        if (d.on) SetDrive(d, t, 0.0, false);
        break;
      case EventAction::kSet: SetDeviceParameter(d, e, t); break;
      default: SHOAL_CHECK(false) << "body event in the device queue"; break;
    }
  }

  void SetDeviceParameter(Dev& d, const EventSpec& e, double t) {
    DeviceSpec& s = d.spec;
    const std::string& p = e.parameter;
    const double v = e.value;
    bool clock_changed = false;
    if (p == "oscillator.alpha") s.oscillator.alpha = v;
    else if (p == "oscillator.k1") s.oscillator.k1 = v;
    else if (p == "oscillator.k1_negative") s.oscillator.k1_negative = v;
    else if (p == "oscillator.k2") s.oscillator.k2 = v;
    else if (p == "oscillator.k3") s.oscillator.k3 = v;
    else if (p == "oscillator.k4") s.oscillator.k4 = v;
    else if (p == "clock.period") { s.clock.period = v; clock_changed = true; }
    else if (p == "clock.frequency_offset") { s.clock.frequency_offset = v; clock_changed = true; }
    else if (p == "clock.drift") { s.clock.drift = v; clock_changed = true; }
    else if (p == "hardware.k_dac") s.hardware.k_dac = v;
    else if (p == "hardware.amplifier_gain") s.hardware.amplifier_gain = v;
    else if (p == "hardware.gain_positive") s.hardware.gain_positive = v;
    else if (p == "hardware.gain_negative") s.hardware.gain_negative = v;
    else if (p == "hardware.noise_rms") s.hardware.noise_rms = v;
    else if (p == "hardware.offset") s.hardware.offset = v;
    else if (p == "hardware.contact_resistance") { s.hardware.contact_resistance = v; field_dirty = true; }
    else if (p == "mirror.gain") s.mirror.gain = v;
    else if (p == "mirror.delay") s.mirror.delay = static_cast<int>(v);
    else if (p == "current.frequency") s.current.frequency = v;
    else if (p == "current.amplitude") s.current.amplitude = v;
    else throw InputError(e.loc.Of("parameter"), "event 'set' on device '" + s.name +
                                                  "': unknown parameter '" + p + "'");
    const osc::K1Compensation k1 = d.map.k1;
    const bool k1_auto = d.k1_auto;
    ApplyDeviceSpec(d);
    if (k1_auto && !s.oscillator.k1) {  // keep the calibrated k1
      d.map.k1 = k1;
      d.k1_auto = true;
    }
    if (p == "mirror.gain" && d.on) result.devices[d.index].mirror_gain = v;
    if (clock_changed && d.on && !d.current) {
      osc::ClockSpec cs = d.clock->spec();
      cs.period = s.clock.period;
      cs.frequency_offset = s.clock.frequency_offset;
      cs.drift = s.clock.drift;
      cs.start_time = std::max(t, d.next_tick == kInf ? t : d.next_tick);
      d.clock.emplace(cs);
      d.tick_index = 0;
      ScheduleTick(d);
    }
  }

  // Processes every device action with time <= t_end in order.
  void AdvanceDevices(double t_end) {
    auto t0 = Clock::now();
    while (true) {
      double best = kInf;
      int rank = 99, who = -1;
      auto consider = [&](double t, int r, int i) {
        if (t < best || (t == best && (r < rank || (r == rank && i < who)))) {
          best = t;
          rank = r;
          who = i;
        }
      };
      if (next_device_event < device_events.size()) {
        consider(device_events[next_device_event].time, kRankEvent, -1);
      }
      for (const Dev& d : devs) {
        consider(d.pulse_end, kRankPulseEnd, d.index);
        consider(d.next_tick, kRankTick, d.index);
        consider(d.pending_read, kRankRead, d.index);
      }
      consider(next_sample, kRankSample, -1);
      if (!(best <= t_end)) break;
      time = best;
      switch (rank) {
        case kRankEvent: ApplyDeviceEvent(device_events[next_device_event++], best); break;
        case kRankPulseEnd:
          devs[who].pulse_end = kInf;
          SetDrive(devs[who], best, 0.0, false);
          break;
        case kRankTick: Tick(devs[who], best); break;
        case kRankRead: Read(devs[who], best); break;
        case kRankSample: Sample(best); break;
      }
    }
    time = t_end;
    result.times.oscillators += Seconds(t0);
  }

  // ---------------------------------------------------------------------------------------
  // Snapshots for observers

  void Snapshot(double t, const char* reason) {
    if (!observer) return;
    auto t0 = Clock::now();
    FieldSnapshot s;
    s.time = t;
    s.reason = reason;
    s.grid = &grid;
    s.map = &field->map();
    s.shapes = &shapes;
    Eigen::VectorXd currents = Eigen::VectorXd::Zero(solved_emitters.size());
    LinksAt(t);
    for (size_t k = 0; k < solved_emitter_dev.size(); ++k) {
      const Dev& d = devs[solved_emitter_dev[k]];
      currents[k] = d.current ? d.current_i : (now.self_p[d.p] > 0 ? d.drive / now.self_p[d.p] : 0.0);
    }
    if (currents.size() > 0 && currents.cwiseAbs().maxCoeff() == 0) currents.setOnes();
    field::CellFields fields;
    std::vector<field::CellFields> units;
    if (!solved_emitters.empty()) {
      fields = field->ComputeFields(solved_emitters, currents);
      s.fields = &fields;
      std::vector<std::string> wanted;
      for (const FieldMapSpec& m : scene.output.field_maps) {
        if (!m.device.empty()) wanted.push_back(m.device);
      }
      units.reserve(solved_emitters.size());
      for (size_t k = 0; k < solved_emitters.size(); ++k) {
        const std::string& name = devs[solved_emitter_dev[k]].spec.name;
        if (std::find(wanted.begin(), wanted.end(), name) == wanted.end()) continue;
        units.push_back(field->ComputeFields({solved_emitters[k]}, Eigen::VectorXd::Ones(1)));
        s.unit_fields.push_back({name, &units.back()});
      }
    }
    for (const Dev& d : devs) {
      if (!Present(d)) continue;
      if (d.spec.emitter) {
        const auto p = Pair(d, *d.spec.emitter, "emitter");
        s.electrodes.push_back({d.spec.name, "emitter", p.plus.p_W, p.minus.p_W});
      }
      if (d.spec.receiver && !d.current) {
        const auto p = Pair(d, *d.spec.receiver, "receiver");
        s.electrodes.push_back({d.spec.name, "receiver", p.plus.p_W, p.minus.p_W});
      }
    }
    result.times.solve += Seconds(t0);
    auto t1 = Clock::now();
    observer->OnFieldSnapshot(s);
    result.times.render += Seconds(t1);
  }

  // ---------------------------------------------------------------------------------------
  // The loop

  // Closes the interval since the last solve at time t: solve, then let the devices catch up.
  void SolveAndAdvance(double t) {
    Solve(t);
    AdvanceDevices(t);
    prev = next;
  }

  void ApplyBodyEvent(const EventSpec& e, double t) {
    // Close the interval with the pre-event geometry, then change it.
    SolveAndAdvance(t);
    const int b = scene.FindBody(e.target);
    switch (e.action) {
      case EventAction::kInsertBody:
        if (b >= 0 && body_id[b] < 0) {
          InsertBody(b, e.position, e.orientation_deg);
          Solve(t);
          prev = next;
          for (Dev& d : devs) {
            if (d.body == b && d.spec.enabled) SwitchOn(d, t);
          }
        }
        break;
      case EventAction::kRemoveBody:
        if (b >= 0 && body_id[b] >= 0) {
          world->RemoveBody(body_id[b]);
          body_id[b] = -1;
          field_dirty = true;
          for (Dev& d : devs) {
            if (d.body == b) SwitchOff(d, t);
          }
        }
        break;
      case EventAction::kSet:
        if (e.target == "tank") {
          SHOAL_CHECK(e.parameter == "water_conductivity") << e.parameter;
          scene.tank.water_conductivity = e.value;
          BuildField();
        } else {
          SHOAL_CHECK(b >= 0) << e.target;
          BodySpec& s = scene.bodies[b];
          if (e.parameter == "conductivity") {
            s.insulating = false;
            s.conductivity = e.value;
          } else if (e.parameter == "buoyancy") {
            s.buoyancy = e.value;
          } else if (e.parameter == "drag_coefficient") {
            s.drag_coefficient = e.value;
          } else {
            throw InputError(e.loc.Of("parameter"), "event 'set' on body '" + s.name +
                                                        "': unknown parameter '" + e.parameter + "'");
          }
          if (body_id[b] >= 0) {
            world->SetHydro(body_id[b], MakeBodyModel(scene, s, options).hydro);
          }
        }
        field_dirty = true;
        break;
      default: SHOAL_CHECK(false) << "device event in the body queue"; break;
    }
    if (field_dirty) {
      Solve(t);
      prev = next;
    }
  }

  void Loop() {
    const double dt = scene.simulation.dt;
    const double duration = scene.simulation.duration;
    const long steps = std::max(1L, static_cast<long>(std::llround(duration / dt)));
    auto wall0 = Clock::now();
    auto last_progress = wall0;

    // t = 0: first solve, switch on the enabled devices (self-calibration sees the geometry).
    Solve(0.0);
    prev = next;
    for (Dev& d : devs) {
      if (d.spec.enabled) SwitchOn(d, 0.0);
    }
    Snapshot(0.0, "start");

    for (long k = 0; k < steps; ++k) {
      const double t0 = k * dt;
      const double t1 = (k + 1 == steps) ? duration : (k + 1) * dt;
      if (options.stop_requested && options.stop_requested->load()) {
        result.status = RunStatus::kInterrupted;
        result.message = "interrupted by a signal at t = " + std::to_string(t0) + " s";
        return;
      }
      while (next_body_event < body_events.size() && body_events[next_body_event].time <= t0) {
        ApplyBodyEvent(body_events[next_body_event++], t0);
      }
      auto tp = Clock::now();
      world->Step(t1 - t0);
      result.times.physics += Seconds(tp);
      result.max_contacts = std::max(result.max_contacts, world->num_contacts());
      ++result.physics_steps;
      ++steps_since_solve;
      bool map_due = false;
      while (!map_times.empty() && map_times.front() <= t1 + 1e-12) {
        map_due = true;
        map_times.erase(map_times.begin());
      }
      const bool last = k + 1 == steps;
      const bool every = scene.field.resolve_every > 0 && steps_since_solve >= scene.field.resolve_every;
      if (last || map_due || every || field_dirty || GeometryMoved()) {
        SolveAndAdvance(t1);
        if (map_due && !last) Snapshot(t1, "field_map");
      }
      result.sim_time = time;
      if (observer && Seconds(last_progress) > 0.25) {
        last_progress = Clock::now();
        observer->OnProgress({t1, duration, Seconds(wall0), result.field.resolves});
      }
    }
    Snapshot(duration, "end");
    result.sim_time = duration;
  }
};

Simulation::Simulation(const SceneSpec& scene, const RunOptions& options)
    : impl_(std::make_unique<Impl>(scene, options)) {
  impl_->Build();
}

Simulation::~Simulation() = default;

void Simulation::Run(RunObserver* observer) {
  impl_->observer = observer;
  auto t0 = Clock::now();
  try {
    impl_->Loop();
  } catch (const NumericalError& e) {
    impl_->result.status = RunStatus::kFailed;
    impl_->result.message = e.what();
    impl_->result.exit_code = 3;
  } catch (const InputError& e) {
    impl_->result.status = RunStatus::kFailed;
    impl_->result.message = e.what();
    impl_->result.exit_code = 2;
  }
  RunResult& r = impl_->result;
  if (r.status == RunStatus::kInterrupted) r.exit_code = 130;
  r.physics_substeps = impl_->world->num_substeps();
  r.sim_time = impl_->time;
  r.times.total = Seconds(t0);
  for (size_t i = 0; i < impl_->devs.size(); ++i) {
    const Dev& d = impl_->devs[i];
    DeviceRecord& rec = r.devices[i];
    rec.k_dac = d.hw.dac.k_dac;
    const osc::K1Compensation& k1 = d.map.k1;
    if (k1.strategy == osc::K1Strategy::kConstant) {
      rec.k1_positive = rec.k1_negative = k1.k1;
    } else {
      rec.k1_positive = k1.Evaluate(1e-3);
      rec.k1_negative = k1.Evaluate(-1e-3);
    }
    if (d.mirror || d.current || (d.k1_auto && d.calibrations == 0)) rec.k1_source = "none";
  }
}

const RunResult& Simulation::result() const { return impl_->result; }

}  // namespace shoal::engine
