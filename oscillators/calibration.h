#pragma once
/// Self-calibration of k1 (Part 2): with no other emitter in the water, the device runs its map
/// with k2 = 0 and measures xi^w / xi^o; k1 is fitted separately for positive and negative
/// emitted values, or tabulated against the emitted value.

#include <cstdint>
#include <functional>
#include <span>
#include <string_view>

#include "oscillators/device.h"

namespace shoal::osc {

/// The physics seen by a lone device: received value for an emitted value.
using SelfResponse = std::function<double(double emitted)>;

/// Options of the calibration run.
struct K1CalibrationOptions {
  int64_t transient = 100;  ///< steps discarded first (start "close to the long-term dynamics")
  int64_t steps = 1000;     ///< measured steps, >= 1
  /// |xi^o| below this is skipped (the ratio is undefined at 0); 1e-9 of an O(0.1) signal.
  double min_abs_emitted = 1e-9;
  /// Throws shoal::InputError naming the field.
  void Validate(std::string_view where = "k1_calibration") const;
};

/// Fitted sign-dependent k1.
struct K1Calibration {
  double k1_positive = 0.0;   ///< least squares of xi^w = k1 xi^o over xi^o > 0
  double k1_negative = 0.0;   ///< same over xi^o < 0
  int64_t samples_positive = 0;
  int64_t samples_negative = 0;
  double residual_rms = 0.0;  ///< rms of xi^w - k1 xi^o over all samples
  double emitted_min = 0.0;   ///< calibrated range of xi^o
  double emitted_max = 0.0;
  /// kSignDependent compensation; when `limit_working_region`, the working region of x is
  /// the calibrated emitted range (Part 2, first strategy).
  K1Compensation Compensation(bool limit_working_region = false) const;
};

/// Least-squares fit of (emitted, received) pairs per sign. A sign with no samples gets the
/// other sign's k1. Throws shoal::InputError if the sizes differ or no sample is usable.
K1Calibration FitK1(std::span<const double> emitted, std::span<const double> received,
                    double min_abs_emitted = 1e-9);

/// Runs the lone device (its k2 is ignored: the calibration runs with k2 = 0) from x0 and fits
/// k1 from self_response. Divergence of the calibration orbit throws shoal::NumericalError.
K1Calibration CalibrateK1(const DeviceSpec& device, double x0, const SelfResponse& self_response,
                          const K1CalibrationOptions& options = {});

/// Look-up-table strategy: calibrates at each alpha of `alphas` (different amplitudes), pools
/// the samples, splits the emitted range into `bins` equal bins and fits k1 per non-empty bin
/// (node = mean emitted value of the bin). Throws InputError on bad arguments.
K1Compensation CalibrateK1Table(const DeviceSpec& device, std::span<const double> alphas, double x0,
                                const SelfResponse& self_response, int bins,
                                const K1CalibrationOptions& options = {});

}  // namespace shoal::osc
