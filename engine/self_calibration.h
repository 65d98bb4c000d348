#pragma once
/// Self-calibration of k1 inside the simulation (paper Part 2): the device runs its map alone
/// (k2 = 0, every other emitter silent) on its own clock, drives its emitter through its DAC,
/// and reads its own signal back through the water (own transfer A_ii) and its receiver chain
/// (high-pass, asymmetric gain, offset, noise, saturation, ADC). k1 is then fitted from the
/// pairs (xi^o, xi^w) by the scene's strategy. The simulator's knowledge of the chain is not
/// used: only what the device measures.

#include <cstdint>

#include "engine/hardware_chain.h"
#include "engine/scene_spec.h"
#include "oscillators/device.h"

namespace shoal::engine {

struct SelfCalibrationSetup {
  osc::DeviceSpec device;    ///< map and alpha (k2 and k1 are ignored)
  double x0 = 0.1;           ///< start of the calibration orbit
  DacModel dac;
  ReceiverModel receiver;
  double receive_scale = 1.0;   ///< [V per map unit]
  double self_transfer = 0.0;   ///< own receiver volts per own emitter volt [V/V]
  /// Ideal coupling (no chain): xi^w = ideal_gain * xi^o when `ideal` is true.
  bool ideal = false;
  double ideal_gain = 0.0;
  double period = 2e-3;          ///< [s]
  double pulse_duration = 2e-3;  ///< [s]
  double read_delay = 1e-4;      ///< [s]
  double noise_sigma = 0.0;      ///< [V]
  uint64_t seed = 0;             ///< noise stream
  CalibrationStrategy strategy = CalibrationStrategy::kSign;
  int steps = 64;
  int discard = 16;
  double working_region_min = -0.2, working_region_max = 0.2;
  int table_bins = 16;
};

struct SelfCalibrationResult {
  osc::K1Compensation k1;       ///< ready for osc::DeviceUpdate
  double k1_positive = 0.0;     ///< fitted over xi^o > 0 (single: the one k1)
  double k1_negative = 0.0;     ///< fitted over xi^o < 0
  double residual_rms = 0.0;    ///< rms of xi^w - k1 xi^o over the fitted samples
  int samples = 0;
};

/// Runs the lone device and fits k1. Throws NumericalError if the calibration orbit diverges
/// or yields no usable sample (all emitted values 0).
SelfCalibrationResult SelfCalibrate(const SelfCalibrationSetup& setup);

}  // namespace shoal::engine
