// The online period-two tracker (oscillators/perception/period_two_tracker.h) against
// series whose orbit is known.
#include "oscillators/perception/period_two_tracker.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "common/random.h"

namespace shoal::osc::perception {
namespace {

TEST(PeriodTwoTracker, NoisyPeriodTwoGivesPhaseMeansWithinTheirStandardError) {
  const PeriodTwoTrackerSpec spec;  // horizon 64
  for (uint64_t seed : {1u, 2u, 3u}) {
    Rng rng(seed);
    PeriodTwoTrackerState s;
    const double sigma = 1e-3;
    for (int n = 0; n < 2000; ++n) {
      StepPeriodTwoTracker(spec, s, (n % 2 ? -0.11940 : 0.08714) + sigma * rng.Normal());
    }
    const PeriodTwoReading r = ReadPeriodTwoTracker(spec, s);
    EXPECT_TRUE(r.period_two);
    // EW mean over horizon/2 = 32 samples per phase: sd = sigma / sqrt(32 / (2 - 2/32)) ~
    // sigma / 4; 5 sd.
    EXPECT_NEAR(r.orbit.high, 0.08714, 5 * sigma / 4);
    EXPECT_NEAR(r.orbit.low, -0.11940, 5 * sigma / 4);
    EXPECT_NEAR(r.spread, sigma, 0.5 * sigma);
  }
}

TEST(PeriodTwoTracker, PeriodFourAndFixedPointAreNotPeriodTwo) {
  const PeriodTwoTrackerSpec spec;
  PeriodTwoTrackerState p4, fixed;
  // A period-4 orbit whose phases split by 0.02 and 0.01 (4.7% of the separation 0.215).
  const double cycle[4] = {0.10, -0.12, 0.08, -0.13};
  for (int n = 0; n < 400; ++n) {
    StepPeriodTwoTracker(spec, p4, cycle[n % 4]);
    StepPeriodTwoTracker(spec, fixed, 1e-5 * (n % 2 ? 1 : -1));
  }
  EXPECT_FALSE(ReadPeriodTwoTracker(spec, p4).period_two);
  EXPECT_FALSE(ReadPeriodTwoTracker(spec, fixed).period_two);
}

TEST(PeriodTwoTracker, ForgetsAnOldOrbitWithinAFewHorizons) {
  const PeriodTwoTrackerSpec spec;  // horizon 64: per phase lambda = 1 - 1/32
  PeriodTwoTrackerState s;
  for (int n = 0; n < 1000; ++n) StepPeriodTwoTracker(spec, s, n % 2 ? -0.2 : 0.1);
  for (int n = 0; n < 640; ++n) StepPeriodTwoTracker(spec, s, n % 2 ? -0.1 : 0.05);
  // 320 samples per phase: the old orbit keeps weight (1 - 1/32)^320 = 4e-5.
  const PeriodTwoReading r = ReadPeriodTwoTracker(spec, s);
  EXPECT_NEAR(r.orbit.high, 0.05, 1e-5);
  EXPECT_NEAR(r.orbit.low, -0.1, 1e-5);
}

TEST(PeriodTwoTracker, BadSettingsAreRejected) {
  PeriodTwoTrackerSpec spec;
  spec.horizon = 2;
  EXPECT_THROW(spec.Validate(), InputError);
}

}  // namespace
}  // namespace shoal::osc::perception
