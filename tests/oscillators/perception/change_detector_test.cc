// The CUSUM change detector (oscillators/perception/change_detector.h): its threshold design
// against Monte Carlo run lengths, and detection of gain steps in the testbed.
#include "oscillators/perception/change_detector.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "common/random.h"
#include "oscillators/perception/coupling_estimator.h"
#include "tests/oscillators/perception/scenario.h"

namespace shoal::osc::perception {
namespace {

// Mean run length to the first alarm of the two-sided LLR CUSUM on N(0, 1) data, written
// out here from the definition (S = max(0, S + delta z -+ ... - delta^2/2)).
double MonteCarloArl(double delta, double h, int runs, uint64_t seed) {
  Rng rng(seed);
  double total = 0;
  for (int r = 0; r < runs; ++r) {
    double sp = 0, sm = 0;
    int64_t n = 0;
    while (true) {
      ++n;
      const double z = rng.Normal();
      sp = std::max(0.0, sp + delta * z - delta * delta / 2);
      sm = std::max(0.0, sm - delta * z - delta * delta / 2);
      if (sp > h || sm > h) break;
    }
    total += static_cast<double>(n);
  }
  return total / runs;
}

TEST(ChangeDetector, DesignedThresholdGivesTheTargetFalseAlarmInterval) {
  for (double delta : {0.5, 1.0, 2.0}) {
    const double target = 2000.0;
    const double h = DesignCusumThreshold(delta, target);
    // 1000 runs: the run length is near-geometric, so the mean has sd ~ 3%; Siegmund's
    // approximation is good to a few % at these h. 15%.
    const double arl = MonteCarloArl(delta, h, 1000, 11);
    EXPECT_NEAR(arl / target, 1.0, 0.15) << "delta " << delta << " h " << h;
  }
}

TEST(ChangeDetector, ThresholdGrowsWithTheInterval) {
  EXPECT_LT(DesignCusumThreshold(1.0, 1e3), DesignCusumThreshold(1.0, 1e5));
  EXPECT_THROW(DesignCusumThreshold(0.0, 1e3), InputError);
  ChangeDetectorSpec spec;
  spec.training = 2;
  EXPECT_THROW(spec.Validate(), InputError);
}

// Runs the scenario's devices with estimator + detector; returns per device the first alarm
// time (or -1).
std::vector<double> FirstAlarms(testbed::TestbedSpec spec,
                                const ChangeDetectorSpec& cd,
                                double duration,
                                std::vector<double>* change = nullptr) {
  testbed::Testbed tb(spec);
  const int m = tb.num_devices();
  std::vector<CouplingEstimatorModel> models;
  std::vector<CouplingEstimatorState> est(m);
  std::vector<ChangeDetectorState> det(m);
  for (int i = 0; i < m; ++i) {
    models.emplace_back(testbed::EstimatorFor(tb, i, PartnerTiming::kAligned));
  }
  std::vector<double> first(m, -1.0);
  tb.Run(duration, [&](const testbed::TestbedTick& t) {
    const int i = t.device;
    StepCouplingEstimator(models[i], est[i], t.sample);
    if (!est[i].last_used) return;
    const int64_t before = det[i].alarms;
    StepChangeDetector(cd, det[i], t.sample.time, est[i].last_u, t.sample.received);
    if (det[i].alarms > before && first[i] < 0) first[i] = t.sample.time;
  });
  if (change) {
    change->clear();
    for (int i = 0; i < m; ++i) change->push_back(det[i].last_change);
  }
  return first;
}

TEST(ChangeDetector, OnePercentStepOfTheOwnPathIsFoundWithinFiftyTicks) {
  testbed::GroupScenario s;
  s.k2 = 0.2;
  s.uniform_gain = 0.01;  // equal rows: the re-learnt T is unbiased (docs/perception.md)
  for (uint64_t seed : {1u, 2u, 3u}) {
    s.seed = seed;
    testbed::TestbedSpec spec = testbed::ScenarioSpec(s);
    // An obstacle next to every device: its own path grows by 1% at t = 1 s.
    Eigen::MatrixXd g = spec.g;
    for (int i = 0; i < s.m; ++i) g(i, i) *= 1.01;
    spec.steps.push_back({1.0, g});
    ChangeDetectorSpec cd;
    cd.relative_shift = 0.005;
    cd.false_alarm_interval = 1e5;
    std::vector<double> change;
    const std::vector<double> first = FirstAlarms(spec, cd, 1.6, &change);
    for (int i = 0; i < s.m; ++i) {
      EXPECT_GE(first[i], 1.0) << "false alarm before the step, device " << i << " seed " << seed;
      EXPECT_LT(first[i], 1.0 + 50 * 2e-3) << "device " << i << " seed " << seed;
      // Re-learnt after the alarm: T = g_ii + G grew by 1% of g_ii (g_ii / T ~ 0.98).
      const double expected =
          0.01 * spec.g(i, i) / (spec.g(i, i) + spec.g.row(i).sum() - spec.g(i, i));
      EXPECT_NEAR(change[i], expected, 2e-3) << i;
    }
  }
}

TEST(ChangeDetector, NoAlarmInAStaticGroup) {
  testbed::GroupScenario s;
  s.k2 = 0.2;
  ChangeDetectorSpec cd;
  cd.relative_shift = 0.005;
  cd.false_alarm_interval = 1e5;  // 6 devices x 2000 ticks = 0.12 expected false alarms
  int alarms = 0;
  for (uint64_t seed : {1u, 2u}) {
    s.seed = seed;
    for (double t : FirstAlarms(testbed::ScenarioSpec(s), cd, 4.0)) alarms += t >= 0 ? 1 : 0;
  }
  EXPECT_LE(alarms, 1);
}

}  // namespace
}  // namespace shoal::osc::perception
