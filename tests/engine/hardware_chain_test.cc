// The receiver and emitter electronics against closed forms.
#include "engine/hardware_chain.h"

#include "common/error.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace shoal::engine {
namespace {

constexpr double kExact = 1e-12;

ReceiverModel Ideal() {
  ReceiverModel r;
  r.gain = 1.0;
  r.offset = 0.0;
  r.adc_bits = 32;  // quantisation far below the tolerances
  return r;
}

TEST(HighPassFilter, StepResponseDecaysWithTauOfSixteenHertz) {
  HighPassFilter f(16.0);
  const double tau = 1.0 / (2 * M_PI * 16.0);
  f.SetInput(0.0, 2.0);
  for (double t : {0.0, 0.002, 0.01, 0.05}) {
    EXPECT_NEAR(f.Output(t), 2.0 * std::exp(-t / tau), kExact) << t;
  }
  // A second step at 50 ms adds its own decaying response (linearity).
  f.SetInput(0.05, 1.0);
  EXPECT_NEAR(f.Output(0.06), 2.0 * std::exp(-0.06 / tau) - std::exp(-0.01 / tau), kExact);
}

TEST(Receiver, AsymmetricGainScalesPositiveAndNegativeInputsDifferently) {
  ReceiverModel m = Ideal();
  m.gain = 4.0;
  m.gain_positive = 1.5;  // G+ = 6
  m.gain_negative = 0.5;  // G- = 2
  Receiver r(m, 1.0, 1);
  r.SetInput(0.0, 0.1);
  EXPECT_NEAR(r.Sample(0.0, 0.0).volts, 0.6, 1e-8);
  r.SetInput(0.0, -0.1);  // net input step of -0.2 V
  EXPECT_NEAR(r.Sample(0.0, 0.0).volts, -0.2, 1e-8);
}

TEST(Receiver, AmplifierSaturatesAtInputRange) {
  ReceiverModel m = Ideal();
  m.gain = 10.0;
  Receiver r(m, 1.0, 1);
  r.SetInput(0.0, 3.0);
  const ReceiverSample s = r.Sample(0.0, 0.0);
  EXPECT_TRUE(s.saturated);
  EXPECT_NEAR(s.volts, 10.0, 1e-8);
}

TEST(Receiver, AdcQuantisesToItsLeastSignificantBit) {
  ReceiverModel m = Ideal();
  m.adc_bits = 8;  // LSB = 10 V / 128
  Receiver r(m, 2.0, 1);
  const double lsb = 10.0 / 128.0;
  r.SetInput(0.0, 3.4 * lsb);
  const ReceiverSample s = r.Sample(0.0, 0.0);
  EXPECT_NEAR(s.volts, 3.0 * lsb, kExact);
  EXPECT_NEAR(s.value, 3.0 * lsb / 2.0, kExact);  // divided by volts per unit
}

TEST(Receiver, NoiseHasTheRequestedStandardDeviationAndBias) {
  ReceiverModel m = Ideal();
  m.offset = -0.007;
  Receiver r(m, 1.0, 42);
  const int n = 40000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double v = r.Sample(0.0, 0.02).volts;
    sum += v;
    sum2 += v * v;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  // Standard errors: 0.02 / sqrt(n) = 1e-4 for the mean, 0.02 / sqrt(2n) = 7e-5 for sd; 5 sigma.
  EXPECT_NEAR(mean, -0.007, 5e-4);
  EXPECT_NEAR(sd, 0.02, 4e-4);
}

TEST(Receiver, NoiseLevelBlendsFromWallToMidTank) {
  NoiseModel n;
  EXPECT_NEAR(NoiseSigma(n, 0.0), 0.08 / 6, kExact);
  EXPECT_NEAR(NoiseSigma(n, n.mid_distance), 0.03 / 6, kExact);
  EXPECT_NEAR(NoiseSigma(n, 10.0), 0.03 / 6, kExact);
  EXPECT_NEAR(NoiseSigma(n, n.mid_distance / 2), 0.055 / 6, kExact);
}

TEST(Dac, CodesFollowKdacAndClipAtTwelveBits) {
  DacModel d;  // k_DAC = 12000
  bool clipped = true;
  EXPECT_EQ(DacCode(d, 0.08714, &clipped), 1046);  // round(1045.68)
  EXPECT_FALSE(clipped);
  EXPECT_EQ(DacCode(d, -0.5, &clipped), -2048);
  EXPECT_TRUE(clipped);
  EXPECT_EQ(DacCode(d, 0.5, &clipped), 2047);
  EXPECT_NEAR(DacVoltage(d, -2048), -5.0, kExact);  // +-5 V across the pair
  EXPECT_NEAR(DacVoltage(d, 1024), 2.5, kExact);
}

TEST(Hardware, ValidationNamesTheKeyAndRange) {
  HardwareModel h;
  h.receiver.gain_negative = -1.5;
  try {
    ValidateHardware(h, "scenes/a.toml:7:1: device 'D1'");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("scenes/a.toml:7:1: device 'D1': gain_negative = -1.5"));
  }
}

}  // namespace
}  // namespace shoal::engine
