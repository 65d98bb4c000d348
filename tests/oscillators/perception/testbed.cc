#include "tests/oscillators/perception/testbed.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "common/random.h"
#include "oscillators/clock.h"
#include "oscillators/map.h"

namespace shoal::testbed {

namespace {
osc::ClockSpec ClockOf(const TestbedDevice& d) {
  osc::ClockSpec c;
  c.period = d.period;
  c.frequency_offset = d.frequency_offset;
  c.start_time = d.start_time;
  c.pulse_duration = d.pulse_duration;
  return c;
}
}  // namespace

Testbed::Testbed(const TestbedSpec& spec) : spec_(spec) {
  const int m = static_cast<int>(spec.devices.size());
  SHOAL_CHECK(spec.g.rows() == m && spec.g.cols() == m) << spec.g.rows() << "x" << spec.g.cols();
  devs_.resize(static_cast<size_t>(m));
  for (int i = 0; i < m; ++i) {
    Dev& d = devs_[i];
    d.spec = spec.devices[i];
    d.map = d.spec.map;
    d.vu = engine::VoltsPerUnit(d.spec.hw.dac);
    d.s = d.spec.hw.receive_scale > 0 ? d.spec.hw.receive_scale : d.vu;
    const engine::ReceiverModel& r = d.spec.hw.receiver;
    d.gm = r.gain * 0.5 * (r.gain_positive + r.gain_negative);
    d.rx = std::make_unique<engine::Receiver>(r, d.s, StreamSeed(spec.seed, {uint64_t(i), 1}));
    d.x = d.spec.x0;
    // First tick at or after on_time.
    const osc::Clock clock(ClockOf(d.spec));
    int64_t k = 0;
    while (clock.TickTime(k) < d.spec.on_time) ++k;
    d.k = k;
    d.next_tick = clock.TickTime(k);
  }
  SetGains(spec.g);
  // Self-calibration of k1, alone in the water (engine/self_calibration.h).
  for (int i = 0; i < m; ++i) {
    Dev& d = devs_[i];
    if (!d.spec.calibrate) continue;
    engine::SelfCalibrationSetup cs;
    cs.device = d.map;
    cs.x0 = d.spec.x0;
    cs.dac = d.spec.hw.dac;
    cs.receiver = d.spec.hw.receiver;
    cs.receive_scale = d.s;
    cs.self_transfer = a_(i, i);
    cs.period = d.spec.period;
    cs.pulse_duration = d.spec.pulse_duration;
    cs.read_delay = d.spec.read_delay;
    cs.noise_sigma = d.spec.noise_sigma;
    cs.seed = StreamSeed(spec.seed, {uint64_t(i), 3});
    cs.strategy = d.spec.strategy;
    cs.steps = d.spec.calibration_steps;
    cs.discard = d.spec.calibration_discard;
    d.cal = engine::SelfCalibrate(cs);
    d.map.k1 = d.cal.k1;
  }
}

osc::perception::SelfCalibrationReplay Testbed::Replay(int i) const {
  const Dev& d = devs_[i];
  osc::perception::SelfCalibrationReplay r;
  r.map = d.map.map;
  r.alpha = d.map.alpha;
  r.x0 = d.spec.x0;
  r.steps = d.spec.calibration_steps;
  r.discard = d.spec.calibration_discard;
  r.k_dac = d.spec.hw.dac.k_dac;
  r.dac_bits = d.spec.hw.dac.bits;
  r.receiver = ReplicaSpec(i);
  return r;
}

osc::perception::ReceiverReplicaSpec Testbed::ReplicaSpec(int i) const {
  const Dev& d = devs_[i];
  osc::perception::ReceiverReplicaSpec r;
  r.period = d.spec.period;
  r.pulse_duration = d.spec.pulse_duration;
  r.read_delay = d.spec.read_delay;
  r.highpass_cutoff = d.spec.hw.receiver.highpass_cutoff;
  r.gain_positive = d.spec.hw.receiver.gain_positive;
  r.gain_negative = d.spec.hw.receiver.gain_negative;
  r.saturation = std::min(d.spec.hw.receiver.input_range, d.spec.hw.receiver.adc_range) / d.s;
  return r;
}

double Testbed::offset_map_units(int i) const {
  return devs_[i].spec.hw.receiver.offset / devs_[i].s;
}

double Testbed::TickTime(const Dev& d, int64_t k) const {
  return osc::Clock(ClockOf(d.spec)).TickTime(k);
}

void Testbed::SetGains(const Eigen::MatrixXd& g) {
  const int m = num_devices();
  SHOAL_CHECK(g.rows() == m && g.cols() == m) << g.rows() << "x" << g.cols();
  g_ = g;
  a_.resize(m, m);
  // g_ij = A_ij G_i V_u,j / S_i (engine/coupling.h).
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) a_(i, j) = g(i, j) * devs_[i].s / (devs_[i].gm * devs_[j].vu);
  }
}

