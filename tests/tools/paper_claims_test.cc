// Tests of `shoal paper`'s claim table (tools/paper_claims.h): every computed value is checked
// against an independent derivation (closed forms, hand-derived eigenvalue conditions, Jury
// stability conditions, or a naive re-simulation written here), never against itself.
#include "tools/paper_claims.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "common/error.h"
#include "oscillators/network.h"
#include "oscillators/second_iterate.h"
#include "tools/paper_claim_sections.h"

namespace shoal::tools {
namespace {

constexpr double kAlpha = 3.1;
constexpr double kE = -0.01;
constexpr double kSpread = 3e-3;

// Each section is computed once per test binary with the paper's default options.
const std::vector<PaperClaim>& Section(int which) {
  static const PaperClaimsOptions options;
  static const std::vector<PaperClaim> maps = MapClaims(options);
  static const std::vector<PaperClaim> coupled = CoupledPairClaims(options);
  static const std::vector<PaperClaim> collective = CollectiveClaims(options);
  static const std::vector<PaperClaim> delayed = DelayedClaims(options);
  switch (which) {
    case 0:
      return maps;
    case 1:
      return coupled;
    case 2:
      return collective;
    default:
      return delayed;
  }
}

const PaperClaim& Claim(int section, const std::string& id) {
  for (const auto& c : Section(section)) {
    if (c.id == id) return c;
  }
  ADD_FAILURE() << "no claim " << id;
  static const PaperClaim none;
  return none;
}

double Value(const PaperClaim& c, const std::string& key) {
  const auto it = c.values.find(key);
  if (it == c.values.end()) {
    ADD_FAILURE() << c.id << ": no value " << key;
    return std::nan("");
  }
  return it->second;
}

// Closed-form 2-cycle of the logistic map with parameter r: u = ((r+1) +- sqrt((r+1)(r-3)))/(2r).
std::pair<double, double> LogisticTwoCycle(double r) {
  const double d = std::sqrt((r + 1.0) * (r - 3.0));
  return {(r + 1.0 + d) / (2.0 * r), (r + 1.0 - d) / (2.0 * r)};
}

// 2-cycle (high, low) of x' = x (b - alpha x): conjugate to the logistic map with r = b via
// u = (alpha / b) x.
std::pair<double, double> ScaledTwoCycle(double b, double alpha) {
  const auto [u1, u2] = LogisticTwoCycle(b);
  const double x1 = b / alpha * u1, x2 = b / alpha * u2;
  return {std::max(x1, x2), std::min(x1, x2)};
}

// Bisection tolerance 1e-12 in the claims + eigen rounding: 1e-9 is ample and far below the
// paper's digits.
constexpr double kBoundTol = 1e-9;

// ----------------------------------------------------------------------------------------
// Single maps.

TEST(PaperClaimsMaps, LogisticStabilityRegionsMatchMultiplierClosedForm) {
  // Logistic: f'(0) = alpha -> |alpha| < 1; f'((a-1)/a) = 2 - alpha -> alpha in (1, 3).
  const auto& c = Claim(0, "logistic-stationary-states");
  EXPECT_NEAR(Value(c, "zero_stable_lo"), -1.0, kBoundTol);
  EXPECT_NEAR(Value(c, "zero_stable_hi"), 1.0, kBoundTol);
  EXPECT_NEAR(Value(c, "other_stable_lo"), 1.0, kBoundTol);
  EXPECT_NEAR(Value(c, "other_stable_hi"), 3.0, kBoundTol);
  EXPECT_NEAR(Value(c, "other_x_at_3.1"), (kAlpha - 1) / kAlpha, 1e-15);
  EXPECT_EQ(c.verdict, Verdict::kHolds);
}

TEST(PaperClaimsMaps, TransformedStabilityRegionsMatchMultiplierClosedForm) {
  // Transformed: f'(0) = 2 - alpha -> (1, 3); f'(-(a-1)/a) = alpha -> (-1, 1).
  const auto& c = Claim(0, "transformed-stationary-states");
  EXPECT_NEAR(Value(c, "zero_stable_lo"), 1.0, kBoundTol);
  EXPECT_NEAR(Value(c, "zero_stable_hi"), 3.0, kBoundTol);
  EXPECT_NEAR(Value(c, "other_stable_lo"), -1.0, kBoundTol);
  EXPECT_NEAR(Value(c, "other_stable_hi"), 1.0, kBoundTol);
  EXPECT_NEAR(Value(c, "other_x_at_3.1"), -(kAlpha - 1) / kAlpha, 1e-15);
}

TEST(PaperClaimsMaps, ConjugacyErrorIsRounding) {
  // The identity x(2 - a x - a) = a (x + c)(1 - x - c) - c, c = (a-1)/a, holds exactly; a few
  // ulps of O(1) values remain.
  const auto& c = Claim(0, "transformation-conjugacy");
  EXPECT_LT(Value(c, "max_error"), 1e-14);
  EXPECT_EQ(c.verdict, Verdict::kHolds);
}

TEST(PaperClaimsMaps, PeriodTwoValuesMatchQuadraticClosedForm) {
  const auto [y_hi, y_lo] = LogisticTwoCycle(kAlpha);
  const double shift = (kAlpha - 1) / kAlpha;
  const auto& c = Claim(0, "period-two-values-alpha-3.1");
  EXPECT_NEAR(Value(c, "high"), y_hi - shift, 1e-14);
  EXPECT_NEAR(Value(c, "low"), y_lo - shift, 1e-14);
  // A stable 2-cycle attracts x0 = 0.1 (multiplier 4 + 2a - a^2 = 0.59): after 2000 steps it
  // is converged to rounding.
  EXPECT_NEAR(Value(c, "iterated_high"), y_hi - shift, 1e-13);
  EXPECT_NEAR(Value(c, "iterated_low"), y_lo - shift, 1e-13);
  EXPECT_NEAR(Value(c, "multiplier"), 4 + 2 * kAlpha - kAlpha * kAlpha, 1e-12);
  // The paper's 5 digits agree within one unit of the last digit (they are truncated).
  EXPECT_NEAR(Value(c, "high"), 0.08714, 1e-5);
  EXPECT_NEAR(Value(c, "low"), -0.11940, 1e-5);
  EXPECT_EQ(c.verdict, Verdict::kHoldsUnderReading);
}

TEST(PaperClaimsMaps, TeorDesynchSumsMatchPeriodTwoValues) {
  const auto [y_hi, y_lo] = LogisticTwoCycle(kAlpha);
  const double shift = (kAlpha - 1) / kAlpha;
  const double hi = y_hi - shift, lo = y_lo - shift;
  const auto& c = Claim(0, "teor-desynch-extremes");
  EXPECT_NEAR(Value(c, "in_phase_max"), 0.2 * hi, 1e-14);
  EXPECT_NEAR(Value(c, "in_phase_min"), 0.2 * lo, 1e-14);
  EXPECT_NEAR(Value(c, "anti_phase"), 0.1 * (hi + lo), 1e-14);
  EXPECT_NEAR(Value(c, "anti_phase_spread"), 0.0, 1e-14);
}

// ----------------------------------------------------------------------------------------
// m = 2 coupled pair.

TEST(PaperClaimsCoupled, UncoupledSecondIterateHasTheSixteenProductStates) {
  // At k2 = 0 the solutions of G(x) = x are all pairs of {0, -(a-1)/a, x_high, x_low}.
  const auto [y_hi, y_lo] = LogisticTwoCycle(kAlpha);
  const double shift = (kAlpha - 1) / kAlpha;
  const std::vector<double> points{0.0, -shift, y_hi - shift, y_lo - shift};
  const auto states = osc::CoupledPairStationaryStates(kAlpha, 0.0);
  ASSERT_EQ(states.size(), 16u);
  for (double a : points) {
    for (double b : points) {
      const bool found = std::any_of(states.begin(), states.end(), [&](const auto& s) {
        return std::abs(s.x[0] - a) < 1e-9 && std::abs(s.x[1] - b) < 1e-9;
      });
      EXPECT_TRUE(found) << "(" << a << ", " << b << ")";
    }
  }
  const auto& c = Claim(1, "second-iterate-16-states");
  EXPECT_EQ(Value(c, "states_k2_0"), 16.0);
  EXPECT_LE(Value(c, "states_k2_0.1"), 16.0);  // Bezout bound 4 x 4
}

// In-phase 2-cycle x1 = x2 of F: x' = x (b - a x), b = 2 + k - a. Its transverse multiplier
// (eigenvector (1, -1)) is (f'(p) - k)(f'(q) - k) = (4 + 2b - b^2) + 4k + 4k^2, using
// g'(p) g'(q) = 4 + 2b - b^2 and g'(p) + g'(q) = -2 for g(x) = x (b - a x). Setting it to -1:
// 3k^2 + (6 - 2 beta) k + (5 + 2 beta - beta^2) = 0 with beta = 2 - a.
TEST(PaperClaimsCoupled, NegativeK2BifurcationMatchesTransverseClosedForm) {
  const double beta = 2 - kAlpha;
  const double B = 6 - 2 * beta, C = 5 + 2 * beta - beta * beta;
  const double k_star = (-B + std::sqrt(B * B - 12 * C)) / 6;  // the root nearest 0
  const auto& c = Claim(1, "k2-bifurcation-negative");
  EXPECT_NEAR(Value(c, "k2_critical"), k_star, 1e-8);  // bisection to 1e-10
  EXPECT_NEAR(Value(c, "multiplier_re"), -1.0, 1e-6);
  EXPECT_NEAR(Value(c, "multiplier_im"), 0.0, 1e-9);
  EXPECT_NEAR(k_star, -0.21, 0.005);  // the paper's value
  EXPECT_EQ(c.verdict, Verdict::kHolds);
}

// Anti-phase 2-cycle (p, q) -> (q, p): q (1 - k) = f(p), p (1 - k) = f(q), i.e. a 2-cycle of
// h = f/(1-k) (logistic r = (2-a)/(1-k)). The second-iterate Jacobian has det = (f'(p) f'(q)
// - k^2)^2 and trace 2 (f'(p) f'(q) + k^2) with f'(p) f'(q) = (1-k)^2 (4 + 2r - r^2): a complex
// pair of modulus |f'(p) f'(q) - k^2| crosses 1 when that equals -1:
// 3k^2 - (8 + 2 beta) k + (5 + 2 beta - beta^2) = 0; then Re(lambda) = trace/2 = 2k^2 - 1.
TEST(PaperClaimsCoupled, PositiveK2BifurcationMatchesAntiPhaseClosedForm) {
  const double beta = 2 - kAlpha;
  const double B = 8 + 2 * beta, C = 5 + 2 * beta - beta * beta;
  const double k_star = (B - std::sqrt(B * B - 12 * C)) / 6;
  const auto& c = Claim(1, "k2-bifurcation-positive");
  EXPECT_NEAR(Value(c, "k2_critical"), k_star, 1e-8);
  EXPECT_NEAR(Value(c, "multiplier_re"), 2 * k_star * k_star - 1, 1e-6);
  EXPECT_NEAR(std::hypot(Value(c, "multiplier_re"), Value(c, "multiplier_im")), 1.0, 1e-6);
  EXPECT_GT(std::abs(Value(c, "multiplier_im")), 0.1);  // genuinely complex: Neimark-Sacker
  EXPECT_NEAR(k_star, 0.33, 0.005);
  EXPECT_EQ(c.verdict, Verdict::kHolds);
}

TEST(PaperClaimsCoupled, DivergedFractionMatchesBoundedSquare) {
  // Uncoupled (k2 = 0): x0 stays bounded iff x0 + (a-1)/a is in [0, 1], i.e. x0 < 1/a for
  // x0 in [0, 1): P(bounded) = (1/a)^2 for both devices.
  const double p_div = 1.0 - 1.0 / (kAlpha * kAlpha);
  const auto& c = Claim(1, "k2-bifurcation-scenarios");
  // 100 attempts: binomial sigma = sqrt(p (1-p) / 100) = 0.031; 4 sigma.
  EXPECT_NEAR(Value(c, "diverged_fraction_k2_0"), p_div, 0.125);
  EXPECT_GT(Value(c, "period4_attempts_below"), 0.0);
  EXPECT_NEAR(Value(c, "lyapunov_k2_0.34"), 0.0, 1e-3);  // invariant circle after NS
}

TEST(PaperClaimsCoupled, MultistableStatesAreTheAntiPhaseCycle) {
  constexpr double k = 0.05;
  const double r = (2 - kAlpha) / (1 - k);
  const auto [u1, u2] = LogisticTwoCycle(r);
  const double x1 = (2 - kAlpha) / kAlpha * u1, x2 = (2 - kAlpha) / kAlpha * u2;
  const auto& c = Claim(1, "k2-multistability");
  EXPECT_EQ(Value(c, "stable_states"), 2.0);
  EXPECT_NEAR(Value(c, "state_high"), std::max(x1, x2), 1e-9);
  EXPECT_NEAR(Value(c, "state_low"), std::min(x1, x2), 1e-9);
  // The in-phase cycle's transverse multiplier (see above) exceeds +1 at k = 0.05.
  const double b = 2 + k - kAlpha;
  EXPECT_GT(4 + 2 * b - b * b + 4 * k + 4 * k * k, 1.0);
  // The devices are exchangeable and their ICs iid, so both phases are equally likely:
  // binomial(100, 1/2), sigma = 5; 4 sigma.
  EXPECT_NEAR(Value(c, "attempts_phase_high"), 50.0, 20.0);
  EXPECT_NEAR(Value(c, "attempts_phase_high") + Value(c, "attempts_phase_low"), 100.0, 0.5);
}

// ----------------------------------------------------------------------------------------
// m > 2 networks. Synchronous state x' = x (b - a x) with b = 2 + G - a, G = sum_j g^j.

double SyncRatio(double G) {
  const auto [hi, lo] = ScaledTwoCycle(2 + G - kAlpha, kAlpha);
  return hi / lo;
}

// Tolerance of a mean ratio over `attempts` random gain sets: the mean G has sigma
// sqrt(m) s / sqrt(12) / sqrt(attempts); 5 sigma times |dR/dG|, plus 1e-4 for the curvature
// of R over the spread of G (|R''| sigma_G^2 / 2 < 1e-4 for m <= 20).
double RatioTolerance(int m, int attempts) {
  const double G = m * (kE - kSpread / 2);
  const double dR = (SyncRatio(G + 1e-5) - SyncRatio(G - 1e-5)) / 2e-5;
  return 5 * std::abs(dR) * std::sqrt(m) * kSpread / std::sqrt(12.0) / std::sqrt(attempts) + 1e-4;
}

TEST(PaperClaimsCollective, Coll1RatioMatchesSynchronousClosedForm) {
  const auto& c = Claim(2, "coll1-ratio-vs-m");
  for (int m : {2, 5, 10, 15, 20}) {
    EXPECT_NEAR(Value(c, "mean_ratio_m" + std::to_string(m)), SyncRatio(m * (kE - kSpread / 2)),
                RatioTolerance(m, 100))
        << "m = " << m;
  }
  // Transverse multiplier of the synchronous cycle (f'(p) f'(q), perturbations with
  // sum g^j d^j = 0) = 4 + 2b - b^2 + 2G + G^2 = -1 at G* = ((2-a)^2 + 2a - 9)/(2a).
  const double g_star = ((2 - kAlpha) * (2 - kAlpha) + 2 * kAlpha - 9) / (2 * kAlpha);
  const double m_star = g_star / (kE - kSpread / 2);  // 22.3
  EXPECT_NEAR(Value(c, "first_m_not_period2"), m_star, 2.5);
  EXPECT_GE(Value(c, "monotone_up_to_m"), 20.0);
}

TEST(PaperClaimsCollective, Coll2RatioAtFixedMMatchesSynchronousClosedForm) {
  const auto& c = Claim(2, "coll2-ratio-vs-e");
  for (int m : {5, 10, 15}) {
    EXPECT_NEAR(Value(c, "m" + std::to_string(m) + "_ratio_at_e_-0.01"),
                SyncRatio(m * (kE - kSpread / 2)), RatioTolerance(m, 100))
        << "m = " << m;
  }
  // m = 15: all attempts period 2 only above G* / m + s/2 = -0.0156 (grid step 0.001).
  const double g_star = ((2 - kAlpha) * (2 - kAlpha) + 2 * kAlpha - 9) / (2 * kAlpha);
  EXPECT_NEAR(Value(c, "m15_e_lo"), g_star / 15 + kSpread / 2, 0.0025);
}

// A naive re-implementation of fig:CollMirror written for this test (std::mt19937_64, its own
// loop, no oscillators/ code): fractions of attempts that end in period 4 and that
// synchronise to 1e-2.
struct NaiveMirrorStats {
  double period4 = 0, synced = 0;
  double median_sync = 0;
};

NaiveMirrorStats NaiveMirror(bool mirror, int attempts) {
  constexpr int m = 10, steps = 3000;
  std::mt19937_64 gen(12345);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  NaiveMirrorStats st;
  std::vector<double> sync_steps;
  for (int a = 0; a < attempts; ++a) {
    std::vector<double> g(m), x(m);
    for (auto& v : g) v = kE - kSpread * u(gen);
    for (auto& v : x) v = 0.1 * u(gen);
    std::vector<double> s_hist;             // S_n
    std::vector<std::vector<double>> rows;  // x_n
    rows.push_back(x);
    for (int n = 0; n < steps; ++n) {
      double s = 0;
      for (int j = 0; j < m; ++j) s += g[j] * x[j];
      s_hist.push_back(s);
      const double mir = mirror && n >= 2 ? 2.0 * s_hist[n - 2] : 0.0;
      for (int i = 0; i < m; ++i) x[i] = x[i] * (2 - kAlpha * x[i] - kAlpha) + s + mir;
      rows.push_back(x);
    }
    // Period over the last 256 rows (all devices), tolerance 1e-9.
    int period = 0;
    for (int p : {1, 2, 4, 8, 16, 32, 64}) {
      bool ok = true;
      for (int n = steps - 255; n + p <= steps && ok; ++n) {
        for (int i = 0; i < m && ok; ++i) ok = std::abs(rows[n + p][i] - rows[n][i]) <= 1e-9;
      }
      if (ok) {
        period = p;
        break;
      }
    }
    st.period4 += period == 4;
    // Sync step: first n from which the spread stays <= 1e-2.
    int last_bad = -1;
    for (int n = 0; n <= steps; ++n) {
      const auto [lo, hi] = std::minmax_element(rows[n].begin(), rows[n].end());
      if (*hi - *lo > 1e-2) last_bad = n;
    }
    if (last_bad < steps) {
      st.synced += 1;
      sync_steps.push_back(last_bad + 1);
    }
  }
  st.period4 /= attempts;
  st.synced /= attempts;
  if (!sync_steps.empty()) {
    std::sort(sync_steps.begin(), sync_steps.end());
    st.median_sync = sync_steps[sync_steps.size() / 2];
  }
  return st;
}

TEST(PaperClaimsCollective, SyncStepsWithoutMirrorMatchIndependentSimulation) {
  const NaiveMirrorStats ref = NaiveMirror(false, 100);
  const auto& c = Claim(2, "collmirror-without-mirror");
  EXPECT_EQ(ref.synced, 1.0);
  EXPECT_EQ(Value(c, "synced_attempts"), 100.0);
  EXPECT_EQ(Value(c, "period2_attempts"), 100.0);
  // Different random draws: medians of integer sync steps agree within 2 steps.
  EXPECT_NEAR(Value(c, "sync_median_tol_1e-2"), ref.median_sync, 2.0);
}

// Fractions from 100 (claims) and 200 (reference) attempts: 4 sigma of the difference of two
// binomial proportions with p <= 0.8: 4 sqrt(0.25 (1/100 + 1/200)) = 0.245.
constexpr double kFractionTol = 0.245;

TEST(PaperClaimsCollective, MirrorPeriodFourFractionMatchesIndependentSimulation) {
  const NaiveMirrorStats ref = NaiveMirror(true, 200);
  const auto& c = Claim(2, "collmirror-mirror-period-four");
  EXPECT_NEAR(Value(c, "period4_attempts") / 100.0, ref.period4, kFractionTol);
}

TEST(PaperClaimsCollective, MirrorSyncFractionMatchesIndependentSimulation) {
  const NaiveMirrorStats ref = NaiveMirror(true, 200);
  const auto& c = Claim(2, "collmirror-mirror-sync");
  EXPECT_NEAR(Value(c, "synced_attempts") / 100.0, ref.synced, kFractionTol);
  EXPECT_LT(ref.synced, 0.9);  // the reference alone already contradicts "global sync"
  EXPECT_EQ(c.verdict, Verdict::kFails);
}

TEST(PaperClaimsCollective, MirrorSyncManifoldCycleHasPeriodFour) {
  // On the synchronous manifold with equal gains g = e - s/2 the network reduces to the
  // scalar x_{n+1} = f(x_n) + G x_n + 2 G x_{n-2} (mirror term 0 for n < 2), G = m g. The
  // library's network with mirror must follow it, and the reduced cycle has period 4.
  constexpr int m = 10;
  const double g = kE - kSpread / 2, G = m * g;
  std::vector<double> ref{0.05};
  for (int n = 0; n < 4000; ++n) {
    const double x = ref[n];
    const double mir = n >= 2 ? 2 * G * ref[n - 2] : 0.0;
    ref.push_back(x * (2 - kAlpha * x - kAlpha) + G * x + mir);
  }
  for (int n = 3900; n < 3996; ++n) EXPECT_NEAR(ref[n + 4], ref[n], 1e-12);
  EXPECT_GT(std::abs(ref[3998] - ref[3996]), 1e-2);  // not period 2

  osc::NetworkSpec spec;
  spec.num_devices = m;
  spec.alpha = kAlpha;
  spec.coupling = osc::CouplingKind::kPerDipole;
  spec.gains.assign(m, g);
  spec.mirror.enabled = true;
  spec.mirror.delay = 2;
  spec.mirror.gain = 2.0;
  const osc::NetworkModel model(spec);
  const osc::Trajectory t = osc::Simulate(model, osc::MakeInitialState(model, 0.05), 200);
  for (int n = 0; n <= 200; ++n) ASSERT_NEAR(t.x(n, 3), ref[n], 1e-12) << "step " << n;
}

// ----------------------------------------------------------------------------------------
// Delayed feedback (eq:delayed3eqs).

TEST(PaperClaimsDelayed, StationaryStateSolvesDelayed3Eqs) {
  // x = x (2 - a x - a) + (k3 + k4) x  ->  x = (1 - a + k3 + k4)/a (k3 = 0.2, k4 = -0.1).
  const auto& c = Claim(3, "delayed-stationary-formula");
  EXPECT_NEAR(Value(c, "delayed3eqs_x"), (1 - kAlpha + 0.1) / kAlpha, 1e-14);
  // Logistic form x = a x (1 - x) + (k3 + k4) x -> (a - 1 + k3 + k4)/a: the printed formula.
  EXPECT_NEAR(Value(c, "logistic_x"), (kAlpha - 1 + 0.1) / kAlpha, 1e-14);
  // Stray alpha: x = a x (2 - a x - a) + (k3+k4) x -> (2a - a^2 - 1 + k3 + k4)/a^2.
  EXPECT_NEAR(Value(c, "stray-alpha_x"),
              (2 * kAlpha - kAlpha * kAlpha - 1 + 0.1) / (kAlpha * kAlpha), 1e-14);
  EXPECT_EQ(c.verdict, Verdict::kFails);
}

TEST(PaperClaimsDelayed, JacobianEntriesMatchDerivativeOfTheMap) {
  const auto& c = Claim(3, "delayed-jacobian");
  // Central differences of a quadratic map are exact up to rounding ~1e-16 / h = 1e-10.
  EXPECT_LT(Value(c, "max_error"), 1e-8);
}

TEST(PaperClaimsDelayed, FirstPeriodDoublingMatchesCharacteristicPolynomial) {
  // x = 0: lambda^3 - (2 - a) lambda^2 - k3 lambda - k4 has the root -1 at a = 3 - k3 + k4.
  auto pd1 = [](double k3, double k4) { return 3 - k3 + k4; };
  const auto& f1 = Claim(3, "bfdelay-k3-0.45");
  EXPECT_NEAR(Value(f1, "pd1_no_delay"), 3.0, kBoundTol);
  EXPECT_NEAR(Value(f1, "pd1"), pd1(0.45, 0), kBoundTol);
  EXPECT_NEAR(Value(f1, "diagram_period2_onset"), pd1(0.45, 0), 0.01);  // grid + slow convergence
  const auto& f2 = Claim(3, "bfdelay-k3-k4-minus-0.45");
  EXPECT_NEAR(Value(f2, "pd1"), pd1(-0.45, -0.45), kBoundTol);
  const auto& e = Claim(3, "eigdel-shift-directions");
  EXPECT_NEAR(Value(e, "pd1_k3_0.2_k4_0"), pd1(0.2, 0), kBoundTol);
  EXPECT_NEAR(Value(e, "pd1_k3_-0.2_k4_0"), pd1(-0.2, 0), kBoundTol);
  EXPECT_NEAR(Value(e, "pd1_k3_0_k4_0.05"), pd1(0, 0.05), kBoundTol);
  EXPECT_NEAR(Value(e, "pd1_k3_0_k4_-0.2"), pd1(0, -0.2), kBoundTol);
}

// Period of x' = x (2 - a x - a) + k3 x_{n-1} + k4 x_{n-2} from x0 = 0.05 (naive loop).
int NaivePeriod(double a, double k3, double k4) {
  std::vector<double> x{0.05, 0.05, 0.05};
  for (int n = 0; n < 200000; ++n) {
    const size_t i = x.size() - 1;
    x.push_back(x[i] * (2 - a * x[i] - a) + k3 * x[i - 1] + k4 * x[i - 2]);
  }
  for (int p : {1, 2, 4, 8}) {
    bool ok = true;
    for (size_t n = x.size() - 64; n + p < x.size() && ok; ++n)
      ok = std::abs(x[n + p] - x[n]) < 1e-9;
    if (ok) return p;
  }
  return 0;
}

TEST(PaperClaimsDelayed, SecondPeriodDoublingSeparatesPeriodTwoFromFour) {
  const auto& f2 = Claim(3, "bfdelay-k3-k4-minus-0.45");
  // Without delay: the logistic-family value 1 + sqrt(6).
  EXPECT_NEAR(Value(f2, "pd2_no_delay"), 1 + std::sqrt(6.0), kBoundTol);
  const double pd2 = Value(f2, "pd2");
  EXPECT_EQ(NaivePeriod(pd2 - 0.01, -0.45, -0.45), 2);
  EXPECT_EQ(NaivePeriod(pd2 + 0.01, -0.45, -0.45), 4);
  const auto& f1 = Claim(3, "bfdelay-k3-0.45");
  EXPECT_EQ(NaivePeriod(Value(f1, "pd2") - 0.01, 0.45, 0), 2);
  EXPECT_EQ(NaivePeriod(Value(f1, "pd2") + 0.01, 0.45, 0), 4);
}

TEST(PaperClaimsDelayed, K3StabilityRangeMatchesJuryConditions) {
  // lambda^2 + (a - 2) lambda - k3: stable iff |k3| < 1, p(1) = a - 1 - k3 > 0 and
  // p(-1) = 3 - a - k3 > 0, i.e. k3 in (-1, 3 - a) for a = 3.1.
  const auto& c = Claim(3, "k3-non-periodic-range");
  EXPECT_NEAR(Value(c, "k3_lower"), -1.0, kBoundTol);
  EXPECT_NEAR(Value(c, "k3_upper"), 3 - kAlpha, kBoundTol);
  EXPECT_GT(Value(c, "period2_points_in_claimed_range"), 0.0);  // -0.1 < k3 <= -0.0333 is period 2
  EXPECT_EQ(c.verdict, Verdict::kFails);
}

TEST(PaperClaimsDelayed, K4FixedPointStableRangeMatchesJuryConditions) {
  // k3 = 0: lambda^3 + (a - 2) lambda^2 - k4. Jury: -p(-1) = k4 - (a - 3) > 0 and
  // 1 - k4^2 > (a - 2) k4  ->  k4 in (a - 3, 0.591): x = 0 is stable on all of (0.1, 0.3].
  const double upper = (-(kAlpha - 2) + std::sqrt((kAlpha - 2) * (kAlpha - 2) + 4)) / 2;
  ASSERT_GT(upper, 0.3);
  const auto& c = Claim(3, "k4-period-four-range");
  // Grid k4 = 0, 0.01, ..., 0.3: the 20 points 0.11..0.30 are inside the stable range; the
  // point 0.11 converges at rate 0.9+ and may still be classified as not yet stationary.
  EXPECT_GE(Value(c, "k3_0_period1_points"), 19.0);
  EXPECT_EQ(Value(c, "k3_0_period4_points"), 0.0);
  EXPECT_EQ(Value(c, "k3_0.138_period4_points"), 0.0);
  EXPECT_EQ(c.verdict, Verdict::kFails);
}

// ----------------------------------------------------------------------------------------
// The table as a whole.

TEST(PaperClaims, EveryClaimNamesAnExistingTest) {
  const auto* unit = ::testing::UnitTest::GetInstance();
  std::vector<std::string> names;
  for (int i = 0; i < unit->total_test_suite_count(); ++i) {
    const auto* suite = unit->GetTestSuite(i);
    for (int j = 0; j < suite->total_test_count(); ++j) {
      names.push_back(std::string(suite->name()) + "." + suite->GetTestInfo(j)->name());
    }
  }
  for (int s = 0; s < 4; ++s) {
    for (const auto& c : Section(s)) {
      // Every "PaperClaims<Suite>.<Test>" mentioned in the row must exist.
      size_t pos = 0;
      int mentioned = 0;
      while ((pos = c.test.find("PaperClaims", pos)) != std::string::npos) {
        size_t end = pos;
        while (end < c.test.size() && (std::isalnum(static_cast<unsigned char>(c.test[end])) ||
                                       c.test[end] == '.' || c.test[end] == '_')) {
          ++end;
        }
        std::string name = c.test.substr(pos, end - pos);
        while (!name.empty() && name.back() == '.') name.pop_back();
        EXPECT_NE(std::find(names.begin(), names.end(), name), names.end())
            << c.id << " names missing test " << name;
        ++mentioned;
        pos = end;
      }
      EXPECT_GT(mentioned, 0) << c.id << " names no test";
    }
  }
}

TEST(PaperClaims, TableIsIdenticalForAnyThreadCount) {
  PaperClaimsOptions small;
  small.attempts = 8;
  small.coll_steps = 1000;
  small.transient = 500;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const std::string one = PaperClaimsJson(ComputePaperClaims(small), small);
  omp_set_num_threads(2);
  const std::string two = PaperClaimsJson(ComputePaperClaims(small), small);
  omp_set_num_threads(saved);
  EXPECT_EQ(one, two);
}

TEST(PaperClaims, InvalidOptionsNameTheField) {
  PaperClaimsOptions bad;
  bad.attempts = 0;
  try {
    ComputePaperClaims(bad);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("paper.attempts = 0; must be in [1, 100000]"));
  }
}

}  // namespace
}  // namespace shoal::tools
