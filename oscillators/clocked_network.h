#pragma once
/// Event-driven asynchronous simulation of devices on their own clocks (hardware experiments,
/// Part 3/4).
///
/// Devices tick at their own times (clock.h). Ticks are processed in time order (ties: lower
/// device index first). At a tick of device i at time t:
/// - kOscillator: sets its emission xi^o = f(x) (quantised by the DAC mapping if given; this
///   starts its pulse), reads received_i(t) = transform_i(sum_j G(i, j, t) s_j(t)) where s_j(t)
///   is what emitter j outputs at t (its own new pulse included, G(i, i) is the self path that
///   k1 compensates), then updates x by eq:gen3 (device.h). "write x into the DAC, read the
///   ADC, iterate the map" (Sec. III).
/// - kMirror (Part 4): switches its own emission off, reads received_i(t), stores it, then
///   emits mirror_gain * (value read mirror_delay ticks earlier; 0 until available).
///   mirror_delay = 1, gain = -1: the paper's mirror "returns -x_{n-1}".
/// - kReceiver: only reads (the measuring device of fig:measurementField).
/// A device emits only between its on_time and off_time (switched on at 2 s, etc.); outside it
/// does not tick. Gains come from a settable matrix (SetGains) or a callback G(i, j, t)
/// (SetGainFunction) for time-varying physics; the received value passes an optional
/// transform (the engine's analog chain: amplifier, asymmetric gain, noise, ADC).

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "oscillators/clock.h"
#include "oscillators/dac.h"
#include "oscillators/device.h"
#include "oscillators/status.h"

namespace shoal::osc {

/// What a device does at its ticks.
enum class DeviceRole { kOscillator, kMirror, kReceiver };
std::string_view ToString(DeviceRole role);        ///< "oscillator" / "mirror" / "receiver"
DeviceRole ParseDeviceRole(std::string_view name);  ///< throws shoal::InputError

/// One clocked device.
struct ClockedDeviceSpec {
  DeviceRole role = DeviceRole::kOscillator;
  DeviceSpec device;                 ///< map, alpha, k2, k1 (kOscillator)
  ClockSpec clock;
  double x0 = 0.1;                   ///< initial state (kOscillator)
  std::optional<DacMapping> dac;     ///< quantise the emission to DAC codes when set
  int mirror_delay = 1;              ///< kMirror: gamma >= 0 [ticks]
  double mirror_gain = -1.0;         ///< kMirror: gain of the returned value
  double on_time = 0.0;              ///< [s] device active from (its first tick >= on_time)
  double off_time = std::numeric_limits<double>::infinity();  ///< [s] inactive from
  double divergence_threshold = kDefaultDivergenceThreshold;  ///< > 0
  /// Throws shoal::InputError naming the field.
  void Validate(std::string_view where = "device") const;
};

/// A whole clocked network.
struct ClockedNetworkSpec {
  std::vector<ClockedDeviceSpec> devices;  ///< >= 1
  Eigen::MatrixXd gains;                   ///< m x m, G(i, j): emitter j -> receiver i
  /// Throws shoal::InputError naming the field (e.g. "clocked.devices[2].clock.period").
  void Validate(std::string_view where = "clocked") const;
};

/// What happened at one tick (observer callback).
struct TickRecord {
  int device = 0;
  int64_t tick = 0;          ///< tick index k of that device
  double time = 0.0;         ///< [s]
  double x = 0.0;            ///< state after the tick (kOscillator)
  double emitted = 0.0;      ///< value emitted from this tick on
  double received = 0.0;     ///< value read at this tick (after transform)
};

/// The event-driven simulator. Not thread-safe; copyable.
class ClockedNetwork {
 public:
  /// Gains G(receiver, emitter, t).
  using GainFunction = std::function<double(int receiver, int emitter, double t)>;
  /// Analog chain on the received sum: returns the value the device reads.
  using ReceiveTransform = std::function<double(int receiver, double t, double raw)>;
  using TickObserver = std::function<void(const TickRecord&)>;

  /// Validates the spec (throws shoal::InputError).
  explicit ClockedNetwork(const ClockedNetworkSpec& spec);

  int num_devices() const { return static_cast<int>(devices_.size()); }
  /// Replaces the gain matrix (m x m, finite; throws InputError). Clears a gain function.
  void SetGains(const Eigen::MatrixXd& gains);
  /// Uses G(i, j, t) from now on (overrides the matrix). Pass nullptr to go back to the matrix.
  void SetGainFunction(GainFunction gains);
  /// Sets (or clears with nullptr) the receive transform.
  void SetReceiveTransform(ReceiveTransform transform);
  /// Called after every tick (nullptr: none).
  void SetTickObserver(TickObserver observer);
  /// Changes device i's k1 compensation (e.g. after self-calibration).
  void SetK1(int device, const K1Compensation& k1);

  /// Time up to which all ticks were processed [s].
  double time() const { return time_; }
  /// Processes every tick with time <= t_end (t_end >= time(); throws InputError otherwise).
  void AdvanceTo(double t_end);
  /// Advances to t_end and samples the raw received sum of `receiver` every dt from time()
  /// (inclusive) to t_end (inclusive); "10 points per step" is dt = period / 10.
  std::vector<double> SampleReceived(int receiver, double t_end, double dt);

  /// Output of emitter j at time t (t >= its last processed tick).
  double Signal(int emitter, double t) const;
  /// Raw received sum_j G(i, j, t) s_j(t) (no transform).
  double RawReceived(int receiver, double t) const;

  double x(int i) const { return devices_[static_cast<size_t>(i)].x; }          ///< state
  double emitted(int i) const { return devices_[static_cast<size_t>(i)].value; }  ///< held value
  int64_t ticks(int i) const { return devices_[static_cast<size_t>(i)].ticks; }   ///< ticks done
  /// kDiverged with the tick index when device i left the bound (it stops and emits 0).
  RunOutcome outcome(int i) const { return devices_[static_cast<size_t>(i)].outcome; }

 private:
  struct Device {
    explicit Device(const ClockedDeviceSpec& s) : spec(s), clock(s.clock) {}
    ClockedDeviceSpec spec;
    Clock clock;
    double x = 0.0;
    double value = 0.0;            // emitted value held since last_tick_time
    double last_tick_time = -std::numeric_limits<double>::infinity();
    int64_t ticks = 0;             // processed ticks
    int64_t next_tick = 0;         // index of the next tick
    double next_time = 0.0;        // its time
    std::vector<double> mirror_store;  // ring of received values
    RunOutcome outcome;
  };
  double Gain(int receiver, int emitter, double t) const;
  void ProcessTick(int i);
  void ScheduleNext(Device& d);

  std::vector<Device> devices_;
  Eigen::MatrixXd gains_;
  GainFunction gain_function_;
  ReceiveTransform transform_;
  TickObserver observer_;
  double time_ = 0.0;
};

}  // namespace shoal::osc