void Testbed::Refresh(double t) {
  for (int i = 0; i < num_devices(); ++i) {
    double u = 0;
    for (int j = 0; j < num_devices(); ++j) u += a_(i, j) * devs_[j].drive;
    devs_[i].rx->SetInput(t, u);
  }
}

void Testbed::Run(double t_end, const std::function<void(const TestbedTick&)>& observer) {
  enum { kStep = 0, kPulseEnd = 1, kTick = 2, kRead = 3 };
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
    if (next_step_ < spec_.steps.size()) consider(spec_.steps[next_step_].time, kStep, -1);
    for (int i = 0; i < num_devices(); ++i) {
      consider(devs_[i].pulse_end, kPulseEnd, i);
      consider(devs_[i].next_tick, kTick, i);
      consider(devs_[i].pending_read, kRead, i);
    }
    if (!(best <= t_end)) break;
    if (rank == kStep) {
      SetGains(spec_.steps[next_step_++].g);
      Refresh(best);
      continue;
    }
    Dev& d = devs_[who];
    if (rank == kPulseEnd) {
      d.pulse_end = kInf;
      d.drive = 0;
      Refresh(best);
    } else if (rank == kTick) {
      // Write f(x_n) to the DAC; the pulse starts (engine Tick / SetDrive).
      const double exact = osc::DeviceEmission(d.map, d.x);
      bool clipped = false;
      const int code = engine::DacCode(d.spec.hw.dac, exact, &clipped);
      d.e = code / d.spec.hw.dac.k_dac;
      d.drive = d.spec.emit ? engine::DacVoltage(d.spec.hw.dac, code) : 0.0;
      d.last_tick = best;
      ++d.k;
      d.next_tick = TickTime(d, d.k);
      if (d.spec.emit && d.spec.pulse_duration < d.next_tick - best) {
        d.pulse_end = best + d.spec.pulse_duration;
      }
      d.pending_read = best + d.spec.read_delay;
      Refresh(best);
    } else {
      d.pending_read = kInf;
      const engine::ReceiverSample s = d.rx->Sample(best, d.spec.noise_sigma);
      TestbedTick rec;
      rec.device = who;
      rec.tick = d.k - 1;
      rec.sample = {d.last_tick, d.x, d.e, s.value};
      rec.saturated = s.saturated;
      double sum = 0;
      for (int j = 0; j < num_devices(); ++j) {
        if (j != who && devs_[j].spec.emit) sum += g_(who, j);
      }
      rec.coupling_sum = sum;
      rec.total_gain = sum + g_(who, who);
      const double next = osc::DeviceUpdate(d.map, d.x, d.e, s.value);
      if (!std::isfinite(next) || std::abs(next) > 1e3) {
        throw NumericalError("testbed: device " + std::to_string(who) +
                             " diverged at t = " + std::to_string(best));
      }
      d.x = next;
      if (observer) observer(rec);
    }
  }
}

}  // namespace shoal::testbed
