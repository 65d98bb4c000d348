#include "oscillators/lyapunov.h"

#include <cmath>

#include <gtest/gtest.h>

namespace shoal::osc {
namespace {

TEST(Lyapunov, LogisticMapAtFourIsLnTwo) {
  // The alpha = 4 logistic map is conjugate to the tent map: lambda = ln 2 exactly. The
  // time average over 2e5 steps has a statistical error ~ sigma/sqrt(N) ~ 2e-3 (sigma of
  // ln|f'| is ~1); 1e-2 is five of those.
  constexpr double kStatTol = 1e-2;
  LyapunovOptions o;
  o.steps = 200000;
  const LyapunovResult r = MapLyapunov(MapKind::kLogistic, 4.0, 0.1234, o);
  ASSERT_TRUE(r.outcome.ok());
  EXPECT_NEAR(r.exponent, std::log(2.0), kStatTol);
}

TEST(Lyapunov, TransformedMapAtFourIsLnTwoToo) {
  constexpr double kStatTol = 1e-2;  // as above
  LyapunovOptions o;
  o.steps = 200000;
  const LyapunovResult r = MapLyapunov(MapKind::kTransformed, 4.0, 0.1234 - 0.75, o);
  ASSERT_TRUE(r.outcome.ok());
  EXPECT_NEAR(r.exponent, std::log(2.0), kStatTol);
}

TEST(Lyapunov, PeriodTwoExponentIsHalfLogOfCycleMultiplier) {
  // 2-cycle of the transformed map: multiplier f'(p) f'(q) = 4 + 2 alpha - alpha^2
  // (from the logistic 2-cycle), lambda = ln|mu| / 2.
  const double alpha = 3.1;
  const double expected = 0.5 * std::log(std::fabs(4.0 + 2.0 * alpha - alpha * alpha));
  LyapunovOptions o;
  o.transient = 2000;  // converge onto the cycle (rate 0.7975 per 2 steps)
  o.steps = 10000;     // even: whole cycles
  constexpr double kConvergedTol = 1e-9;
  EXPECT_NEAR(MapLyapunov(MapKind::kTransformed, alpha, 0.1, o).exponent, expected, kConvergedTol);

  // Benettin's two-trajectory estimate on the m = 1 network: the initial separation direction
  // in the 3-dim state (x, x_{n-1}, x_{n-2}) aligns with the dominant one only after a few
  // steps, a one-time O(1) log factor spread over the 1e4 steps: error O(1e-4).
  NetworkSpec s;
  s.alpha = alpha;
  const NetworkModel m(s);
  constexpr double kBenettinTol = 5e-4;
  EXPECT_NEAR(NetworkLyapunov(m, MakeInitialState(m, 0.1), o).exponent, expected, kBenettinTol);
}

TEST(Lyapunov, NetworkEstimateMatchesLnTwoForChaoticSingleMap) {
  constexpr double kStatTol = 2e-2;  // 1e5 steps, renormalised pair
  NetworkSpec s;
  s.alpha = 4.0;
  const NetworkModel m(s);
  LyapunovOptions o;
  o.steps = 100000;
  const LyapunovResult r = NetworkLyapunov(m, MakeInitialState(m, 0.1234 - 0.75), o);
  ASSERT_TRUE(r.outcome.ok());
  EXPECT_NEAR(r.exponent, std::log(2.0), kStatTol);
}

TEST(Lyapunov, DivergingMapReportsStepNotNaN) {
  // Transformed map at alpha = 4.5 from 0.1 escapes to -inf; the first |x| > 1e3 step is
  // found by direct iteration here.
  double x = 0.1;
  int64_t step = 0;
  while (std::fabs(x) <= 1e3 && step < 1000000) {
    x = x * (2.0 - 4.5 * x - 4.5);
    ++step;
  }
  ASSERT_LT(step, 1000000);
  const LyapunovResult r = MapLyapunov(MapKind::kTransformed, 4.5, 0.1, {});
  EXPECT_EQ(r.outcome.status, RunStatus::kDiverged);
  EXPECT_EQ(r.outcome.diverged_step, step);
  EXPECT_EQ(r.exponent, 0.0);
}

}  // namespace
}  // namespace shoal::osc
