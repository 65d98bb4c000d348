#include "oscillators/delayed.h"

#include <cmath>
#include <complex>

#include <gtest/gtest.h>

#include "oscillators/network.h"
#include "oscillators/period.h"

namespace shoal::osc {
namespace {

constexpr double kRoundoff = 1e-12;  // a few operations on O(1) numbers
constexpr double kEigTol = 1e-10;    // Eigen's real Schur on a 3x3 companion matrix

TEST(Delayed, PrintedStationaryStateFitsOnlyTheLogisticReading) {
  // Paper: x_st = (a - 1 + k3 + k4)/a. Solving x = a x (1 - x) + (k3 + k4) x by hand gives
  // exactly that; x = x(2 - a x - a) + (k3 + k4) x gives (1 - a + k3 + k4)/a instead.
  const double a = 3.1, k3 = 0.45, k4 = -0.2;
  const auto logistic = DelayedStationaryStates(DelayedForm::kLogisticForm, a, k3, k4);
  ASSERT_EQ(logistic.size(), 2u);
  EXPECT_NEAR(logistic[1].x, (a - 1.0 + k3 + k4) / a, kRoundoff);
  const auto three = DelayedStationaryStates(DelayedForm::kDelayed3Eqs, a, k3, k4);
  ASSERT_EQ(three.size(), 2u);
  EXPECT_NEAR(three[1].x, (1.0 - a + k3 + k4) / a, kRoundoff);
  EXPECT_GT(std::fabs(three[1].x - (a - 1.0 + k3 + k4) / a), 0.5);
  // Stray alpha: x = a x (2 - a x - a) + (k3 + k4) x -> x = (2a - a^2 - 1 + k3 + k4)/a^2.
  const auto stray = DelayedStationaryStates(DelayedForm::kStrayAlpha, a, k3, k4);
  EXPECT_NEAR(stray[1].x, (2 * a - a * a - 1.0 + k3 + k4) / (a * a), kRoundoff);
}

TEST(Delayed, StationaryStateIsFixedUnderTheIteratedNetwork) {
  const double a = 3.1, k3 = -0.3, k4 = 0.1;
  for (DelayedForm form :
       {DelayedForm::kDelayed3Eqs, DelayedForm::kStrayAlpha, DelayedForm::kLogisticForm}) {
    const double xs = DelayedStationaryStates(form, a, k3, k4)[1].x;
    NetworkSpec s;
    s.map = MapOf(form);
    s.alpha = a;
    s.k3 = k3;
    s.k4 = k4;
    const NetworkModel m(s);
    NetworkState st = MakeInitialState(m, xs);
    NetworkWorkspace ws(m);
    osc::Run(m, st, ws, 3);
    EXPECT_NEAR(st.x[0], xs, kRoundoff) << ToString(form);
  }
}

TEST(Delayed, JacobianIsThePrintedCompanionMatrix) {
  // eq:delyedJacobian: [[2 - 2 x a - a, k3, k4], [1, 0, 0], [0, 1, 0]].
  const double a = 3.1, k3 = 0.2, k4 = -0.1, x = 0.05;
  const Eigen::Matrix3d j = DelayedJacobian(DelayedForm::kDelayed3Eqs, a, k3, k4, x);
  Eigen::Matrix3d expected;
  expected << 2 - 2 * x * a - a, k3, k4, 1, 0, 0, 0, 1, 0;
  EXPECT_TRUE(j.isApprox(expected, 0.0)) << j;
  EXPECT_DOUBLE_EQ(DelayedJacobian(DelayedForm::kLogisticForm, a, k3, k4, x)(0, 0), a - 2 * a * x);
}

TEST(Delayed, EigenvaluesWithK4ZeroAreRootsOfTheQuadratic) {
  // k4 = 0: det(J - l I) = -l (l^2 - d l - k3), so l = 0 and (d +- sqrt(d^2 + 4 k3)) / 2.
  const double a = 3.1, k3 = 0.45;
  const auto st = DelayedStationaryStates(DelayedForm::kDelayed3Eqs, a, k3, 0.0);
  for (const auto& s : st) {
    const double d = 2 - 2 * s.x * a - a;
    const double r = std::sqrt(d * d + 4 * k3);
    const double l1 = (d + r) / 2, l2 = (d - r) / 2;
    const double big = std::fabs(l1) > std::fabs(l2) ? l1 : l2;
    const double small = std::fabs(l1) > std::fabs(l2) ? l2 : l1;
    EXPECT_NEAR(s.eigenvalues[0].real(), big, kEigTol);
    EXPECT_NEAR(s.eigenvalues[1].real(), small, kEigTol);
    EXPECT_NEAR(std::abs(s.eigenvalues[2]), 0.0, kEigTol);
    EXPECT_EQ(s.stable, std::fabs(big) < 1.0);
  }
}

TEST(Delayed, EigenvaluesWithK3ZeroSatisfyTheCubic) {
  // k3 = 0: l^3 - d l^2 - k4 = 0; Vieta: sum = d, product = k4.
  const double a = 3.1, k4 = 0.3;
  for (const auto& s : DelayedStationaryStates(DelayedForm::kDelayed3Eqs, a, 0.0, k4)) {
    const double d = 2 - 2 * s.x * a - a;
    std::complex<double> sum = 0.0, prod = 1.0;
    for (const auto& l : s.eigenvalues) {
      EXPECT_NEAR(std::abs(l * l * l - d * l * l - k4), 0.0, kEigTol);
      sum += l;
      prod *= l;
    }
    EXPECT_NEAR(sum.real(), d, kEigTol);
    EXPECT_NEAR(prod.real(), k4, kEigTol);
  }
}

TEST(Delayed, PositiveK3ShiftsFirstDoublingBackwards) {
  // fig:BFDelay1: 0.45 x_{n-1} shifts the first period doubling to smaller alpha. With k4 = 0
  // the fixed point 0 has d = 2 - a; it loses stability when a root of l^2 - d l - k3 reaches
  // -1: 1 + d - k3 = 0 -> a = 3 - k3 = 2.55.
  const double k3 = 0.45;
  EXPECT_TRUE(DelayedStationaryStates(DelayedForm::kDelayed3Eqs, 2.5, k3, 0.0)[0].stable);
  EXPECT_FALSE(DelayedStationaryStates(DelayedForm::kDelayed3Eqs, 2.6, k3, 0.0)[0].stable);
  // Without feedback 0 is still stable at 2.6 (loses stability at 3).
  EXPECT_TRUE(DelayedStationaryStates(DelayedForm::kDelayed3Eqs, 2.6, 0.0, 0.0)[0].stable);
}

TEST(Delayed, NegativeFeedbackPullsSecondDoublingBackwards) {
  // fig:BFDelay2: -0.45 x_{n-1} - 0.45 x_{n-2} shifts the second bifurcation backwards: at
  // alpha = 3.2 (period 2 without feedback, second doubling at 1 + sqrt 6 = 3.449) the orbit
  // already has period 4.
  auto period = [](double k3, double k4) {
    NetworkSpec s;
    s.alpha = 3.2;
    s.k3 = k3;
    s.k4 = k4;
    const NetworkModel m(s);
    PeriodOptions o;
    o.transient = 5000;
    return ClassifyNetworkOrbit(m, MakeInitialState(m, 0.05), o).period;
  };
  EXPECT_EQ(period(0.0, 0.0), 2);
  EXPECT_EQ(period(-0.45, -0.45), 4);
}

}  // namespace
}  // namespace shoal::osc
