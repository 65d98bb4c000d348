#include "oscillators/second_iterate.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

namespace shoal::osc {
namespace {

// Newton polishes to a residual of 1e-11 with condition numbers O(10): roots good to ~1e-9.
constexpr double kRootTol = 1e-8;

bool Contains(const std::vector<SecondIterateState>& s, double x1, double x2) {
  return std::any_of(s.begin(), s.end(), [&](const SecondIterateState& q) {
    return q.real && std::fabs(q.x[0].real() - x1) < kRootTol && std::fabs(q.x[1].real() - x2) < kRootTol;
  });
}

TEST(SecondIterate, UncoupledPairHasSixteenProductStates) {
  // k2 = 0: G = (f o f, f o f); each component is one of the 4 roots of f(f(x)) = x:
  // 0, -(a-1)/a and the 2-cycle (a+1 +- sqrt((a-3)(a+1)))/(2a) - (a-1)/a.
  const double a = 3.1;
  const double shift = (a - 1) / a;
  const double r = std::sqrt((a - 3) * (a + 1));
  const double roots[4] = {0.0, -shift, (a + 1 + r) / (2 * a) - shift, (a + 1 - r) / (2 * a) - shift};
  const auto states = CoupledPairStationaryStates(a, 0.0);
  ASSERT_EQ(states.size(), 16u);
  for (double x1 : roots) {
    for (double x2 : roots) EXPECT_TRUE(Contains(states, x1, x2)) << x1 << ", " << x2;
  }
  // Stable: both components on the stable 2-cycle (multiplier 4 + 2a - a^2 = 0.79 each).
  int stable = 0;
  for (const auto& s : states) {
    if (s.stable) {
      ++stable;
      EXPECT_NEAR(std::abs(s.eigenvalues[0]), std::fabs(4 + 2 * a - a * a), kRootTol);
    }
  }
  EXPECT_EQ(stable, 4);
}

TEST(SecondIterate, SymmetricStatesOfCoupledPairMatchClosedForm) {
  // x1 = x2 = x reduces F to h(x) = x (2 + k2 - a - a x) = A x^2 + B x with A = -a,
  // B = 2 + k2 - a: fixed points 0 and (1 - B)/A, 2-cycle (-(B+1) +- sqrt((B+1)(B-3)))/(2A).
  // (k2 = -0.1 would be degenerate: f'(0) - k2 = -1, a double root at 0.)
  const double a = 3.1, k2 = -0.15;
  const double A = -a, B = 2 + k2 - a;
  const auto states = CoupledPairStationaryStates(a, k2);
  EXPECT_EQ(states.size(), 16u);
  EXPECT_TRUE(Contains(states, 0.0, 0.0));
  const double fp = (1 - B) / A;
  EXPECT_TRUE(Contains(states, fp, fp));
  const double disc = (B + 1) * (B - 3);
  ASSERT_GT(disc, 0.0);
  const double p = (-(B + 1) + std::sqrt(disc)) / (2 * A), q = (-(B + 1) - std::sqrt(disc)) / (2 * A);
  EXPECT_TRUE(Contains(states, p, p));
  EXPECT_TRUE(Contains(states, q, q));
  int fixed = 0;
  for (const auto& s : states) fixed += s.fixed_point_of_f ? 1 : 0;
  EXPECT_EQ(fixed, 4);  // the 4 fixed points of F (Bezout 2 x 2), complex ones included
}

TEST(SecondIterate, JacobianMatchesFiniteDifferences) {
  constexpr double kH = 1e-6;
  constexpr double kFdTol = 1e-7;  // central differences of a quartic: O(h^2) * |G'''| + eps/h
  const double a = 3.1, k2 = 0.2;
  const Eigen::Vector2d x(0.07, -0.1);
  const Eigen::Matrix2d j = CoupledPairSecondIterateJacobian(a, k2, x);
  for (int c = 0; c < 2; ++c) {
    Eigen::Vector2d e = Eigen::Vector2d::Zero();
    e[c] = kH;
    const Eigen::Vector2d d =
        (CoupledPairSecondIterate(a, k2, x + e) - CoupledPairSecondIterate(a, k2, x - e)) / (2 * kH);
    EXPECT_NEAR(j(0, c), d[0], kFdTol);
    EXPECT_NEAR(j(1, c), d[1], kFdTol);
  }
}

TEST(SecondIterate, EveryReportedStateSolvesTheSecondIterate) {
  constexpr double kResidual = 1e-10;
  for (double k2 : {-0.25, 0.05, 0.4}) {
    for (const auto& s : CoupledPairStationaryStates(3.1, k2)) {
      if (!s.real) continue;
      const Eigen::Vector2d x(s.x[0].real(), s.x[1].real());
      EXPECT_LT((CoupledPairSecondIterate(3.1, k2, x) - x).norm(), kResidual) << "k2 " << k2;
    }
  }
}

bool AnyStableReal(double k2) {
  const auto states = CoupledPairStationaryStates(3.1, k2);
  return std::any_of(states.begin(), states.end(),
                     [](const SecondIterateState& q) { return q.real && q.stable; });
}

TEST(SecondIterate, NegativeCouplingBifurcationMatchesClosedFormAndPaper) {
  // For k2 < 0 the stable states are the symmetric 2-cycle {p, q} of h = f + k2 x (B = 2 + k2 -
  // a, A = -a). On it DF has the modes h'(x) (symmetric) and h'(x) - 2 k2 (antisymmetric);
  // with h'(p) + h'(q) = -2 and h'(p) h'(q) = 4 + 2B - B^2 the antisymmetric multiplier is
  // mu_a = (h'(p) - 2 k2)(h'(q) - 2 k2) = 4 + 2B - B^2 + 4 k2 + 4 k2^2. It passes -1 (a period
  // doubling, the paper's scenario for k2 < 0) at the root of
  // 4 + 2(c + k2) - (c + k2)^2 + 4 k2 + 4 k2^2 = -1 with c = 2 - a, i.e.
  // (5 + 2c - c^2) + (6 - 2c) k2 + 3 k2^2 = 0.
  const double a = 3.1;
  const double c = 2 - a;
  const double qa = 3.0, qb = 6.0 - 2.0 * c, qc = 5.0 + 2.0 * c - c * c;
  const double k2_star = (-qb + std::sqrt(qb * qb - 4 * qa * qc)) / (2 * qa);
  EXPECT_NEAR(k2_star, -0.21, 0.005);  // paper: "two bifurcations at k2 = -0.21 and 0.33"
  constexpr double kSide = 2e-3;       // well outside Newton's error, inside the grid step
  EXPECT_TRUE(AnyStableReal(k2_star + kSide));
  EXPECT_FALSE(AnyStableReal(k2_star - kSide));
}

TEST(SecondIterate, PositiveCouplingLosesStableRealStatesNearPaperValue) {
  // Paper: the second bifurcation at k2 = 0.33 (two printed digits).
  EXPECT_TRUE(AnyStableReal(0.325));
  EXPECT_FALSE(AnyStableReal(0.335));
}

// Real state with the smallest spectral radius.
SecondIterateState LeastUnstableReal(double k2) {
  SecondIterateState best;
  double r_best = 1e300;
  for (const auto& q : CoupledPairStationaryStates(3.1, k2)) {
    const double r = std::max(std::abs(q.eigenvalues[0]), std::abs(q.eigenvalues[1]));
    if (q.real && r < r_best) {
      r_best = r;
      best = q;
    }
  }
  return best;
}

TEST(SecondIterate, BifurcationTypesArePeriodDoublingAndNeimarkSacker) {
  // Paper: "a period-doubling scenario for k2 < 0, ... a Neimark-Sacker bifurcation for
  // k2 > 0": just past -0.21 a real eigenvalue is below -1; just past 0.33 a complex pair
  // has left the unit circle.
  const SecondIterateState pd = LeastUnstableReal(-0.215);
  const auto& l = std::abs(pd.eigenvalues[0]) > std::abs(pd.eigenvalues[1]) ? pd.eigenvalues[0]
                                                                              : pd.eigenvalues[1];
  EXPECT_LT(l.real(), -1.0);
  EXPECT_NEAR(l.imag(), 0.0, 1e-9);
  const SecondIterateState ns = LeastUnstableReal(0.335);
  EXPECT_GT(std::abs(ns.eigenvalues[0].imag()), 0.1);
  EXPECT_NEAR(ns.eigenvalues[0].imag(), -ns.eigenvalues[1].imag(), 1e-9);
  EXPECT_GT(std::abs(ns.eigenvalues[0]), 1.0);
}

}  // namespace
}  // namespace shoal::osc
