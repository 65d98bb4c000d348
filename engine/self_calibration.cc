#include "engine/self_calibration.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/error.h"
#include "oscillators/calibration.h"

namespace shoal::engine {
namespace {

// Least-squares k1 of xi^w = k1 xi^o over the samples with index set `use`.
double FitOne(const std::vector<double>& e, const std::vector<double>& w,
              const std::vector<size_t>& use) {
  double num = 0, den = 0;
  for (size_t i : use) {
    num += e[i] * w[i];
    den += e[i] * e[i];
  }
  return den > 0 ? num / den : 0.0;
}

}  // namespace

SelfCalibrationResult SelfCalibrate(const SelfCalibrationSetup& s) {
  SHOAL_CHECK(s.steps > s.discard + 1 && s.discard >= 0) << s.steps << " " << s.discard;
  Receiver receiver(s.receiver, s.receive_scale, s.seed);
  std::vector<double> emitted, received;
  double x = s.x0;
  for (int k = 0; k < s.steps; ++k) {
    const double t = k * s.period;
    const double e_exact = osc::DeviceEmission(s.device, x);
    const int code = DacCode(s.dac, e_exact, nullptr);
    const double e = code / s.dac.k_dac;  // what the DAC really emits, in map units
    double w;
    if (s.ideal) {
      w = s.ideal_gain * e;
    } else {
      const double v = DacVoltage(s.dac, code);
      receiver.SetInput(t, s.self_transfer * v);
      // Return-to-zero pulse ending before the read: the ADC sees the falling edge too.
      const bool pulse_ends_first = s.pulse_duration < s.read_delay;
      if (pulse_ends_first) receiver.SetInput(t + s.pulse_duration, 0.0);
      w = receiver.Sample(t + s.read_delay, s.noise_sigma).value;
      if (!pulse_ends_first && s.pulse_duration < s.period) {
        receiver.SetInput(t + s.pulse_duration, 0.0);
      }
    }
    if (k >= s.discard) {
      emitted.push_back(e);
      received.push_back(w);
    }
    x = e_exact;  // k2 = 0 during calibration: x_{n+1} = f(x_n)
    if (!std::isfinite(x) || std::abs(x) > 1e3) {
      throw NumericalError("self-calibration orbit diverged (|x| = " + std::to_string(std::abs(x)) +
                           " at calibration step " + std::to_string(k) +
                           "); choose alpha and x0 with a bounded orbit");
    }
  }

  SelfCalibrationResult r;
  std::vector<size_t> pos, neg, all;
  for (size_t i = 0; i < emitted.size(); ++i) {
    if (emitted[i] > 0) pos.push_back(i);
    if (emitted[i] < 0) neg.push_back(i);
    if (emitted[i] != 0) all.push_back(i);
  }
  if (all.empty()) {
    throw NumericalError("self-calibration saw only zero emitted values (DAC code 0); raise k_dac "
                         "or start the orbit away from the fixed point 0");
  }
  switch (s.strategy) {
    case CalibrationStrategy::kSingle: {
      r.k1.strategy = osc::K1Strategy::kConstant;
      r.k1.k1 = FitOne(emitted, received, all);
      r.k1_positive = r.k1_negative = r.k1.k1;
      break;
    }
    case CalibrationStrategy::kSign:
    case CalibrationStrategy::kWorkingRegion: {
      const osc::K1Calibration c = osc::FitK1(emitted, received);
      r.k1 = c.Compensation(false);
      r.k1_positive = c.k1_positive;
      r.k1_negative = c.k1_negative;
      if (s.strategy == CalibrationStrategy::kWorkingRegion) {
        r.k1.working_lo = s.working_region_min;
        r.k1.working_hi = s.working_region_max;
      }
      break;
    }
    case CalibrationStrategy::kLookupTable: {
      // Equal bins over the calibrated range; one least-squares k1 per non-empty bin.
      const auto [lo_it, hi_it] = std::minmax_element(emitted.begin(), emitted.end());
      const double lo = *lo_it, hi = *hi_it;
      const double width = hi > lo ? (hi - lo) / s.table_bins : 1.0;
      r.k1.strategy = osc::K1Strategy::kLookupTable;
      for (int b = 0; b < s.table_bins; ++b) {
        std::vector<size_t> in;
        double mean = 0;
        for (size_t i : all) {
          const int bin = std::min(s.table_bins - 1, static_cast<int>((emitted[i] - lo) / width));
          if (bin == b) {
            in.push_back(i);
            mean += emitted[i];
          }
        }
        if (in.empty()) continue;
        r.k1.table_emitted.push_back(mean / in.size());
        r.k1.table_k1.push_back(FitOne(emitted, received, in));
      }
      r.k1_positive = FitOne(emitted, received, pos);
      r.k1_negative = FitOne(emitted, received, neg);
      break;
    }
  }
  double ss = 0;
  for (size_t i : all) {
    const double d = received[i] - r.k1.Evaluate(emitted[i]) * emitted[i];
    ss += d * d;
  }
  r.residual_rms = std::sqrt(ss / all.size());
  r.samples = static_cast<int>(all.size());
  return r;
}

}  // namespace shoal::engine
