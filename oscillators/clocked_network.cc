#include "oscillators/clocked_network.h"

#include <cmath>

#include <fmt/format.h>

#include "oscillators/internal/enum_names.h"
#include "oscillators/internal/validate.h"

namespace shoal::osc {

std::string_view ToString(DeviceRole role) {
  switch (role) {
    case DeviceRole::kOscillator:
      return "oscillator";
    case DeviceRole::kMirror:
      return "mirror";
    case DeviceRole::kReceiver:
      return "receiver";
  }
  return "?";
}

DeviceRole ParseDeviceRole(std::string_view name) {
  static constexpr DeviceRole kAll[] = {DeviceRole::kOscillator, DeviceRole::kMirror,
                                        DeviceRole::kReceiver};
  return internal::ParseEnum("role", name, kAll, &ToString);
}

void ClockedDeviceSpec::Validate(std::string_view where) const {
  device.Validate(fmt::format("{}.device", where));
  clock.Validate(fmt::format("{}.clock", where));
  internal::CheckFinite(where, "x0", x0);
  if (dac.has_value()) dac->Validate(fmt::format("{}.dac", where));
  internal::CheckIntRange(where, "mirror_delay", mirror_delay, 0, 1000000);
  internal::CheckFinite(where, "mirror_gain", mirror_gain);
  internal::CheckNonNegative(where, "on_time", on_time);
  if (!(off_time > on_time)) {
    internal::Fail(where, "off_time", fmt::format("{}", off_time), fmt::format("> on_time = {}", on_time));
  }
  internal::CheckPositive(where, "divergence_threshold", divergence_threshold);
}

namespace {
void CheckGains(std::string_view where, const Eigen::MatrixXd& g, Eigen::Index m) {
  if (g.rows() != m || g.cols() != m) {
    internal::Fail(where, "gains", fmt::format("{}x{}", g.rows(), g.cols()),
                   fmt::format("{0}x{0} (number of devices)", m));
  }
  if (!g.allFinite()) internal::Fail(where, "gains", "non-finite entry", "finite");
}
}  // namespace

void ClockedNetworkSpec::Validate(std::string_view where) const {
  if (devices.empty()) internal::Fail(where, "devices.size()", "0", ">= 1");
  for (size_t i = 0; i < devices.size(); ++i) devices[i].Validate(fmt::format("{}.devices[{}]", where, i));
  CheckGains(where, gains, static_cast<Eigen::Index>(devices.size()));
}

ClockedNetwork::ClockedNetwork(const ClockedNetworkSpec& spec) : gains_(spec.gains) {
  spec.Validate();
  for (const ClockedDeviceSpec& ds : spec.devices) {
    Device d(ds);
    d.x = ds.x0;
    d.mirror_store.assign(static_cast<size_t>(ds.mirror_delay + 1), 0.0);
    // First tick at or after on_time: binary search on the monotone tick times.
    int64_t lo = 0, hi = 1;
    while (d.clock.TickTime(hi) < ds.on_time && hi < (int64_t{1} << 60)) hi *= 2;
    if (d.clock.TickTime(0) >= ds.on_time) hi = 0;
    while (lo < hi) {
      const int64_t mid = lo + (hi - lo) / 2;
      if (d.clock.TickTime(mid) >= ds.on_time) {
        hi = mid;
      } else {
        lo = mid + 1;
      }
    }
    d.next_tick = lo;
    devices_.push_back(std::move(d));
    ScheduleNext(devices_.back());
  }
}

void ClockedNetwork::ScheduleNext(Device& d) {
  const double t = d.clock.TickTime(d.next_tick);
  d.next_time = (t >= d.spec.off_time || !d.outcome.ok()) ? std::numeric_limits<double>::infinity() : t;
}

void ClockedNetwork::SetGains(const Eigen::MatrixXd& gains) {
  CheckGains("clocked", gains, num_devices());
  gains_ = gains;
  gain_function_ = nullptr;
}
void ClockedNetwork::SetGainFunction(GainFunction gains) { gain_function_ = std::move(gains); }
void ClockedNetwork::SetReceiveTransform(ReceiveTransform transform) { transform_ = std::move(transform); }
void ClockedNetwork::SetTickObserver(TickObserver observer) { observer_ = std::move(observer); }
void ClockedNetwork::SetK1(int device, const K1Compensation& k1) {
  internal::CheckIntRange("clocked", "device", device, 0, num_devices() - 1);
  k1.Validate(fmt::format("clocked.devices[{}].device.k1", device));
  devices_[static_cast<size_t>(device)].spec.device.k1 = k1;
}

double ClockedNetwork::Gain(int receiver, int emitter, double t) const {
  return gain_function_ ? gain_function_(receiver, emitter, t) : gains_(receiver, emitter);
}

double ClockedNetwork::Signal(int emitter, double t) const {
  const Device& d = devices_[static_cast<size_t>(emitter)];
  if (t >= d.spec.off_time || !d.outcome.ok()) return 0.0;
  return d.clock.Output(d.value, d.last_tick_time, t);
}

double ClockedNetwork::RawReceived(int receiver, double t) const {
  double sum = 0.0;
  for (int j = 0; j < num_devices(); ++j) {
    const double s = Signal(j, t);
    if (s != 0.0) sum += Gain(receiver, j, t) * s;
  }
  return sum;
}

void ClockedNetwork::ProcessTick(int i) {
  Device& d = devices_[static_cast<size_t>(i)];
  const double t = d.next_time;
  const int64_t k = d.next_tick;
  TickRecord rec{i, k, t, d.x, 0.0, 0.0};
  auto read = [&]() {
    const double raw = RawReceived(i, t);
    return transform_ ? transform_(i, t, raw) : raw;
  };
  switch (d.spec.role) {
    case DeviceRole::kOscillator: {
      // Write the DAC (pulse starts), read the ADC, iterate the map (Sec. III).
      double e = DeviceEmission(d.spec.device, d.x);
      if (d.spec.dac.has_value() && std::isfinite(e)) e = d.spec.dac->Quantise(e);
      d.value = e;
      d.last_tick_time = t;
      const double w = read();
      const double next = DeviceUpdate(d.spec.device, d.x, e, w);
      rec.emitted = e;
      rec.received = w;
      if (!(std::fabs(next) <= d.spec.divergence_threshold)) {
        d.outcome = {RunStatus::kDiverged, k + 1};
        d.value = 0.0;
      } else {
        d.x = next;
      }
      rec.x = d.x;
      break;
    }
    case DeviceRole::kMirror: {
      // Emission off while reading; store; return the value read mirror_delay ticks ago.
      d.value = 0.0;
      d.last_tick_time = t;
      const double w = read();
      const size_t size = d.mirror_store.size();
      d.mirror_store[static_cast<size_t>(k) % size] = w;
      const int64_t done = d.ticks + 1;  // values stored so far, this one included
      const double back = done > d.spec.mirror_delay
                              ? d.mirror_store[static_cast<size_t>(k - d.spec.mirror_delay) % size]
                              : 0.0;
      d.value = d.spec.mirror_gain * back;
      rec.emitted = d.value;
      rec.received = w;
      break;
    }
    case DeviceRole::kReceiver: {
      d.value = 0.0;
      d.last_tick_time = t;
      rec.received = read();
      break;
    }
  }
  ++d.ticks;
  ++d.next_tick;
  ScheduleNext(d);
  if (observer_) observer_(rec);
}

void ClockedNetwork::AdvanceTo(double t_end) {
  if (!(t_end >= time_)) {
    internal::Fail("clocked", "t_end", fmt::format("{}", t_end), fmt::format(">= current time {}", time_));
  }
  for (;;) {
    int best = -1;
    double best_time = std::numeric_limits<double>::infinity();
    for (int i = 0; i < num_devices(); ++i) {  // ties: lowest index first
      const double t = devices_[static_cast<size_t>(i)].next_time;
      if (t < best_time) {
        best_time = t;
        best = i;
      }
    }
    if (best < 0 || best_time > t_end) break;
    ProcessTick(best);
  }
  time_ = t_end;
}

std::vector<double> ClockedNetwork::SampleReceived(int receiver, double t_end, double dt) {
  internal::CheckIntRange("clocked", "receiver", receiver, 0, num_devices() - 1);
  internal::CheckPositive("clocked", "dt", dt);
  if (!(t_end >= time_)) {
    internal::Fail("clocked", "t_end", fmt::format("{}", t_end), fmt::format(">= current time {}", time_));
  }
  std::vector<double> out;
  const double t0 = time_;
  const int64_t n = static_cast<int64_t>(std::floor((t_end - t0) / dt * (1.0 + 1e-12)));
  out.reserve(static_cast<size_t>(n + 1));
  for (int64_t k = 0; k <= n; ++k) {
    const double t = t0 + static_cast<double>(k) * dt;
    AdvanceTo(t);
    out.push_back(RawReceived(receiver, t));
  }
  AdvanceTo(t_end);
  return out;
}

}  // namespace shoal::osc
