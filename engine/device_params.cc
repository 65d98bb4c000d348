#include "engine/device_params.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/error.h"

namespace shoal::engine {
namespace {

// k_dac "auto": 0.95 * 2^(bits-1) / max |x| of the lone orbit over the calibration steps.
double AutoKdac(const DeviceSpec& spec, const DeviceParams& p, const osc::DeviceSpec& map) {
  double x = p.oscillator.x0, peak = std::abs(x);
  const int n = std::max(64, spec.calibration.steps);
  for (int k = 0; k < n; ++k) {
    x = osc::DeviceEmission(map, x);
    if (!std::isfinite(x) || std::abs(x) > p.oscillator.divergence_limit) break;
    peak = std::max(peak, std::abs(x));
  }
  if (!(peak > 0)) {
    throw InputError(p.hardware.loc.Of("k_dac"),
                     "device '" + spec.name + "': k_dac = auto needs a non-zero orbit (x0 = 0 "
                     "stays at 0); give k_dac");
  }
  return 0.95 * std::ldexp(1.0, p.hardware.dac_bits - 1) / peak;
}

}  // namespace

DeviceParams InitialParams(const DeviceSpec& spec) {
  return {spec.oscillator, spec.clock, spec.hardware, spec.mirror, spec.current};
}

void OffsetK1(double offset, osc::K1Compensation* k1) {
  k1->k1 += offset;
  k1->k1_positive += offset;
  k1->k1_negative += offset;
  for (double& v : k1->table_k1) v += offset;
}

DerivedDevice DeriveDevice(const DeviceSpec& spec, const DeviceParams& p, const RunOptions& options) {
  DerivedDevice d;
  const HardwareSpec& h = p.hardware;
  d.map.alpha = p.oscillator.alpha;
  d.map.k2 = p.oscillator.k2;
  d.k1_auto = !p.oscillator.k1.has_value();
  if (!d.k1_auto) {
    if (p.oscillator.k1_negative) {
      d.map.k1.strategy = osc::K1Strategy::kSignDependent;
      d.map.k1.k1_positive = *p.oscillator.k1;
      d.map.k1.k1_negative = *p.oscillator.k1_negative;
    } else {
      d.map.k1.strategy = osc::K1Strategy::kConstant;
      d.map.k1.k1 = *p.oscillator.k1;
    }
    OffsetK1(p.oscillator.k1_offset, &d.map.k1);
  }
  d.hw.dac.bits = h.dac_bits;
  d.hw.dac.output_max = h.dac_voltage;
  d.hw.dac.k_dac = h.k_dac ? *h.k_dac : AutoKdac(spec, p, d.map);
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
  ValidateHardware(d.hw, h.loc.table.ToString() + ": device '" + spec.name + "'");
  d.volts_per_unit = VoltsPerUnit(d.hw.dac);
  d.receive_scale = d.hw.receive_scale > 0 ? d.hw.receive_scale : d.volts_per_unit;
  d.mean_gain = r.gain * 0.5 * (r.gain_positive + r.gain_negative);
  return d;
}

ParameterChange SetParameter(std::string_view name,
                             double v,
                             const SourceLocation& where,
                             const std::string& device,
                             DeviceParams* p) {
  ParameterChange c;
  if (name == "oscillator.alpha") p->oscillator.alpha = v;
  else if (name == "oscillator.k1") p->oscillator.k1 = v;
  else if (name == "oscillator.k1_negative") p->oscillator.k1_negative = v;
  else if (name == "oscillator.k2") p->oscillator.k2 = v;
  else if (name == "oscillator.k3") p->oscillator.k3 = v;
  else if (name == "oscillator.k4") p->oscillator.k4 = v;
  else if (name == "clock.period") { p->clock.period = v; c.clock = true; }
  else if (name == "clock.frequency_offset") { p->clock.frequency_offset = v; c.clock = true; }
  else if (name == "clock.drift") { p->clock.drift = v; c.clock = true; }
  else if (name == "hardware.k_dac") p->hardware.k_dac = v;
  else if (name == "hardware.amplifier_gain") p->hardware.amplifier_gain = v;
  else if (name == "hardware.gain_positive") p->hardware.gain_positive = v;
  else if (name == "hardware.gain_negative") p->hardware.gain_negative = v;
  else if (name == "hardware.noise_rms") p->hardware.noise_rms = v;
  else if (name == "hardware.offset") p->hardware.offset = v;
  else if (name == "hardware.contact_resistance") { p->hardware.contact_resistance = v; c.contact = true; }
  else if (name == "mirror.gain") p->mirror.gain = v;
  else if (name == "mirror.delay") p->mirror.delay = static_cast<int>(v);
  else if (name == "current.frequency") p->current.frequency = v;
  else if (name == "current.amplitude") p->current.amplitude = v;
  else {
    std::string allowed;
    for (std::string_view k : kSettableDeviceParameters) {
      allowed += (allowed.empty() ? "" : ", ") + std::string(k);
    }
    throw InputError(where, "device '" + device + "': parameter '" + std::string(name) +
                                "' cannot be set; settable: " + allowed);
  }
  return c;
}

}  // namespace shoal::engine
