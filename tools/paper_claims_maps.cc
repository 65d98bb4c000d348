// Claims about the single maps of Sec. II: the logistic map, its transformation
// eq:transformedSystem, their stationary states and stability regions, and the period-2 values
// at alpha = 3.1 (fig:TeorDesynch, and the hardware values of Sec. III).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>

#include "common/error.h"
#include "common/random.h"
#include "oscillators/map.h"
#include "oscillators/network.h"
#include "oscillators/stationary.h"
#include "tools/paper_analysis.h"
#include "tools/paper_claim_sections.h"

namespace shoal::tools {
namespace {

using osc::MapKind;

constexpr double kAlpha = 3.1;  // the paper's working point throughout Sec. II

// |multiplier| of the stationary state of `kind` that is (or is not) x = 0.
double StateRadius(MapKind kind, double alpha, bool zero_state) {
  const auto states = osc::MapStationaryStates(kind, alpha);
  for (const auto& s : states) {
    if ((s.x == 0.0) == zero_state) return std::abs(s.multiplier);
  }
  // The two states coincide (alpha = 1): the one listed is both.
  return std::abs(states.front().multiplier);
}

// Stability interval (lo, hi) of one stationary state: bisection outward from `inside`.
std::pair<double, double> StabilityInterval(
    MapKind kind, bool zero_state, double inside, double below, double above) {
  auto radius = [&](double a, std::complex<double>* c) {
    const double r = StateRadius(kind, a, zero_state);
    if (c != nullptr) *c = r;
    return r;
  };
  // 1e-12: far below the paper's integer bounds; bisection cost ~40 evaluations.
  const double lo = BisectBifurcation(radius, inside, below, 1e-12).parameter;
  const double hi = BisectBifurcation(radius, inside, above, 1e-12).parameter;
  return {lo, hi};
}

PaperClaim StationaryClaim(MapKind kind) {
  const bool logistic = kind == MapKind::kLogistic;
  // State 0 is stable around alpha = 0.5 (logistic) / 2 (transformed), the other one around
  // the other point; the brackets lie well outside the expected bounds.
  const auto zero = logistic ? StabilityInterval(kind, true, 0.5, -1.7, 1.8)
                             : StabilityInterval(kind, true, 2.0, 0.3, 3.7);
  const auto other = logistic ? StabilityInterval(kind, false, 2.0, 0.3, 3.7)
                              : StabilityInterval(kind, false, 0.5, -1.7, 1.8);
  const auto states = osc::MapStationaryStates(kind, kAlpha);
  double x_other = 0.0;
  for (const auto& s : states) {
    if (s.x != 0.0) x_other = s.x;
  }
  PaperClaim c;
  c.values = {{"zero_stable_lo", zero.first},
              {"zero_stable_hi", zero.second},
              {"other_stable_lo", other.first},
              {"other_stable_hi", other.second},
              {"other_x_at_3.1", x_other}};
  auto close = [](std::pair<double, double> got, double lo, double hi) {
    return std::abs(got.first - lo) < 1e-9 && std::abs(got.second - hi) < 1e-9;
  };
  const bool ok = logistic ? close(zero, -1, 1) && close(other, 1, 3)
                           : close(zero, 1, 3) && close(other, -1, 1);
  c.verdict = ok ? Verdict::kHolds : Verdict::kFails;
  c.shoal_value = fmt::format(
      "x=0 stable for alpha in ({:.9f}, {:.9f}); x={} stable for alpha in ({:.9f}, {:.9f}); at "
      "alpha=3.1 the non-zero state is {:.6f}",
      zero.first, zero.second, logistic ? "(a-1)/a" : "-(a-1)/a", other.first, other.second,
      x_other);
  if (logistic) {
    c.id = "logistic-stationary-states";
    c.label = "Sec. II (logistic map)";
    c.claim =
        "x_st = {0, (alpha-1)/alpha}; x_st1 = 0 is stable for alpha in (-1..1), "
        "x_st2 = (alpha-1)/alpha for alpha in (1..3)";
    c.paper_value = "(-1, 1) and (1, 3)";
    c.reading =
        "Plain logistic map x' = alpha x (1 - x); stability = |f'(x_st)| < 1, bounds by "
        "bisection on the multiplier returned by osc::MapStationaryStates.";
    c.test = "PaperClaimsMaps.LogisticStabilityRegionsMatchMultiplierClosedForm";
  } else {
    c.id = "transformed-stationary-states";
    c.label = "eq:transformedSystem";
    c.claim = "x_st1 = -(alpha-1)/alpha is stable in alpha = (-1..1) and x_st2 = 0 in (1..3)";
    c.paper_value = "(-1, 1) and (1, 3)";
    c.reading =
        "x' = x (2 - alpha x - alpha); multipliers f'(0) = 2 - alpha and "
        "f'(-(alpha-1)/alpha) = alpha.";
    c.test = "PaperClaimsMaps.TransformedStabilityRegionsMatchMultiplierClosedForm";
  }
  return c;
}

PaperClaim ConjugacyClaim() {
  // One-step conjugacy error |T(f_log(T^-1 x)) - f_tr(x)| on a grid of alphas and points of
  // each map's bounded interval (one step only: iterating would amplify rounding in chaos).
  double worst = 0.0;
  for (double alpha : {0.5, 2.0, 2.9, 3.1, 3.5, 3.9}) {
    const double c = osc::ConjugacyShift(alpha);
    for (int i = 0; i <= 200; ++i) {
      const double x = -c + (1.0 / 200.0) * i;  // y = x + c covers [0, 1]
      const double via_logistic = osc::LogisticToTransformed(
          alpha, osc::EvalMap(MapKind::kLogistic, alpha, osc::TransformedToLogistic(alpha, x)));
      worst =
          std::max(worst, std::abs(via_logistic - osc::EvalMap(MapKind::kTransformed, alpha, x)));
    }
  }
  PaperClaim c;
  c.id = "transformation-conjugacy";
  c.label = "eq:transformedSystem";
  c.claim =
      "Inserting y_n = x_n + (alpha-1)/alpha into the logistic map gives "
      "x_{n+1} = x_n (2 - alpha x_n - alpha)";
  c.paper_value = "exact identity";
  c.shoal_value =
      fmt::format("max one-step conjugacy error {:.2e} over 6 alphas x 201 points", worst);
  c.values = {{"max_error", worst}};
  // 1e-14: a few ulps of O(1) values after three roundings.
  c.verdict = worst < 1e-14 ? Verdict::kHolds : Verdict::kFails;
  c.reading =
      "The logistic variable is y = x + (alpha-1)/alpha (the paper's wording 'y_n = x_n "
      "+ ...' with y the logistic and x the new variable).";
  c.test = "PaperClaimsMaps.ConjugacyErrorIsRounding";
  return c;
}

PaperClaim PeriodTwoClaim() {
  const auto orbit = osc::MapPeriodTwoOrbit(MapKind::kTransformed, kAlpha);
  SHOAL_CHECK(orbit.size() == 1) << "transformed map has a 2-cycle at alpha = 3.1";
  const auto logistic = osc::MapPeriodTwoOrbit(MapKind::kLogistic, kAlpha);
  SHOAL_CHECK(logistic.size() == 1);
  // The same values by iterating one device from the paper's x0 = 0.1 (fig:timeOsciDiagram1).
  osc::NetworkSpec spec;
  spec.alpha = kAlpha;
  const osc::NetworkModel model(spec);
  osc::NetworkState state = osc::MakeInitialState(model, 0.1);
  osc::NetworkWorkspace ws(model);
  osc::Run(model, state, ws, 2000);
  const double a = state.x[0];
  osc::Step(model, state, ws);
  const double b = state.x[0];
  const double hi = std::max(a, b), lo = std::min(a, b);

  auto trunc5 = [](double v) { return std::trunc(v * 1e5) / 1e5; };
  const bool truncated_match = trunc5(orbit[0].high) == 0.08714 && trunc5(orbit[0].low) == -0.11940;
  PaperClaim c;
  c.id = "period-two-values-alpha-3.1";
  c.label = "eq:transformedSystem, fig:timeOsciDiagram1 (Sec. III)";
  c.claim = "Period-two motion at alpha = 3.1 has the values x_n = 0.08714, -0.11940";
  c.paper_value = "0.08714, -0.11940";
  c.shoal_value = fmt::format(
      "transformed map: {:.7f}, {:.7f} (multiplier {:.4f}); iterated from x0 = 0.1: {:.7f}, "
      "{:.7f}; logistic map: {:.5f}, {:.5f}",
      orbit[0].high, orbit[0].low, orbit[0].multiplier, hi, lo, logistic[0].high, logistic[0].low);
  c.values = {{"high", orbit[0].high},
              {"low", orbit[0].low},
              {"multiplier", orbit[0].multiplier},
              {"iterated_high", hi},
              {"iterated_low", lo}};
  c.verdict = truncated_match ? Verdict::kHoldsUnderReading : Verdict::kFails;
  c.reading =
      "The transformed map eq:transformedSystem (not the logistic map, whose 2-cycle is "
      "0.76457/0.55801). The paper's digits are the exact values TRUNCATED to 5 "
      "decimals: 0.0871472 rounds to 0.08715, the paper prints 0.08714.";
  c.test = "PaperClaimsMaps.PeriodTwoValuesMatchQuadraticClosedForm";
  return c;
}

PaperClaim TeorDesynchClaim() {
  // Two uncoupled devices (k2 = 0), g^1 = g^2 = 0.1, on the 2-cycle: in phase and in
  // anti-phase. The received term is g^1 x^1 + g^2 x^2.
  const auto orbit = osc::MapPeriodTwoOrbit(MapKind::kTransformed, kAlpha);
  SHOAL_CHECK(orbit.size() == 1);
  constexpr double g = 0.1;
  osc::NetworkSpec spec;
  spec.alpha = kAlpha;
  spec.num_devices = 2;
  const osc::NetworkModel model(spec);
  double in_max = -1e300, in_min = 1e300, anti_max = -1e300, anti_min = 1e300;
  for (int phase = 0; phase < 2; ++phase) {
    Eigen::VectorXd x0(2);
    x0 << orbit[0].high, phase == 0 ? orbit[0].high : orbit[0].low;
    const osc::Trajectory t = osc::Simulate(model, osc::MakeInitialState(model, x0), 64);
    for (Eigen::Index n = 0; n < t.x.rows(); ++n) {
      const double s = g * t.x(n, 0) + g * t.x(n, 1);
      double& mx = phase == 0 ? in_max : anti_max;
      double& mn = phase == 0 ? in_min : anti_min;
      mx = std::max(mx, s);
      mn = std::min(mn, s);
    }
  }
  PaperClaim c;
  c.id = "teor-desynch-extremes";
  c.label = "fig:TeorDesynch";
  c.claim =
      "The maximum and minimum of the received sum g^1 x^1 + g^2 x^2 (g^1 = g^2 = 0.1, "
      "alpha = 3.1, k2 = 0) are generated by x_n (g^1 + g^2) and x_n (g^1 - g^2)";
  c.paper_value = "x_n (g1+g2), x_n (g1-g2)";
  c.shoal_value = fmt::format(
      "in phase: {:.6f} .. {:.6f} (= 0.2 x_high, 0.2 x_low); anti-phase: {:.6f} (constant, "
      "= 0.1 (x_high + x_low), not x_n (g1 - g2) = 0)",
      in_min, in_max, anti_max);
  c.values = {{"in_phase_max", in_max},
              {"in_phase_min", in_min},
              {"anti_phase", anti_max},
              {"anti_phase_spread", anti_max - anti_min}};
  c.verdict = Verdict::kAmbiguous;
  c.reading =
      "Both extremes come from the in-phase state, (g1+g2) x_high and (g1+g2) x_low; "
      "the anti-phase sum is g1 x_high + g2 x_low, which equals 'x_n (g1 - g2)' only if "
      "the 2-cycle were symmetric (x_low = -x_high). It is not (0.0871 vs -0.1194), so "
      "the statement holds only as an approximation, and with g1 = g2 literally "
      "x_n (g1 - g2) = 0.";
  c.test = "PaperClaimsMaps.TeorDesynchSumsMatchPeriodTwoValues";
  return c;
}

}  // namespace

std::vector<PaperClaim> MapClaims(const PaperClaimsOptions& /*options*/) {
  return {StationaryClaim(MapKind::kLogistic), ConjugacyClaim(),
          StationaryClaim(MapKind::kTransformed), PeriodTwoClaim(), TeorDesynchClaim()};
}

}  // namespace shoal::tools
