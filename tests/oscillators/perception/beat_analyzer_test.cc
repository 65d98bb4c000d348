// The desynchronisation-beat analyser (oscillators/perception/beat_analyzer.h) on synthetic
// envelopes and on clocked devices of the testbed with k2 = 0.
#include "oscillators/perception/beat_analyzer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/error.h"
#include "common/random.h"
#include "tests/oscillators/perception/testbed_defaults.h"

namespace shoal::osc::perception {
namespace {

double Square(double phase) { return std::sin(phase) >= 0 ? 1.0 : -1.0; }

TEST(BeatAnalyzer, FindsSquareWavesOfAnEnvelope) {
  const BeatAnalyzerModel model{BeatAnalyzerSpec{}};
  BeatAnalyzerWorkspace ws(model);
  BeatAnalyzerState out = MakeBeatAnalyzerState(model);
  const double dt = model.envelope_interval();  // 0.1 s, window 51.2 s
  // Three partners at 0.2, 0.6 and 1.1 Hz offsets: envelope lines at 0.1, 0.3, 0.55 Hz (the
  // 0.3 Hz line sits on the 3rd harmonic of the 0.1 Hz one).
  const double f[3] = {0.1, 0.3, 0.55}, D[3] = {4e-3, 1.5e-3, 2.5e-3};
  Rng rng(2);
  std::vector<double> y(static_cast<size_t>(model.spec().window));
  for (size_t k = 0; k < y.size(); ++k) {
    // Each envelope sample averages 50 ticks, as the device's blocks do.
    double v = 0.0;
    for (int s = 0; s < 50; ++s) {
      const double t = (k + s / 50.0) * dt;
      v += 0.05;  // own level
      for (int j = 0; j < 3; ++j) v += D[j] * Square(2 * M_PI * f[j] * t + j);
    }
    y[k] = v / 50.0 + 2e-4 * rng.Normal();
  }
  AnalyzeEnvelope(model, y, 0.1, ws, out);
  ASSERT_EQ(out.lines.size(), 3u);
  std::vector<BeatLine> lines = out.lines;
  std::sort(lines.begin(), lines.end(), [](auto& a, auto& b) { return a.frequency < b.frequency; });
  for (int j = 0; j < 3; ++j) {
    // Frequency: a quarter of the 1/51.2 s bin; amplitude to 5% (lines 2 bins apart at the
    // closest, fitted one after the other).
    EXPECT_NEAR(lines[j].frequency, f[j], 0.005) << j;
    EXPECT_NEAR(lines[j].square_amplitude, D[j], 0.05 * D[j]) << j;
  }
  EXPECT_NEAR(out.own_level, 0.05, 1e-4);
}

TEST(BeatAnalyzer, NoiseAloneGivesLinesAtTheDesignedRate) {
  BeatAnalyzerSpec spec;
  spec.false_alarm = 0.1;
  const BeatAnalyzerModel model(spec);
  BeatAnalyzerWorkspace ws(model);
  BeatAnalyzerState out = MakeBeatAnalyzerState(model);
  Rng rng(9);
  int with_line = 0;
  const int analyses = 200;
  std::vector<double> y(static_cast<size_t>(spec.window));
  for (int a = 0; a < analyses; ++a) {
    for (double& v : y) v = 1e-3 * rng.Normal();
    AnalyzeEnvelope(model, y, 0.1, ws, out);
    with_line += out.lines.empty() ? 0 : 1;
  }
  // Expected 0.1 x 200 = 20 (binomial sd 4.2); the median-based floor and the Hann bins'
  // correlation make it approximate: accept [5, 40].
  EXPECT_GE(with_line, 5);
  EXPECT_LE(with_line, 40);
}

TEST(BeatAnalyzer, CountsTheOtherClocksOfTheTestbed) {
  // Four devices, k2 = 0 (they only listen), clocks 0, +0.2, +0.5, -0.9 Hz off; device 0
  // analyses 60 s of its own samples.
  testbed::TestbedSpec spec;
  const double offsets[4] = {0.0, 0.2, 0.5, -0.9};
  for (int i = 0; i < 4; ++i) {
    testbed::TestbedDevice d = testbed::DefaultDevice(0.0);
    d.frequency_offset = offsets[i];
    d.start_time = 0.3e-3 * i;
    spec.devices.push_back(d);
  }
  // In a row along the dipoles' axis: g_0j = 0.05 (0.15 / r)^2 > 0, 0.05, 0.0125, 0.0056.
  spec.g = testbed::DipoleSheetGains(testbed::GridPositions(4, 4, 0.15), 1.16, 0.05, 0.15);
  testbed::Testbed tb(spec);
  BeatAnalyzerSpec bs;
  bs.receiver = tb.ReplicaSpec(0);
  const BeatAnalyzerModel model(bs);
  BeatAnalyzerWorkspace ws(model);
  BeatAnalyzerState st = MakeBeatAnalyzerState(model);
  tb.Run(60.0, [&](const testbed::TestbedTick& t) {
    if (t.device == 0) StepBeatAnalyzer(model, st, ws, t.sample);
  });
  ASSERT_TRUE(st.analysed);
  ASSERT_EQ(st.lines.size(), 3u);
  std::vector<BeatLine> lines = st.lines;
  std::sort(lines.begin(), lines.end(), [](auto& a, auto& b) { return a.offset < b.offset; });
  const double truth_offset[3] = {0.2, 0.5, 0.9};
  const bool truth_faster[3] = {true, true, false};
  const double truth_gain[3] = {std::abs(spec.g(0, 1)), std::abs(spec.g(0, 2)),
                                std::abs(spec.g(0, 3))};
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(lines[j].offset, truth_offset[j], 0.01) << j;
    // |g_0j|: the square-wave model ignores the slow droop within each slip (~1%) and the
    // parity samples where a partner's tick falls inside the read delay: 10%.
    EXPECT_NEAR(lines[j].gain, truth_gain[j], 0.1 * truth_gain[j]) << j;
    // The sign of the offset, from the direction of the high-pass droop over each slip.
    EXPECT_EQ(lines[j].faster, truth_faster[j]) << j;
  }
}

}  // namespace
}  // namespace shoal::osc::perception
