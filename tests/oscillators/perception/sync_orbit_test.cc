// The closed forms of the synchronised period-two orbit (oscillators/perception/sync_orbit.h)
// against iterated maps and networks (oscillators/network.h) and the paper's values.
#include "oscillators/perception/sync_orbit.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "common/random.h"
#include "oscillators/network.h"
#include "oscillators/period.h"

namespace shoal::osc::perception {
namespace {

constexpr double kAlpha = 3.1;

// Iterates x' = b x + a x^2 long enough to sit on an attracting 2-cycle and returns it.
PeriodTwoPair IteratedCycle(const QuadraticMap& m, double x0, int steps = 20000) {
  double x = x0;
  for (int n = 0; n < steps; ++n) x = m.b * x + m.a * x * x;
  const double y = m.b * x + m.a * x * x;
  return {std::max(x, y), std::min(x, y)};
}

TEST(SyncOrbit, UncoupledOrbitIsThePapersHardwareValues) {
  // Sec. III: "period two (x_n = 0.08714, -0.11940)" at alpha = 3.1.
  const auto o = PeriodTwoOrbit(SyncMap(SyncCouplingForm::kState, kAlpha, 0.0));
  ASSERT_TRUE(o.has_value());
  // The paper truncates to 5 decimals (0.0871472 -> 0.08714, -0.1194052 -> -0.11940).
  EXPECT_NEAR(o->high, 0.08714, 1e-5);
  EXPECT_NEAR(o->low, -0.11940, 1e-5);
}

TEST(SyncOrbit, ClosedFormCycleIsTheIteratedAttractor) {
  for (SyncCouplingForm form : {SyncCouplingForm::kState, SyncCouplingForm::kEmission}) {
    const CouplingInterval range = StablePeriodTwoCouplings(form, kAlpha);
    for (double t : {0.1, 0.3, 0.5, 0.7, 0.9}) {
      const double c = range.lo + t * (range.hi - range.lo);
      const QuadraticMap m = SyncMap(form, kAlpha, c);
      const auto o = PeriodTwoOrbit(m);
      ASSERT_TRUE(o.has_value()) << c;
      const PeriodTwoPair it = IteratedCycle(m, 0.05);
      // 20000 steps at multiplier |4 + 2b - b^2| <= 0.95 converge to rounding.
      EXPECT_NEAR(it.high, o->high, 1e-12) << ToString(form) << " c = " << c;
      EXPECT_NEAR(it.low, o->low, 1e-12) << ToString(form) << " c = " << c;
    }
  }
}

TEST(SyncOrbit, RatioGivesTheLinearCoefficientWhateverTheQuadraticOne) {
  Rng rng(7);
  for (int k = 0; k < 200; ++k) {
    const double b = rng.Uniform(1.0 - std::sqrt(6.0) + 1e-3, -1.0 - 1e-3);
    const double a = -rng.Uniform(0.1, 10.0);
    const auto o = PeriodTwoOrbit({b, a});
    ASSERT_TRUE(o.has_value());
    EXPECT_NEAR(LinearCoefficientFromRatio(o->ratio()), b, 1e-11) << "b = " << b << " a = " << a;
    EXPECT_NEAR(LinearCoefficientFromRatio(1.0 / o->ratio()), b, 1e-11);  // other phase
    const QuadraticMap back = MapFromOrbit(*o);
    EXPECT_NEAR(back.b, b, 1e-11);
    EXPECT_NEAR(back.a, a, 1e-10 * std::abs(a));
  }
}

TEST(SyncOrbit, StableRangeIsWhereTheIteratedMapHasPeriodTwo) {
  PeriodOptions po;
  po.transient = 200000;  // slow convergence next to the bifurcations
  po.window = 256;
  po.abs_tolerance = 1e-7;
  for (SyncCouplingForm form : {SyncCouplingForm::kState, SyncCouplingForm::kEmission}) {
    const CouplingInterval r = StablePeriodTwoCouplings(form, kAlpha);
    for (double edge : {r.lo, r.hi}) {
      for (double side : {-1.0, 1.0}) {
        const double c = edge + side * 2e-3;
        const QuadraticMap m = SyncMap(form, kAlpha, c);
        std::vector<double> series;
        double x = 0.05;
        for (int n = 0; n < po.transient; ++n) x = m.b * x + m.a * x * x;
        for (int n = 0; n < po.window; ++n) {
          series.push_back(x);
          x = m.b * x + m.a * x * x;
        }
        const bool inside = r.Contains(c);
        EXPECT_EQ(DetectPeriod(series, po) == 2, inside)
            << ToString(form) << " c = " << c << " (range " << r.lo << ", " << r.hi << ")";
      }
    }
  }
  // alpha = 3.1: kState (alpha - 1 - sqrt 6, alpha - 3), kEmission for x' = (1 + c) f(x).
  EXPECT_NEAR(StablePeriodTwoCouplings(SyncCouplingForm::kState, kAlpha).hi, 0.1, 1e-12);
  EXPECT_NEAR(StablePeriodTwoCouplings(SyncCouplingForm::kEmission, kAlpha).lo, -1.0 / 11.0, 1e-12);
}

TEST(SyncOrbit, RatioOfSynchronisedNetworkGivesItsTotalCoupling) {
  // eq:coupl121 with equal per-dipole gains, j = i included: every device receives c = m g.
  for (int m : {2, 5, 10, 20}) {
    NetworkSpec spec;
    spec.num_devices = m;
    spec.alpha = kAlpha;
    spec.coupling = CouplingKind::kPerDipole;
    const double g = -0.01;
    spec.gains.assign(static_cast<size_t>(m), g);
    const NetworkModel model(spec);
    Eigen::VectorXd x0(m);
    Rng rng(static_cast<uint64_t>(m));
    for (int i = 0; i < m; ++i) x0[i] = rng.Uniform(0.0, 0.1);
    const Trajectory tr = Simulate(model, MakeInitialState(model, x0), 4000);
    const double a = tr.x(tr.x.rows() - 1, m - 1), b = tr.x(tr.x.rows() - 2, m - 1);
    const double ratio = std::max(a, b) / std::min(a, b);
    EXPECT_NEAR(CouplingFromRatio(SyncCouplingForm::kState, kAlpha, ratio), m * g, 1e-9) << m;
    const AlphaAndCoupling ac =
        AlphaAndCouplingFromOrbit(SyncCouplingForm::kState, {std::max(a, b), std::min(a, b)});
    EXPECT_NEAR(ac.alpha, kAlpha, 1e-9);
    EXPECT_NEAR(ac.c, m * g, 1e-9);
  }
}

TEST(SyncOrbit, EmissionFormInvertsTheCoupledDeviceEquation) {
  // Two devices running eq:coupledSystem, x' = f(x) + k2 (xi^w - k1 xi^o) with
  // xi^w = g_ii f(x_i) + g_ij f(x_j) and k1 = g_ii (ideal compensation), started together.
  const double k2 = 0.7, gii = 0.4, gij = 0.05;
  double x1 = 0.1, x2 = 0.1;
  for (int n = 0; n < 20000; ++n) {
    const double e1 = x1 * (2 - kAlpha * x1 - kAlpha), e2 = x2 * (2 - kAlpha * x2 - kAlpha);
    const double w1 = gii * e1 + gij * e2, w2 = gii * e2 + gij * e1;
    x1 = e1 + k2 * (w1 - gii * e1);
    x2 = e2 + k2 * (w2 - gii * e2);
  }
  const double e1 = x1 * (2 - kAlpha * x1 - kAlpha);
  const double y1 = e1 + k2 * gij * e1;  // the next value (synchronised: e2 = e1)
  const double r = std::max(x1, y1) / std::min(x1, y1);
  EXPECT_NEAR(CouplingFromRatio(SyncCouplingForm::kEmission, kAlpha, r) / k2, gij, 1e-10);
  const AlphaAndCoupling ac =
      AlphaAndCouplingFromOrbit(SyncCouplingForm::kEmission, {std::max(x1, y1), std::min(x1, y1)});
  EXPECT_NEAR(ac.alpha, kAlpha, 1e-9);
  EXPECT_NEAR(ac.c / k2, gij, 1e-9);
}

TEST(SyncOrbit, RatioSensitivityMatchesFiniteDifferenceOfTheCycle) {
  for (SyncCouplingForm form : {SyncCouplingForm::kState, SyncCouplingForm::kEmission}) {
    const CouplingInterval r = StablePeriodTwoCouplings(form, kAlpha);
    for (double t : {0.2, 0.5, 0.8}) {
      const double c = r.lo + t * (r.hi - r.lo);
      const double h = 1e-6;
      const double rp = PeriodTwoOrbit(SyncMap(form, kAlpha, c + h))->ratio();
      const double rm = PeriodTwoOrbit(SyncMap(form, kAlpha, c - h))->ratio();
      const auto d = RatioSensitivity(form, kAlpha, c);
      ASSERT_TRUE(d.has_value());
      // Central difference error ~ h^2 R''' ~ 1e-12 relative, rounding ~ 1e-16 / h.
      EXPECT_NEAR(*d, (rp - rm) / (2 * h), 1e-7 * std::abs(*d)) << ToString(form) << " " << c;
    }
  }
}

TEST(SyncOrbit, BadArgumentsAreRejected) {
  EXPECT_THROW(LinearCoefficientFromRatio(0.0), InputError);
  EXPECT_THROW(MapFromOrbit({0.1, 0.1}), InputError);
  EXPECT_THROW(StablePeriodTwoCouplings(SyncCouplingForm::kEmission, 1.5), InputError);
  EXPECT_THAT([] { ParseSyncCouplingForm("sideways"); },
              testing::ThrowsMessage<InputError>(testing::HasSubstr("state, emission")));
  EXPECT_FALSE(PeriodTwoOrbit({-0.5, -3.1}).has_value());  // b in (-1, 3): no 2-cycle
}

}  // namespace
}  // namespace shoal::osc::perception
