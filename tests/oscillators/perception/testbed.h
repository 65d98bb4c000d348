#pragma once
/// Forward model for validating the perception estimators: potential-mode devices with a
/// known small-signal gain matrix g (receiver i x emitter j, diagonal = own path), each on
/// its own clock, driving through its DAC and reading through the engine's receiver chain
/// (engine/hardware_chain.h: high-pass, asymmetric amplifier, offset, noise, saturation,
/// ADC), self-calibrated by the engine's own routine (engine/self_calibration.h) and updated
/// by eq:gen3 (osc::DeviceUpdate).
///
/// The device loop follows the engine's (engine/simulation.cc): per device a tick writes
/// f(x_n) to the DAC (the pulse starts), the ADC reads read_delay later, x is updated; a
/// pulse shorter than the time to the next tick returns to zero; simultaneous actions run in
/// the order gain change < pulse end < tick < read, then by device index. Receiver input
/// volts u_i = sum_j A_ij V_j with A_ij = g_ij S_i / (G_i V_u,j) (engine/coupling.h inverted),
/// so g is exactly the engine's `gain` of couplings.csv. The truth of `coupling_sum` is
/// sum_{j != i} g_ij over the emitting devices.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include "engine/hardware_chain.h"
#include "engine/scene_spec.h"
#include "engine/self_calibration.h"
#include "oscillators/device.h"
#include "oscillators/perception/device_tick.h"
#include "oscillators/perception/self_path.h"

namespace shoal::testbed {

/// One device of the testbed.
struct TestbedDevice {
  osc::DeviceSpec map;  ///< alpha, k2; k1 from the self-calibration when `calibrate`
  double x0 = 0.1;
  double period = 2e-3;           ///< [s]
  double frequency_offset = 0.0;  ///< [Hz]
  double start_time = 0.0;        ///< first tick [s]
  double pulse_duration = 2e-3;   ///< [s]
  double read_delay = 1e-4;       ///< [s]
  engine::HardwareModel hw;       ///< dac (k_dac > 0), receiver chain; receive_scale 0 = V_u
  double noise_sigma = 0.005;     ///< receiver noise [V]
  bool calibrate = true;          ///< k1 by engine::SelfCalibrate (alone, at t = 0)
  engine::CalibrationStrategy strategy = engine::CalibrationStrategy::kSign;
  int calibration_steps = 64, calibration_discard = 16;
  bool emit = true;
  double on_time = 0.0;  ///< [s] ticks from the first clock tick >= on_time
};

/// A change of the gain matrix at `time` (obstacle, move).
struct GainStep {
  double time = 0.0;
  Eigen::MatrixXd g;
};

struct TestbedSpec {
  std::vector<TestbedDevice> devices;
  Eigen::MatrixXd g;            ///< m x m small-signal gains, g(i, i) = own path
  std::vector<GainStep> steps;  ///< in time order
  uint64_t seed = 1;
};

/// What a device saw at one tick, plus the truth at that instant.
struct TestbedTick {
  int device = 0;
  int64_t tick = 0;
  osc::perception::DeviceTick sample;
  double coupling_sum = 0.0;  ///< truth: sum_{j != i, emitting} g_ij(t)
  double total_gain = 0.0;    ///< truth: g_ii + coupling_sum
  bool saturated = false;
};

class Testbed {
 public:
  /// Builds the devices and runs their self-calibration (throws what SelfCalibrate throws).
  explicit Testbed(const TestbedSpec& spec);

  int num_devices() const { return static_cast<int>(devs_.size()); }
  /// The self-calibration of device i (k1 fitted per sign).
  const engine::SelfCalibrationResult& calibration(int i) const { return devs_[i].cal; }
  /// What device i knows of its own calibration, for osc::perception::SelfPathFrom*.
  osc::perception::SelfCalibrationReplay Replay(int i) const;
  /// The device's replica of its receiver (no saturation level: set by the caller if wanted).
  osc::perception::ReceiverReplicaSpec ReplicaSpec(int i) const;
  /// Offset of device i's receiver in map units (b = offset / S_i).
  double offset_map_units(int i) const;

  /// Runs to t_end calling `observer` after every read.
  void Run(double t_end, const std::function<void(const TestbedTick&)>& observer);

 private:
  struct Dev {
    TestbedDevice spec;
    osc::DeviceSpec map;
    engine::SelfCalibrationResult cal;
    double vu = 1, s = 1, gm = 1;
    std::unique_ptr<engine::Receiver> rx;
    double x = 0, e = 0, drive = 0;
    int64_t k = 0;
    double next_tick = 0, pending_read = kInf, pulse_end = kInf, last_tick = 0;
  };
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  double TickTime(const Dev& d, int64_t k) const;
  void SetGains(const Eigen::MatrixXd& g);
  void Refresh(double t);

  TestbedSpec spec_;
  std::vector<Dev> devs_;
  Eigen::MatrixXd g_, a_;  // gains and receiver volts per drive volt
  size_t next_step_ = 0;
};

}  // namespace shoal::testbed
