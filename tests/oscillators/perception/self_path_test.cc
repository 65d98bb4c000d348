// Recovering the own path g_ii and the offset from the k1 self-calibration
// (oscillators/perception/self_path.h) against the engine's calibration run on a device whose
// g_ii is set (engine/self_calibration.h through the testbed).
#include "oscillators/perception/self_path.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "tests/oscillators/perception/testbed_defaults.h"

namespace shoal::osc::perception {
namespace {

using testbed::DefaultDevice;
using testbed::Testbed;
using testbed::TestbedSpec;

SelfPath Recover(const Testbed& tb) {
  return SelfPathFromSignK1(tb.Replay(0), tb.calibration(0).k1_positive,
                            tb.calibration(0).k1_negative);
}

TEST(SelfPath, NoiseFreeCalibrationGivesTheOwnPathExactly) {
  for (double gii : {0.5, 0.05, -0.3}) {
    for (double pulse : {2e-3, 1e-3}) {
      for (double gp : {1.0, 1.6}) {
        TestbedSpec spec;
        spec.devices = {DefaultDevice()};
        spec.devices[0].noise_sigma = 0.0;
        spec.devices[0].hw.receiver.adc_bits = 0;  // no ADC rounding
        spec.devices[0].hw.receiver.gain_positive = gp;
        spec.devices[0].pulse_duration = pulse;
        spec.g = Eigen::MatrixXd::Constant(1, 1, gii);
        const Testbed tb(spec);
        const SelfPath p = Recover(tb);
        // The replay reproduces the calibration's arithmetic up to rounding.
        EXPECT_NEAR(p.self_gain, gii, 1e-12) << gii << " " << pulse << " " << gp;
        EXPECT_NEAR(p.offset, tb.offset_map_units(0), 1e-12);
      }
    }
  }
}

TEST(SelfPath, NoisyCalibrationIsWithinItsNoiseBound) {
  // 5 mV noise and 12-bit ADC rounding (lsb 4.9 mV, rms lsb/sqrt 12) over S = 33.7 V/unit:
  // sigma = 1.54e-4 in map units on each of 24 samples per sign. k1_+ (e ~ 0.087) and k1_-
  // (e ~ -0.119) then scatter by 3.6e-4 and 2.6e-4, and the 2 x 2 inversion
  // (det ~ -21.9, coefficients 1/e ~ 11.5 and -8.4) gives sd(g_ii) ~ 1.9e-4: 5 sd.
  constexpr double kTol = 1e-3;
  double worst = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    TestbedSpec spec;
    spec.devices = {DefaultDevice()};
    spec.g = Eigen::MatrixXd::Constant(1, 1, 0.5);
    spec.seed = seed;
    const Testbed tb(spec);
    const SelfPath p = Recover(tb);
    worst = std::max(worst, std::abs(p.self_gain - 0.5));
  }
  EXPECT_LT(worst, kTol);
  EXPECT_GT(worst, 1e-6);  // the noise is really there
}

TEST(SelfPath, SingleK1WithKnownOffsetGivesTheOwnPath) {
  TestbedSpec spec;
  spec.devices = {DefaultDevice()};
  spec.devices[0].noise_sigma = 0.0;
  spec.devices[0].hw.receiver.adc_bits = 0;
  spec.devices[0].strategy = engine::CalibrationStrategy::kSingle;
  spec.g = Eigen::MatrixXd::Constant(1, 1, 0.2);
  const Testbed tb(spec);
  const SelfPath p =
      SelfPathFromSingleK1(tb.Replay(0), tb.calibration(0).k1_positive, tb.offset_map_units(0));
  EXPECT_NEAR(p.self_gain, 0.2, 1e-12);
}

TEST(SelfPath, AFixedPointOrbitCannotSeparateTheSigns) {
  SelfCalibrationReplay r;
  r.alpha = 1.5;  // fixed point 0 with multiplier +0.5: the orbit stays positive
  EXPECT_THROW(SelfPathFromSignK1(r, 0.1, 0.1), InputError);
}

}  // namespace
}  // namespace shoal::osc::perception
