#include "oscillators/period.h"

#include <cmath>

#include <gtest/gtest.h>

namespace shoal::osc {
namespace {

NetworkModel SingleMap(double alpha) {
  NetworkSpec s;
  s.alpha = alpha;
  return NetworkModel(s);
}

PeriodOptions LongTransient() {
  PeriodOptions o;
  // Near a period doubling the multiplier is close to -1: at alpha = 3 - 0.02 it is -0.98,
  // 0.98^20000 ~ 1e-176, so 20000 steps converge every test point below.
  o.transient = 20000;
  return o;
}

OrbitClass Classify(double alpha) {
  const NetworkModel m = SingleMap(alpha);
  return ClassifyNetworkOrbit(m, MakeInitialState(m, 0.05), LongTransient());
}

TEST(Period, FirstDoublingAtAlphaThree) {
  const OrbitClass below = Classify(3.0 - 0.02);
  EXPECT_EQ(below.kind, OrbitKind::kFixedPoint);
  EXPECT_EQ(below.period, 1);
  const OrbitClass above = Classify(3.0 + 0.02);
  EXPECT_EQ(above.kind, OrbitKind::kPeriodic);
  EXPECT_EQ(above.period, 2);
}

TEST(Period, SecondDoublingAtOnePlusSqrtSix) {
  const double a2 = 1.0 + std::sqrt(6.0);
  EXPECT_EQ(Classify(a2 - 0.01).period, 2);
  EXPECT_EQ(Classify(a2 + 0.01).period, 4);
}

TEST(Period, ChaoticAtAlpha39HasPositiveExponent) {
  const OrbitClass c = Classify(3.9);
  EXPECT_EQ(c.kind, OrbitKind::kChaotic);
  ASSERT_TRUE(c.lyapunov.has_value());
  EXPECT_GT(*c.lyapunov, 0.3);  // logistic map at 3.9: ~0.49
}

TEST(Period, PeriodThreeWindowIsDetected) {
  // The period-3 window opens at 1 + sqrt(8) = 3.8284.
  EXPECT_EQ(Classify(3.835).period, 3);
}

TEST(Period, QuasiPeriodicSeriesHasZeroExponentClass) {
  // An irrational rotation is not periodic; with exponent 0 it is quasi-periodic.
  std::vector<double> s(512);
  for (size_t n = 0; n < s.size(); ++n) s[n] = std::cos(2.0 * M_PI * std::sqrt(2.0) * n);
  PeriodOptions o;
  EXPECT_EQ(ClassifySeries(s, o, 0.0).kind, OrbitKind::kQuasiPeriodic);
  EXPECT_EQ(ClassifySeries(s, o).kind, OrbitKind::kAperiodic);
  EXPECT_EQ(ClassifySeries(s, o, 0.5).kind, OrbitKind::kChaotic);
}

TEST(Period, DivergenceIsReportedWithStep) {
  // x0 = 100 at alpha = 3.1: x1 = 100 (2 - 310 - 3.1) = -31110 > 1e3 -> diverged at step 1.
  const NetworkModel m = SingleMap(3.1);
  const OrbitClass c = ClassifyNetworkOrbit(m, MakeInitialState(m, 100.0), LongTransient());
  EXPECT_EQ(c.kind, OrbitKind::kDiverged);
  EXPECT_EQ(c.outcome.status, RunStatus::kDiverged);
  EXPECT_EQ(c.outcome.diverged_step, 1);
}

}  // namespace
}  // namespace shoal::osc
