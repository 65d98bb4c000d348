#include "engine/device_runtime.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "common/error.h"
#include "engine/field_coupling.h"
#include "engine/self_calibration.h"
#include "oscillators/device.h"

namespace shoal::engine {
namespace {

// Random streams per device (StreamSeed(seed, {device, stream})).
enum Stream : uint64_t { kNoiseStream = 1, kJitterStream = 2, kCalibrationStream = 3 };

// Order of simultaneous actions.
enum Rank { kRankEvent = 0, kRankPulseEnd = 1, kRankTick = 2, kRankRead = 3, kRankSample = 4 };

double PulseDuration(const DeviceState& d) {
  return d.params.clock.pulse_duration.value_or(d.params.clock.period);
}

// Receiver inputs after any drive change: I_C = Y (V_C - B V_P), u_Q = A V_P + R_QC I_C.
void RefreshInputs(const Model& m, double t, State* s) {
  LinksAt(m, t, s);
  const LinkMatrices& now = s->field.now;
  for (size_t k = 0; k < m.p_dev.size(); ++k) s->v_p[k] = s->devices[m.p_dev[k]].drive;
  for (size_t k = 0; k < m.c_dev.size(); ++k) s->v_c[k] = s->devices[m.c_dev[k]].sample_v;
  if (!m.c_dev.empty()) {
    s->i_c = now.y_cc * (s->v_c - now.b_cp * s->v_p);
    for (size_t k = 0; k < m.c_dev.size(); ++k) s->devices[m.c_dev[k]].current_i = s->i_c[k];
  }
  if (m.scene.field.coupling != CouplingModel::kHardware) return;
  s->u_q = now.a_qp * s->v_p;
  if (!m.c_dev.empty()) s->u_q += now.r_qc * s->i_c;
  for (size_t k = 0; k < m.q_dev.size(); ++k) s->devices[m.q_dev[k]].receiver->SetInput(t, s->u_q[k]);
}

// The emitter outputs `emitted` (DAC-quantised) from t on, or nothing (on = false; the tick's
// emitted value is kept for the k1 term and the trace).
void SetDrive(const Model& m, int i, double t, double emitted, bool on, State* s, Recorder* rec) {
  DeviceState& d = s->devices[i];
  const int p = m.devices[i].p;
  d.signal_on = on;
  if (on) d.emitted = emitted;
  double v = 0;
  if (on && p >= 0) {
    bool clipped = false;
    const int code = DacCode(d.derived.hw.dac, emitted, &clipped);
    if (clipped) ++rec->result().devices[i].dac_clipped;
    v = DacVoltage(d.derived.hw.dac, code);
    d.emitted = code / d.derived.hw.dac.k_dac;
  }
  if (v != d.drive || p < 0) {
    d.drive = v;
    RefreshInputs(m, t, s);
  }
}

double Receive(const Model& m, int i, double t, State* s, Recorder* rec) {
  const int q = m.devices[i].q;
  if (q < 0) return 0.0;
  DeviceState& d = s->devices[i];
  if (m.scene.field.coupling == CouplingModel::kHardware) {
    RefreshInputs(m, t, s);
    const ReceiverSample sample = d.receiver->Sample(t, s->field.noise_sigma[q]);
    if (sample.saturated) ++rec->result().devices[i].saturated;
    return sample.value;
  }
  // Ideal coupling: xi^w_i = sum_j c_ij s_j(t).
  LinksAt(m, t, s);
  const Eigen::MatrixXd g = CurrentGains(m, *s);
  const bool per_dipole = m.scene.field.coupling == CouplingModel::kPerDipole;
  Eigen::VectorXd gj;
  if (per_dipole) gj = PerDipoleGains(g, m.has_receiver, m.scene.field.reduction);
  double sum = 0;
  for (int j = 0; j < m.num_devices(); ++j) {
    const DeviceState& e = s->devices[j];
    if (!e.signal_on || m.devices[j].p < 0) continue;
    const double gain = (per_dipole && j != i) ? gj[j] : g(i, j);
    sum += gain * e.emitted;
  }
  return sum;
}

void Calibrate(const Model& m, int i, double t, State* s, Recorder* rec) {
  const DeviceModel& dm = m.devices[i];
  const DeviceSpec& spec = m.scene.devices[i];
  DeviceState& d = s->devices[i];
  SelfCalibrationSetup cs;
  cs.device = d.derived.map;
  cs.x0 = d.params.oscillator.x0;
  cs.dac = d.derived.hw.dac;
  cs.receiver = d.derived.hw.receiver;
  cs.receive_scale = d.derived.receive_scale;
  LinksAt(m, t, s);
  cs.self_transfer = (dm.p >= 0 && dm.q >= 0) ? s->field.now.a_qp(dm.q, dm.p) : 0.0;
  cs.ideal = m.scene.field.coupling != CouplingModel::kHardware;
  if (cs.ideal) cs.ideal_gain = CurrentGains(m, *s)(i, i);
  cs.period = d.params.clock.period;
  cs.pulse_duration = PulseDuration(d);
  cs.read_delay = d.params.clock.read_delay;
  cs.noise_sigma = dm.q >= 0 ? s->field.noise_sigma[dm.q] : 0.0;
  cs.seed = StreamSeed(m.scene.simulation.seed,
                       {uint64_t(i), kCalibrationStream, uint64_t(d.calibrations)});
  cs.strategy = spec.calibration.strategy;
  cs.steps = spec.calibration.steps;
  cs.discard = spec.calibration.discard;
  cs.working_region_min = spec.calibration.working_region_min;
  cs.working_region_max = spec.calibration.working_region_max;
  cs.table_bins = spec.calibration.table_bins;
  const SelfCalibrationResult r = SelfCalibrate(cs);
  d.derived.map.k1 = r.k1;
  OffsetK1(d.params.oscillator.k1_offset, &d.derived.map.k1);
  ++d.calibrations;
  DeviceRecord& record = rec->result().devices[i];
  record.calibrations = d.calibrations;
  record.calibration_residual_rms = r.residual_rms;
}

double MirrorGain(const Model& m, int i, double t, State* s) {
  const DeviceState& d = s->devices[i];
  if (d.params.mirror.gain) return *d.params.mirror.gain;
  // -1 / g_hat, g_hat = the small-signal gain from the strongest emitter to the mirror.
  LinksAt(m, t, s);
  const Eigen::MatrixXd g = CurrentGains(m, *s);
  double best = 0;
  for (int j = 0; j < g.cols(); ++j) {
    if (j != i && std::abs(g(i, j)) > std::abs(best)) best = g(i, j);
  }
  if (best == 0) {
    throw InputError(d.params.mirror.loc.Of("gain"),
                     "mirror '" + m.scene.devices[i].name +
                         "': gain = auto, but no emitter reaches its receiver; give mirror.gain");
  }
  return -1.0 / best;
}

void SetMirrorGain(const Model& m, int i, double t, State* s, Recorder* rec) {
  s->devices[i].mirror_gain = MirrorGain(m, i, t, s);
  rec->result().devices[i].mirror_gain = s->devices[i].mirror_gain;
}

// Next tick from the clock (plus jitter), never before the previous tick's ADC read.
void ScheduleTick(DeviceState& d) {
  double t = d.clock->TickTime(d.tick_index);
  if (d.params.clock.jitter > 0) t += d.params.clock.jitter * d.jitter_rng.Normal();
  d.next_tick = std::max(t, d.last_tick + d.params.clock.read_delay);
}

void Read(const Model& m, int i, double t, State* s, Recorder* rec) {
  const DeviceSpec& spec = m.scene.devices[i];
  DeviceState& d = s->devices[i];
  d.pending_read = kNever;
  const double w = spec.receive ? Receive(m, i, t, s, rec) : 0.0;
  if (m.devices[i].mirror) {
    // Store, then emit gain * xi^w[n - delay] until the next tick (or the pulse end).
    d.store.push_back(w);
    const int n = static_cast<int>(d.store.size()) - 1;
    const int k = n - d.params.mirror.delay;
    const double out = (d.mirror_active && k >= 0) ? d.mirror_gain * d.store[k] : 0.0;
    d.emitted = out;
    SetDrive(m, i, t, out, d.mirror_active && spec.emit, s, rec);
    const double pulse = PulseDuration(d);
    if (d.last_tick + pulse < d.next_tick) d.pulse_end = d.last_tick + pulse;
    rec->Tick(i, d.last_tick, out, d.emitted, w);
    if (d.store.size() > 4096) d.store.erase(d.store.begin(), d.store.end() - 2048);
    return;
  }
  const double exact = osc::DeviceEmission(d.derived.map, d.x);
  const double e = spec.emit ? d.emitted : exact;
  double xn = osc::DeviceUpdate(d.derived.map, d.x, e, w);
  xn += d.params.oscillator.k3 * d.x1 + d.params.oscillator.k4 * d.x2;
  rec->Tick(i, d.last_tick, d.x, e, w);
  if (!std::isfinite(xn) || std::abs(xn) > d.params.oscillator.divergence_limit) {
    std::ostringstream os;
    os << "device '" << spec.name << "' diverged at t = " << t << " s: |x| = " << std::abs(xn)
       << " exceeds oscillator.divergence_limit = " << d.params.oscillator.divergence_limit
       << "; reduce |k2| or move the devices apart";
    throw NumericalError(os.str());
  }
  d.x2 = d.x1;
  d.x1 = d.x;
  d.x = xn;
}

void Tick(const Model& m, int i, double t, State* s, Recorder* rec) {
  DeviceState& d = s->devices[i];
  if (d.pending_read != kNever) Read(m, i, t, s, rec);  // a jittered tick met its previous read
  d.last_tick = t;
  ++d.tick_index;
  ScheduleTick(d);
  const double pulse = PulseDuration(d);
  if (m.devices[i].mirror) {
    if (d.params.mirror.off_while_reading) SetDrive(m, i, t, 0.0, false, s, rec);
  } else {
    // Write f(x_n) to the DAC: the pulse starts.
    d.emitted = osc::DeviceEmission(d.derived.map, d.x);
    SetDrive(m, i, t, d.emitted, m.scene.devices[i].emit, s, rec);
    if (pulse < d.next_tick - t) d.pulse_end = t + pulse;
  }
  d.pending_read = t + d.params.clock.read_delay;
}

// One current-mode sample: drives, port currents, and the RMS windows (each window holds
// round(rms_window / sample_period) samples, i.e. whole periods when the window allows).
void Sample(const Model& m, double t, State* s, Recorder* rec) {
  s->next_sample = s->sample_origin + static_cast<double>(++s->sample_count) * m.sample_period;
  bool any = false;
  for (int k : m.c_dev) {
    DeviceState& d = s->devices[k];
    if (!d.on) continue;
    any = true;
    const CurrentModeSpec& c = d.params.current;
    d.sample_v = c.amplitude * std::sin(2 * M_PI * c.frequency * t + c.phase_deg * M_PI / 180);
  }
  if (!any) {
    s->next_sample = kNever;
    s->sample_count = 0;
    return;
  }
  RefreshInputs(m, t, s);
  for (int k : m.c_dev) {
    DeviceState& d = s->devices[k];
    if (!d.on) continue;
    d.sum_v2 += d.sample_v * d.sample_v;
    d.sum_i2 += d.current_i * d.current_i;
    ++d.window_samples;
    const long per_window =
        std::max(1L, std::lround(d.params.current.rms_window / m.sample_period));
    if (d.window_samples >= per_window) {
      const double end = t + m.sample_period;  // the window ends where the next one starts
      const double v = std::sqrt(d.sum_v2 / d.window_samples);
      const double i = std::sqrt(d.sum_i2 / d.window_samples);
      if (!(i > 0)) {
        std::ostringstream os;
        os << "current-mode device '" << m.scene.devices[k].name << "' carries no current at t = "
           << t << " s; check its electrodes";
        throw NumericalError(os.str());
      }
      rec->RmsWindow(k, end, v, i);
      d.window_start = end;
      d.sum_v2 = d.sum_i2 = 0;
      d.window_samples = 0;
    }
  }
}

}  // namespace

std::vector<DeviceState> InitialDeviceStates(const Model& m) {
  std::vector<DeviceState> states(m.devices.size());
  for (int i = 0; i < m.num_devices(); ++i) {
    DeviceState& d = states[i];
    d.params = m.devices[i].initial;
    d.derived = DeriveDevice(m.scene.devices[i], d.params, m.options);
    d.jitter_rng = Rng(StreamSeed(m.scene.simulation.seed, {uint64_t(i), kJitterStream}));
    d.receiver.emplace(d.derived.hw.receiver, d.derived.receive_scale,
                       StreamSeed(m.scene.simulation.seed, {uint64_t(i), kNoiseStream}));
  }
  return states;
}

void SwitchOn(const Model& m, int i, double t, State* s, Recorder* rec) {
  DeviceState& d = s->devices[i];
  if (d.on || !DevicePresent(m, *s, i)) return;
  const DeviceModel& dm = m.devices[i];
  d.on = true;
  if (dm.current) {
    d.window_start = t;
    d.sum_v2 = d.sum_i2 = 0;
    d.window_samples = 0;
    if (s->next_sample == kNever) {
      s->next_sample = s->sample_origin = t;
      s->sample_count = 0;
    }
    return;
  }
  if (d.derived.k1_auto && !dm.mirror && dm.p >= 0 && dm.q >= 0 &&
      (d.calibrations == 0 || m.scene.devices[i].calibration.on_switch_on)) {
    Calibrate(m, i, t, s, rec);
  }
  d.x = d.x1 = d.x2 = d.params.oscillator.x0;
  d.store.clear();
  osc::ClockSpec cs;
  cs.period = d.params.clock.period;
  cs.frequency_offset = d.params.clock.frequency_offset;
  cs.drift = d.params.clock.drift;
  cs.start_time = t + d.params.clock.start_phase * d.params.clock.period;
  cs.pulse_duration = PulseDuration(d);
  d.clock.emplace(cs);
  d.tick_index = 0;
  ScheduleTick(d);
  if (dm.mirror) SetMirrorGain(m, i, t, s, rec);
}

void SwitchOff(const Model& m, int i, double t, State* s, Recorder* rec) {
  DeviceState& d = s->devices[i];
  if (!d.on) return;
  d.on = false;
  d.next_tick = d.pending_read = d.pulse_end = kNever;
  d.sample_v = 0;
  SetDrive(m, i, t, 0.0, false, s, rec);
  if (m.devices[i].current) RefreshInputs(m, t, s);
}

void SetDeviceParameter(const Model& m,
                        int i,
                        std::string_view name,
                        double value,
                        const SourceLocation& where,
                        State* s,
                        Recorder* rec,
                        bool* contact_changed) {
  const DeviceSpec& spec = m.scene.devices[i];
  DeviceState& d = s->devices[i];
  const ParameterChange change = SetParameter(name, value, where, spec.name, &d.params);
  const osc::K1Compensation k1 = d.derived.map.k1;
  const bool k1_auto = d.derived.k1_auto;
  d.derived = DeriveDevice(spec, d.params, m.options);
  d.receiver->SetModel(d.derived.hw.receiver, d.derived.receive_scale);
  if (k1_auto && !d.params.oscillator.k1) {  // keep the calibrated k1
    d.derived.map.k1 = k1;
    d.derived.k1_auto = true;
  }
  if (name == "mirror.gain" && d.on) {
    d.mirror_gain = value;
    rec->result().devices[i].mirror_gain = value;
  }
  if (change.contact && contact_changed) *contact_changed = true;
  if (change.clock && d.on && !m.devices[i].current) {
    osc::ClockSpec cs = d.clock->spec();
    cs.period = d.params.clock.period;
    cs.frequency_offset = d.params.clock.frequency_offset;
    cs.drift = d.params.clock.drift;
    cs.start_time = std::max(s->time, d.next_tick == kNever ? s->time : d.next_tick);
    d.clock.emplace(cs);
    d.tick_index = 0;
    ScheduleTick(d);
  }
}

void ApplyDeviceEvent(const Model& m,
                      const EventSpec& e,
                      double t,
                      State* s,
                      Recorder* rec,
                      bool* contact_changed) {
  const int i = m.scene.FindDevice(e.target);
  SHOAL_CHECK(i >= 0) << e.target;
  DeviceState& d = s->devices[i];
  switch (e.action) {
    case EventAction::kDeviceOn: SwitchOn(m, i, t, s, rec); break;
    case EventAction::kDeviceOff: SwitchOff(m, i, t, s, rec); break;
    case EventAction::kMirrorOn:
      // "The mirror device D1 is turned on" (fig:3DevMirror): a mirror that is switched off
      // is switched on as well, then reflects from this instant.
      d.mirror_active = true;
      if (!d.on) SwitchOn(m, i, t, s, rec);
      if (d.on) SetMirrorGain(m, i, t, s, rec);
      break;
    case EventAction::kMirrorOff:
      d.mirror_active = false;
      if (d.on) SetDrive(m, i, t, 0.0, false, s, rec);
      break;
    case EventAction::kSet:
      s->time = t;
      SetDeviceParameter(m, i, e.parameter, e.value, e.loc.Of("parameter"), s, rec,
                         contact_changed);
      break;
    default: SHOAL_CHECK(false) << "body event in the device queue"; break;
  }
}

void AdvanceDevices(const Model& m, double t_end, State* s, Recorder* rec) {
  const auto t0 = std::chrono::steady_clock::now();
  while (true) {
    double best = kNever;
    int rank = 99, who = -1;
    auto consider = [&](double t, int r, int i) {
      if (t < best || (t == best && (r < rank || (r == rank && i < who)))) {
        best = t;
        rank = r;
        who = i;
      }
    };
    if (s->next_device_event < m.device_events.size()) {
      consider(m.device_events[s->next_device_event].time, kRankEvent, -1);
    }
    for (int i = 0; i < m.num_devices(); ++i) {
      const DeviceState& d = s->devices[i];
      consider(d.pulse_end, kRankPulseEnd, i);
      consider(d.next_tick, kRankTick, i);
      consider(d.pending_read, kRankRead, i);
    }
    consider(s->next_sample, kRankSample, -1);
    if (!(best <= t_end)) break;
    s->time = best;
    switch (rank) {
      case kRankEvent: {
        bool contact = false;
        ApplyDeviceEvent(m, m.device_events[s->next_device_event++], best, s, rec, &contact);
        if (contact) s->field.dirty = true;
        break;
      }
      case kRankPulseEnd:
        s->devices[who].pulse_end = kNever;
        SetDrive(m, who, best, 0.0, false, s, rec);
        break;
      case kRankTick: Tick(m, who, best, s, rec); break;
      case kRankRead: Read(m, who, best, s, rec); break;
      case kRankSample: Sample(m, best, s, rec); break;
    }
  }
  s->time = t_end;
  rec->result().times.oscillators +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void FinishDeviceRecords(const Model& m, const State& s, Recorder* rec) {
  for (int i = 0; i < m.num_devices(); ++i) {
    const DeviceState& d = s.devices[i];
    const DeviceModel& dm = m.devices[i];
    DeviceRecord& r = rec->result().devices[i];
    r.k_dac = d.derived.hw.dac.k_dac;
    const osc::K1Compensation& k1 = d.derived.map.k1;
    if (k1.strategy == osc::K1Strategy::kConstant) {
      r.k1_positive = r.k1_negative = k1.k1;
    } else {
      r.k1_positive = k1.Evaluate(1e-3);
      r.k1_negative = k1.Evaluate(-1e-3);
    }
    r.k1_source = m.scene.devices[i].oscillator.k1 ? "scene" : "self-calibration";
    if (dm.mirror || dm.current || (d.derived.k1_auto && d.calibrations == 0)) r.k1_source = "none";
  }
}

}  // namespace shoal::engine
