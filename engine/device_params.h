#pragma once
/// A device's parameters that `set` events may change during a run, and the models derived
/// from them (the oscillator map with its k1 compensation, the hardware chain, the chain's
/// small-signal scales). The scene's DeviceSpec gives their initial values (engine/model.h);
/// the run's State holds the current values (engine/state.h), so events change state, never
/// the scene.

#include <string_view>

#include "engine/coupling.h"
#include "engine/hardware_chain.h"
#include "engine/run_options.h"
#include "engine/scene_spec.h"
#include "oscillators/device.h"

namespace shoal::engine {

/// The settable part of a DeviceSpec (kSettableDeviceParameters lists the keys).
struct DeviceParams {
  OscillatorSpec oscillator;
  DeviceClockSpec clock;
  HardwareSpec hardware;
  MirrorSpec mirror;
  CurrentModeSpec current;
};

/// The spec's initial parameters.
DeviceParams InitialParams(const DeviceSpec& spec);

/// What follows from the parameters.
struct DerivedDevice {
  osc::DeviceSpec map;       ///< alpha, k2 and the k1 compensation (when k1 is given)
  bool k1_auto = false;      ///< k1 = "auto": found by self-calibration at switch-on
  HardwareModel hw;          ///< DAC (k_dac resolved) and receiver chain
  double volts_per_unit = 1;  ///< emitter's V_u [V per map unit]
  double receive_scale = 1;   ///< receiver's S [V per map unit]
  double mean_gain = 1;       ///< receiver's G = gain (gain_positive + gain_negative) / 2
};

/// Derives the models of device `spec` (name, locations) with parameters `p`. k_dac "auto" is
/// 0.95 * 2^(bits-1) / max |x| of the lone orbit over the calibration steps. Throws
/// InputError citing the scene location for unusable values.
DerivedDevice DeriveDevice(const DeviceSpec& spec, const DeviceParams& p, const RunOptions& options);

/// Adds `oscillator.k1_offset` to every k1 the compensation can use.
void OffsetK1(double offset, osc::K1Compensation* k1);

/// What a `set` of one parameter changed.
struct ParameterChange {
  bool clock = false;    ///< the device's clock must be rebuilt
  bool contact = false;  ///< the electrodes' contact resistance: the field must be re-solved
};

/// Sets parameter `name` (a kSettableDeviceParameters key) to `value`. Throws InputError at
/// `where` for an unknown name.
ParameterChange SetParameter(std::string_view name,
                             double value,
                             const SourceLocation& where,
                             const std::string& device,
                             DeviceParams* p);

}  // namespace shoal::engine
