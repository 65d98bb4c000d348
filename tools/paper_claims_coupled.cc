// Claims about the m = 2 coupled system of Sec. II-B (eq:coupl121 with one-way coupling to
// the other device, eq:couplSecond, fig:eigenVCoupl, fig:BFe).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

#include "common/error.h"
#include "oscillators/bifurcation.h"
#include "oscillators/lyapunov.h"
#include "oscillators/network.h"
#include "oscillators/second_iterate.h"
#include "oscillators/stationary.h"
#include "tools/paper_analysis.h"
#include "tools/paper_claim_sections.h"

namespace shoal::tools {
namespace {

constexpr double kAlpha = 3.1;
// Bisection tolerance on k2: far below the paper's two digits.
constexpr double kK2Tolerance = 1e-10;

osc::NetworkSpec PairSpec(double k2) {
  osc::NetworkSpec spec;
  spec.num_devices = 2;
  spec.alpha = kAlpha;
  spec.coupling = osc::CouplingKind::kNeighbour;
  spec.boundary = osc::Boundary::kRing;
  spec.k2 = k2;
  return spec;
}

PaperClaim SixteenStatesClaim() {
  const auto at = [](double k2) { return osc::CoupledPairStationaryStates(kAlpha, k2); };
  const auto generic = at(0.1);
  const auto uncoupled = at(0.0);
  int real = 0;
  for (const auto& s : generic) real += s.real ? 1 : 0;
  PaperClaim c;
  c.id = "second-iterate-16-states";
  c.label = "eq:couplSecond";
  c.claim =
      "The second iterate of the m = 2 system is a 4th-order system with 16 stationary "
      "states";
  c.paper_value = "16";
  c.shoal_value =
      fmt::format("{} solutions of F(F(x)) = x at k2 = 0.1 ({} real), {} at k2 = 0 (all real)",
                  generic.size(), real, uncoupled.size());
  c.values = {{"states_k2_0.1", static_cast<double>(generic.size())},
              {"real_states_k2_0.1", static_cast<double>(real)},
              {"states_k2_0", static_cast<double>(uncoupled.size())}};
  c.verdict = generic.size() == 16 && uncoupled.size() == 16 ? Verdict::kHoldsUnderReading
                                                             : Verdict::kFails;
  c.reading =
      "Complex solutions counted (Bezout bound 4 x 4 = 16); they include the 4 fixed "
      "points of F. The printed eq:couplSecond has a typo (y_n^{i+1} inside the nested "
      "map); the consistent second iterate of F(x1,x2) = (f(x1)+k2 x2, f(x2)+k2 x1) is "
      "used.";
  c.test = "PaperClaimsCoupled.UncoupledSecondIterateHasTheSixteenProductStates";
  return c;
}

PaperClaim BifurcationClaim(bool negative_side) {
  const osc::SecondIterateOptions options;
  auto radius = [&](double k2, std::complex<double>* critical) {
    return CoupledPairMinRadius(kAlpha, k2, options, critical);
  };
  // Brackets: stable at -0.20 / +0.30, no stable period-2 state at -0.25 / +0.40.
  const BifurcationPoint p = negative_side ? BisectBifurcation(radius, -0.20, -0.25, kK2Tolerance)
                                           : BisectBifurcation(radius, 0.30, 0.40, kK2Tolerance);
  PaperClaim c;
  const double paper = negative_side ? -0.21 : 0.33;
  const BifurcationType expected =
      negative_side ? BifurcationType::kPeriodDoubling : BifurcationType::kNeimarkSacker;
  c.id = negative_side ? "k2-bifurcation-negative" : "k2-bifurcation-positive";
  c.label = "fig:eigenVCoupl2, fig:BFe4";
  c.claim = negative_side
                ? "Bifurcation at k2 = -0.21 (alpha = 3.1, m = 2): a period-doubling scenario for "
                  "k2 < 0"
                : "Bifurcation at k2 = 0.33 (alpha = 3.1, m = 2): a Neimark-Sacker bifurcation "
                  "for k2 > 0";
  c.paper_value = negative_side ? "-0.21, period-doubling" : "0.33, Neimark-Sacker";
  c.shoal_value = fmt::format("k2* = {:.6f}, {}; critical multiplier {:.4f}{:+.4f}i (|.| = {:.6f})",
                              p.parameter, ToString(p.type), p.multiplier.real(),
                              p.multiplier.imag(), std::abs(p.multiplier));
  c.values = {{"k2_critical", p.parameter},
              {"multiplier_re", p.multiplier.real()},
              {"multiplier_im", p.multiplier.imag()}};
  // 0.005: the paper quotes two decimals.
  const bool ok = std::abs(p.parameter - paper) <= 0.005 && p.type == expected;
  c.verdict = ok ? Verdict::kHolds : Verdict::kFails;
  c.reading = negative_side
                  ? "Last stable period-2 state = the in-phase 2-cycle x1 = x2; it loses "
                    "stability transversally (eigenvector (1,-1)) with multiplier -1. Bisection on "
                    "the smallest spectral radius of DG over the real period-2 solutions of "
                    "eq:couplSecond (osc::CoupledPairStationaryStates)."
                  : "Last stable period-2 state = the anti-phase 2-cycle (x1, x2) = (p, q) -> "
                    "(q, p); a complex pair of DG leaves the unit circle. Same bisection.";
  c.test = negative_side ? "PaperClaimsCoupled.NegativeK2BifurcationMatchesTransverseClosedForm"
                         : "PaperClaimsCoupled.PositiveK2BifurcationMatchesAntiPhaseClosedForm";
  return c;
}

PaperClaim ScenarioClaim(const PaperClaimsOptions& options) {
  // fig:BFe4 as a diagram: k2 in [-0.40, 0.50] (step 0.01), ICs U[0, 1) as in the caption.
  osc::BifurcationSpec spec;
  spec.base = PairSpec(0.0);
  spec.parameter = osc::SweepParameter::kK2;
  spec.from = -0.40;
  spec.to = 0.50;
  spec.num_values = 91;
  spec.attempts = options.attempts;
  spec.transient = options.transient;
  spec.record = 128;
  spec.x0_lo = 0.0;
  spec.x0_hi = 1.0;
  spec.seed = options.seed;
  spec.period.transient = options.transient;
  spec.period.window = 128;
  spec.period.max_period = 32;
  const osc::BifurcationResult r = osc::ComputeBifurcation(spec);

  int diverged = 0;
  double lowest_p2 = std::numeric_limits<double>::infinity();
  double highest_p2 = -std::numeric_limits<double>::infinity();
  int p4_below = 0;                            // attempts with period 4 at k2 < -0.21
  int aperiodic_above = 0, bounded_above = 0;  // k2 > 0.331
  for (int k = 0; k < spec.num_values; ++k) {
    const double v = r.values[static_cast<size_t>(k)];
    for (int a = 0; a < r.attempts; ++a) {
      const auto& o = r.orbit[r.item(k, a)];
      if (!r.outcome[r.item(k, a)].ok()) {
        ++diverged;
        continue;
      }
      if (o.kind == osc::OrbitKind::kPeriodic && o.period == 2) {
        lowest_p2 = std::min(lowest_p2, v);
        highest_p2 = std::max(highest_p2, v);
      }
      if (v < -0.2105 && o.kind == osc::OrbitKind::kPeriodic && o.period == 4) ++p4_below;
      if (v > 0.331) {
        ++bounded_above;
        if (o.kind == osc::OrbitKind::kAperiodic) ++aperiodic_above;
      }
    }
  }
  const double frac_div = static_cast<double>(diverged) / (spec.num_values * spec.attempts);
  // Diverged fraction at the grid point k2 = 0 (index 40): the uncoupled maps.
  int diverged_k2_0 = 0;
  for (int a = 0; a < r.attempts; ++a) diverged_k2_0 += r.outcome[r.item(40, a)].ok() ? 0 : 1;

  // Largest Lyapunov exponent just past the Neimark-Sacker point: ~0 on an invariant circle.
  const osc::NetworkModel model(PairSpec(0.34));
  Eigen::VectorXd x0(2);
  x0 << 0.05, 0.02;
  osc::LyapunovOptions lyap;
  lyap.transient = options.transient;
  lyap.steps = 100000;
  const osc::LyapunovResult ly =
      osc::NetworkLyapunov(model, osc::MakeInitialState(model, x0), lyap);

  PaperClaim c;
  c.id = "k2-bifurcation-scenarios";
  c.label = "fig:BFe4";
  c.claim =
      "Period-doubling (k2 < 0) and Neimark-Sacker (k2 > 0) scenarios, alpha = 3.1, "
      "initial conditions random in [0 ... 1]";
  c.paper_value = "";
  c.shoal_value = fmt::format(
      "period 2 for k2 in [{:.2f}, {:.2f}] on a 0.01 grid; {} period-4 attempts below -0.21; "
      "{} of {} bounded attempts above 0.331 aperiodic; lambda_max(k2 = 0.34) = {:.1e} "
      "(invariant circle); {:.1f}% of ICs in [0,1]^2 diverge",
      lowest_p2, highest_p2, p4_below, aperiodic_above, bounded_above, ly.exponent,
      100.0 * frac_div);
  c.values = {{"period2_lowest_k2", lowest_p2},
              {"period2_highest_k2", highest_p2},
              {"period4_attempts_below", p4_below},
              {"aperiodic_attempts_above", aperiodic_above},
              {"lyapunov_k2_0.34", ly.exponent},
              {"diverged_fraction", frac_div},
              {"diverged_fraction_k2_0", static_cast<double>(diverged_k2_0) / r.attempts}};
  // Past a Neimark-Sacker point most orbits lie on an invariant circle (aperiodic, exponent
  // ~0); mode-locked windows give some periodic ones, hence "most", not "all".
  const bool scenario = p4_below > 0 && bounded_above > 0 && 2 * aperiodic_above > bounded_above &&
                        std::abs(ly.exponent) < 1e-3;
  c.verdict = scenario ? Verdict::kHoldsUnderReading : Verdict::kFails;
  c.reading =
      "m = 2 ring with k2 coupling. The scenarios are as stated, but initial conditions "
      "in [0, 1] mostly diverge: the bounded set of the transformed map is x in "
      "[-(a-1)/a, 1-(a-1)/a] = [-0.677, 0.323], so only ICs with both x_0^i < 0.323 stay "
      "(about 10%). Diverged attempts are dropped from the diagram.";
  c.test =
      "PaperClaimsCoupled.DivergedFractionMatchesBoundedSquare (diverged fraction); the "
      "bifurcation points are backed by the two closed-form tests above";
  return c;
}

PaperClaim MultistabilityClaim(const PaperClaimsOptions& options) {
  constexpr double k2 = 0.05;
  const auto states = osc::CoupledPairStationaryStates(kAlpha, k2);
  int stable = 0;
  double s_hi = 0.0, s_lo = 0.0;
  for (const auto& s : states) {
    if (s.real && s.stable && !s.fixed_point_of_f) {
      ++stable;
      s_hi = std::max(s.x[0].real(), s.x[1].real());
      s_lo = std::min(s.x[0].real(), s.x[1].real());
    }
  }
  // Where random ICs in [0, 0.1) go: the 2-cycle phase at an even step (device 0 high or low).
  osc::BifurcationSpec spec;
  spec.base = PairSpec(k2);
  spec.parameter = osc::SweepParameter::kK2;
  spec.from = spec.to = k2;
  spec.num_values = 1;
  spec.attempts = options.attempts;
  spec.transient = options.transient;  // even: phases compare at the same parity
  spec.transient += spec.transient % 2;
  spec.record = 64;
  spec.seed = options.seed;
  spec.device = 0;
  spec.period.transient = spec.transient;
  spec.period.window = 64;
  spec.period.max_period = 16;
  const osc::BifurcationResult r = osc::ComputeBifurcation(spec);
  int high_phase = 0, low_phase = 0, other = 0;
  for (int a = 0; a < r.attempts; ++a) {
    const auto& o = r.orbit[r.item(0, a)];
    if (!r.outcome[r.item(0, a)].ok() || o.period != 2) {
      ++other;
    } else if (r.sample(0, a, 0) > r.sample(0, a, 1)) {
      ++high_phase;
    } else {
      ++low_phase;
    }
  }
  PaperClaim c;
  c.id = "k2-multistability";
  c.label = "fig:BFe3";
  c.claim =
      "Multiple stable stationary states in the coupled system, m = 2, k2 = 0.05, initial "
      "conditions random in [0 ... 0.1]; switching between them by varying x_0^i";
  c.paper_value = "multiple";
  c.shoal_value = fmt::format(
      "{} stable real period-2 states of eq:couplSecond: (x1, x2) = ({:.5f}, {:.5f}) and its "
      "swap; random ICs reach device-0-high {} / device-0-low {} / other {} times",
      stable, s_hi, s_lo, high_phase, low_phase, other);
  c.values = {{"stable_states", stable},
              {"state_high", s_hi},
              {"state_low", s_lo},
              {"attempts_phase_high", high_phase},
              {"attempts_phase_low", low_phase},
              {"attempts_other", other}};
  const bool multi = stable >= 2 && high_phase > 0 && low_phase > 0;
  c.verdict = multi ? Verdict::kHoldsUnderReading : Verdict::kFails;
  c.reading =
      "alpha = 3.1. The two stable stationary states of the second iterate are the two "
      "phases of ONE anti-phase 2-cycle (device 1 high while device 2 low, or the "
      "reverse); which one is reached depends on x_0. The in-phase 2-cycle is no longer "
      "stable at k2 = 0.05: its transverse multiplier passes +1 at k2 = 0.0491.";
  c.test = "PaperClaimsCoupled.MultistableStatesAreTheAntiPhaseCycle";
  return c;
}

}  // namespace

std::vector<PaperClaim> CoupledPairClaims(const PaperClaimsOptions& options) {
  return {SixteenStatesClaim(), BifurcationClaim(true), BifurcationClaim(false),
          ScenarioClaim(options), MultistabilityClaim(options)};
}

}  // namespace shoal::tools
