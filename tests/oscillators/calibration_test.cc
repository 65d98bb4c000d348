#include "oscillators/calibration.h"

#include <cmath>

#include <gtest/gtest.h>

#include "common/random.h"

namespace shoal::osc {
namespace {

TEST(Calibration, RecoversPaperAsymmetricGain) {
  // Part 2: k1 = 0.13 for positive and 0.03 for negative values at alpha = 3.1.
  DeviceSpec d;
  d.alpha = 3.1;
  const auto response = [](double e) { return e >= 0 ? 0.13 * e : 0.03 * e; };
  const K1Calibration c = CalibrateK1(d, 0.1, response);
  constexpr double kExact = 1e-14;  // noise-free least squares of an exact linear relation
  EXPECT_NEAR(c.k1_positive, 0.13, kExact);
  EXPECT_NEAR(c.k1_negative, 0.03, kExact);
  EXPECT_GT(c.samples_positive, 400);
  EXPECT_GT(c.samples_negative, 400);
  EXPECT_LT(c.residual_rms, kExact);
  // The balancing condition xi^w - k1 xi^o = 0 then holds on both signs.
  const K1Compensation k1 = c.Compensation();
  for (double e : {0.0871, -0.1194}) EXPECT_NEAR(response(e) - k1.Evaluate(e) * e, 0.0, kExact);
}

TEST(Calibration, NoisyCalibrationIsWithinStatisticalError) {
  // Noise of rms 5e-3 (the paper's residual level) on 1000 samples of |xi^o| ~ 0.1:
  // standard error of k1 ~ 5e-3 / (0.1 sqrt(500)) ~ 2.2e-3; allow 4 sigma.
  constexpr double kFourSigma = 9e-3;
  DeviceSpec d;
  Rng rng(9);
  const auto response = [&](double e) { return (e >= 0 ? 0.13 : 0.03) * e + 5e-3 * rng.Normal(); };
  const K1Calibration c = CalibrateK1(d, 0.1, response);
  EXPECT_NEAR(c.k1_positive, 0.13, kFourSigma);
  EXPECT_NEAR(c.k1_negative, 0.03, kFourSigma);
}

TEST(Calibration, LookupTableFollowsAmplitudeDependentGain) {
  // A gain that depends on amplitude (0.1 + 0.2 xi^o) cannot be captured by two constants; the
  // table calibrated over alpha = 3.0 .. 3.4 (different 2-cycle amplitudes) reproduces it at
  // its nodes to the bin's spread.
  DeviceSpec d;
  const auto gain = [](double e) { return 0.1 + 0.2 * e; };
  const auto response = [&](double e) { return gain(e) * e; };
  const std::vector<double> alphas{3.05, 3.15, 3.25, 3.35};
  const K1Compensation table = CalibrateK1Table(d, alphas, 0.1, response, 8);
  ASSERT_EQ(table.strategy, K1Strategy::kLookupTable);
  ASSERT_GE(table.table_emitted.size(), 4u);
  constexpr double kBinTol = 1e-3;  // per-bin k1 is a weighted mean over nearly equal values
  for (size_t i = 0; i < table.table_emitted.size(); ++i) {
    EXPECT_NEAR(table.table_k1[i], gain(table.table_emitted[i]), kBinTol);
  }
}

TEST(Calibration, WorkingRegionIsTheCalibratedRange) {
  DeviceSpec d;
  const K1Calibration c = CalibrateK1(d, 0.1, [](double e) { return 0.1 * e; });
  const K1Compensation k = c.Compensation(/*limit_working_region=*/true);
  constexpr double kPrinted = 1e-5;  // the 2-cycle values to 5 digits
  EXPECT_NEAR(k.working_lo, -0.11940, kPrinted);
  EXPECT_NEAR(k.working_hi, 0.08714, kPrinted);
  DeviceSpec limited = d;
  limited.k2 = 1.0;
  limited.k1 = k;
  EXPECT_EQ(DeviceUpdate(limited, 0.1, 10.0), k.working_hi);  // clamped into the region
}

}  // namespace
}  // namespace shoal::osc
