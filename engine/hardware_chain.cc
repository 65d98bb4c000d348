#include "engine/hardware_chain.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "common/error.h"

namespace shoal::engine {
namespace {

void Require(bool ok, const std::string& where, const char* key, double value, const char* rule) {
  if (ok) return;
  std::ostringstream os;
  os << key << " = " << value << "; must be " << rule;
  throw InputError(where + ": " + os.str());
}

}  // namespace

void ValidateHardware(const HardwareModel& m, const std::string& where) {
  Require(m.dac.bits >= 2 && m.dac.bits <= 24, where, "dac_bits", m.dac.bits, "in [2, 24]");
  Require(m.dac.output_max > 0, where, "dac_output_max", m.dac.output_max, "> 0 V");
  Require(m.dac.k_dac > 0, where, "k_dac", m.dac.k_dac, "> 0");
  Require(m.receive_scale >= 0, where, "receive_scale", m.receive_scale, "> 0 V per unit");
  const ReceiverModel& r = m.receiver;
  Require(r.highpass_cutoff >= 0, where, "highpass_cutoff", r.highpass_cutoff, ">= 0 Hz");
  Require(r.gain > 0, where, "amplifier_gain", r.gain, "> 0");
  Require(r.gain_positive > 0, where, "gain_positive", r.gain_positive, "> 0");
  Require(r.gain_negative > 0, where, "gain_negative", r.gain_negative, "> 0");
  Require(r.noise.sigma_wall >= 0, where, "noise_sigma_wall", r.noise.sigma_wall, ">= 0 V");
  Require(r.noise.sigma_mid >= 0, where, "noise_sigma_mid", r.noise.sigma_mid, ">= 0 V");
  Require(r.noise.mid_distance > 0, where, "noise_mid_distance", r.noise.mid_distance, "> 0 m");
  Require(r.input_range > 0, where, "input_range", r.input_range, "> 0 V");
  Require(r.adc_bits == 0 || (r.adc_bits >= 2 && r.adc_bits <= 32), where, "adc_bits", r.adc_bits,
          "0 (ideal) or in [2, 32]");
  Require(r.adc_range > 0, where, "adc_range", r.adc_range, "> 0 V");
}

int DacCode(const DacModel& dac, double x, bool* clipped) {
  const double half = std::ldexp(1.0, dac.bits - 1);
  const double code = std::round(dac.k_dac * x);
  const double clamped = std::clamp(code, -half, half - 1);
  if (clipped) *clipped = clamped != code;
  return static_cast<int>(clamped);
}

double DacVoltage(const DacModel& dac, int code) {
  return code / std::ldexp(1.0, dac.bits - 1) * dac.output_max;
}

double VoltsPerUnit(const DacModel& dac) {
  return dac.output_max * dac.k_dac / std::ldexp(1.0, dac.bits - 1);
}

double NoiseSigma(const NoiseModel& noise, double wall_distance) {
  const double w = std::clamp(1.0 - wall_distance / noise.mid_distance, 0.0, 1.0);
  return noise.sigma_mid + w * (noise.sigma_wall - noise.sigma_mid);
}

HighPassFilter::HighPassFilter(double cutoff)
    : tau_(cutoff > 0 ? 1.0 / (2.0 * M_PI * cutoff) : std::numeric_limits<double>::infinity()) {
  SHOAL_CHECK(cutoff >= 0) << cutoff;
}

void HighPassFilter::AdvanceTo(double t) {
  SHOAL_CHECK(t >= t_ - 1e-12) << "high-pass filter asked to go back from " << t_ << " to " << t;
  if (t > t_) {
    if (std::isfinite(tau_)) y_ *= std::exp(-(t - t_) / tau_);
    t_ = t;
  }
}

void HighPassFilter::SetInput(double t, double u) {
  AdvanceTo(t);
  y_ += u - u_;  // a step of the input passes through the capacitor unchanged
  u_ = u;
}

double HighPassFilter::Output(double t) {
  AdvanceTo(t);
  return y_;
}

Receiver::Receiver(const ReceiverModel& model, double volts_per_unit, uint64_t seed)
    : model_(model), volts_per_unit_(volts_per_unit), filter_(model.highpass_cutoff), rng_(seed) {}

void Receiver::SetModel(const ReceiverModel& model, double volts_per_unit) {
  if (model.highpass_cutoff != model_.highpass_cutoff) {
    HighPassFilter f(model.highpass_cutoff);
    f.SetInput(0.0, 0.0);
    filter_ = f;
  }
  model_ = model;
  volts_per_unit_ = volts_per_unit;
}

void Receiver::SetInput(double t, double volts) {
  filter_.SetInput(t, volts);
  input_ = volts;
}

ReceiverSample Receiver::Sample(double t, double noise_sigma) {
  ReceiverSample s;
  const double y = model_.highpass_cutoff > 0 ? filter_.Output(t) : input_;
  const double g = model_.gain * (y >= 0 ? model_.gain_positive : model_.gain_negative);
  double v = g * y + model_.offset;
  if (noise_sigma > 0) v += noise_sigma * rng_.Normal();
  if (std::abs(v) > model_.input_range) {
    s.saturated = true;
    v = std::copysign(model_.input_range, v);
  }
  // ADC: round to the nearest level of a signed converter spanning +-adc_range.
  if (model_.adc_bits == 0) {
    s.volts = std::clamp(v, -model_.adc_range, model_.adc_range);
  } else {
    const double half = std::ldexp(1.0, model_.adc_bits - 1);
    const double lsb = model_.adc_range / half;
    s.volts = std::clamp(std::round(v / lsb), -half, half - 1) * lsb;
  }
  s.value = s.volts / volts_per_unit_;
  return s;
}

}  // namespace shoal::engine
