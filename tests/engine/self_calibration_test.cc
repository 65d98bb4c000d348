// Self-calibration of k1 through the simulated chain, against the closed-form steady state of
// a first-order high-pass driven by the period-2 square wave.
#include "engine/self_calibration.h"

#include <gtest/gtest.h>

#include <cmath>

namespace shoal::engine {
namespace {

SelfCalibrationSetup PaperLikeSetup() {
  SelfCalibrationSetup s;
  s.device.alpha = 3.1;
  s.x0 = 0.1;
  s.dac.k_dac = 12000;
  s.receiver.gain = 4.0;
  s.receiver.gain_positive = 1.6;
  s.receiver.gain_negative = 0.4;
  s.receiver.offset = 0.0;
  s.receiver.adc_bits = 0;  // ideal ADC: the closed form has no quantisation
  s.receive_scale = VoltsPerUnit(s.dac);
  s.self_transfer = 0.02;
  s.period = 2e-3;
  s.pulse_duration = 2e-3;  // held between ticks
  s.read_delay = 1e-4;
  s.steps = 600;
  s.discard = 300;  // transient of the orbit (multiplier 0.59 per 2 ticks) and of the filter
  return s;
}

// Steady state of the period-2 orbit: the DAC alternates V_a > 0 > V_b every h. The filter
// output just after the step to V_a, sampled d later, is (V_a - V_b) e^{-d/tau} / (1 + q),
// q = e^{-h/tau} (geometric series of the decays), and the mirror image after the step down.
TEST(SelfCalibration, SignDependentK1RecoversTheAsymmetricGain) {
  const SelfCalibrationSetup s = PaperLikeSetup();
  const SelfCalibrationResult r = SelfCalibrate(s);
  // The period-2 orbit of x' = x (2 - 3.1 x - 3.1): x = (r - sqrt...) from the logistic map,
  // via the conjugacy y = x + (a - 1)/a of the r = 3.1 logistic 2-cycle.
  const double a = 3.1;
  const double disc = std::sqrt((a + 1) * (a - 3));
  const double y_hi = (a + 1 + disc) / (2 * a), y_lo = (a + 1 - disc) / (2 * a);
  const double x_hi = y_hi - (a - 1) / a, x_lo = y_lo - (a - 1) / a;
  const double e_hi = std::round(12000 * x_hi) / 12000, e_lo = std::round(12000 * x_lo) / 12000;
  const double tau = 1 / (2 * M_PI * 16.0), q = std::exp(-2e-3 / tau), decay = std::exp(-1e-4 / tau);
  const double vu = VoltsPerUnit(s.dac);
  const double swing = 0.02 * (e_hi - e_lo) * vu;  // receiver input step [V]
  const double k1_pos = 4.0 * 1.6 * swing / (1 + q) * decay / vu / e_hi;
  const double k1_neg = 4.0 * 0.4 * -swing / (1 + q) * decay / vu / e_lo;
  // After 300 ticks the orbit is converged to 1e-30 and the filter transient to q^300 ~ 1e-26;
  // what is left is double rounding.
  constexpr double kTol = 1e-9;
  EXPECT_NEAR(r.k1_positive, k1_pos, kTol * std::abs(k1_pos));
  EXPECT_NEAR(r.k1_negative, k1_neg, kTol * std::abs(k1_neg));
  EXPECT_NEAR(r.k1_positive / r.k1_negative, 4.0 * (e_lo / e_hi) * -1.0, 1e-6);  // G+/G- = 4
  EXPECT_EQ(r.k1.strategy, osc::K1Strategy::kSignDependent);
  EXPECT_LT(r.residual_rms, 1e-9);
}

TEST(SelfCalibration, SingleStrategyFitsOneLeastSquaresK1) {
  SelfCalibrationSetup s = PaperLikeSetup();
  s.receiver.gain_positive = s.receiver.gain_negative = 1.0;
  s.strategy = CalibrationStrategy::kSingle;
  const SelfCalibrationResult single = SelfCalibrate(s);
  EXPECT_EQ(single.k1.strategy, osc::K1Strategy::kConstant);
  // A symmetric chain gives the same ratio for both signs only if e_hi = -e_lo; the period-2
  // orbit is asymmetric (0.087 / -0.119), so the single k1 lies between the two sign fits.
  s.strategy = CalibrationStrategy::kSign;
  const SelfCalibrationResult sign = SelfCalibrate(s);
  EXPECT_GT(single.k1.k1, std::min(sign.k1_positive, sign.k1_negative));
  EXPECT_LT(single.k1.k1, std::max(sign.k1_positive, sign.k1_negative));
}

TEST(SelfCalibration, IdealCouplingReturnsTheSelfGain) {
  SelfCalibrationSetup s = PaperLikeSetup();
  s.ideal = true;
  s.ideal_gain = 0.137;
  const SelfCalibrationResult r = SelfCalibrate(s);
  EXPECT_NEAR(r.k1_positive, 0.137, 1e-12);
  EXPECT_NEAR(r.k1_negative, 0.137, 1e-12);
}

}  // namespace
}  // namespace shoal::engine
