// Claims about delayed feedback (Sec. II-C): eq:coupledSystemDF / eq:delayed3eqs, the
// stationary-state formula, eq:delyedJacobian, fig:BFDelay, fig:BFDelayK2 and fig:EigDel.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "common/error.h"
#include "common/random.h"
#include "oscillators/bifurcation.h"
#include "oscillators/delayed.h"
#include "oscillators/map.h"
#include "tools/paper_analysis.h"
#include "tools/paper_claim_sections.h"

namespace shoal::tools {
namespace {

using osc::DelayedForm;
constexpr double kAlpha = 3.1;

PaperClaim StationaryFormulaClaim() {
  constexpr double k3 = 0.2, k4 = -0.1;  // a generic point
  std::map<std::string, double> values;
  std::string text;
  bool printed_ok_for_3eqs = false;
  for (DelayedForm form :
       {DelayedForm::kDelayed3Eqs, DelayedForm::kStrayAlpha, DelayedForm::kLogisticForm}) {
    const auto states = osc::DelayedStationaryStates(form, kAlpha, k3, k4);
    const double x = states.size() > 1 ? states[1].x : 0.0;
    const double printed = (kAlpha - 1.0 + k3 + k4) / kAlpha;
    // Residual of the variant's own fixed-point equation at the printed formula.
    const double res =
        std::abs(osc::EvalMap(osc::MapOf(form), kAlpha, printed) + (k3 + k4) * printed - printed);
    values[fmt::format("{}_x", osc::ToString(form))] = x;
    values[fmt::format("{}_residual_of_printed", osc::ToString(form))] = res;
    text += fmt::format("{}: x_st = {:.6f} (printed formula's residual {:.2e}); ",
                        osc::ToString(form), x, res);
    if (form == DelayedForm::kDelayed3Eqs) printed_ok_for_3eqs = res < 1e-12;
  }
  values["printed_formula"] = (kAlpha - 1.0 + k3 + k4) / kAlpha;
  PaperClaim c;
  c.id = "delayed-stationary-formula";
  c.label = "eq:delayed3eqs";
  c.claim =
      "The non-periodical stationary states are x_st = y_st = z_st = "
      "{0, (a - 1 + k3 + k4)/a}";
  c.paper_value = fmt::format("(a-1+k3+k4)/a = {:.6f} at a = 3.1, k3 = 0.2, k4 = -0.1",
                              values["printed_formula"]);
  c.shoal_value = text;
  c.values = values;
  c.verdict = printed_ok_for_3eqs ? Verdict::kHolds : Verdict::kFails;
  c.reading =
      "For eq:delayed3eqs (the system the paper analyses, with the Jacobian it prints) "
      "x = x(2 - a x - a) + (k3 + k4) x gives x = (1 - a + k3 + k4)/a: the sign of "
      "(a - 1) is wrong in the paper (for k3 = k4 = 0 it must reduce to the x_st1 = "
      "-(a-1)/a stated earlier). The printed value is the stationary state only of "
      "the logistic-form reading x' = a x (1 - x) + k3 y + k4 z.";
  c.test = "PaperClaimsDelayed.StationaryStateSolvesDelayed3Eqs";
  return c;
}

PaperClaim JacobianClaim() {
  // Central finite differences of the 3-dimensional map at random states vs the printed matrix.
  Rng rng(7);
  double worst = 0.0;
  for (int s = 0; s < 20; ++s) {
    const double a = rng.Uniform(2.5, 3.9), k3 = rng.Uniform(-1, 1), k4 = rng.Uniform(-1, 1);
    const Eigen::Vector3d v(rng.Uniform(-0.6, 0.3), rng.Uniform(-0.6, 0.3), rng.Uniform(-0.6, 0.3));
    auto map = [&](const Eigen::Vector3d& u) {
      return Eigen::Vector3d(
          osc::EvalMap(osc::MapKind::kTransformed, a, u[0]) + k3 * u[1] + k4 * u[2], u[0], u[1]);
    };
    Eigen::Matrix3d fd;
    constexpr double h = 1e-6;
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e[j] = h;
      fd.col(j) = (map(v + e) - map(v - e)) / (2 * h);
    }
    const Eigen::Matrix3d printed =
        osc::DelayedJacobian(DelayedForm::kDelayed3Eqs, a, k3, k4, v[0]);
    worst = std::max(worst, (fd - printed).cwiseAbs().maxCoeff());
  }
  PaperClaim c;
  c.id = "delayed-jacobian";
  c.label = "eq:delyedJacobian";
  c.claim = "The Jacobian of eq:delayed3eqs is [[2 - 2 x a - a, k3, k4], [1, 0, 0], [0, 1, 0]]";
  c.paper_value = "printed matrix";
  c.shoal_value = fmt::format(
      "max |finite-difference Jacobian - printed| = {:.1e} over 20 random "
      "(a, k3, k4, state)",
      worst);
  c.values = {{"max_error", worst}};
  // Central differences with h = 1e-6 on a quadratic map: truncation is zero (the map is
  // quadratic), rounding ~1e-16/1e-6 = 1e-10.
  c.verdict = worst < 1e-8 ? Verdict::kHolds : Verdict::kFails;
  c.reading =
      "eq:delayed3eqs as printed (no stray alpha). Note that eq:coupledSystemDF, the "
      "equation it rewrites, is printed with an extra factor alpha (alpha x (2 - alpha x "
      "- alpha)); that form has the Jacobian entry alpha (2 - 2 alpha x - alpha) instead.";
  c.test = "PaperClaimsDelayed.JacobianEntriesMatchDerivativeOfTheMap";
  return c;
}

// First alpha on a diagram grid where the dominant orbit of x0 ~ U[0, 0.1) has period >= 2,
// and where period >= 4 appears.
struct DiagramOnsets {
  double period2 = 0.0;
  double period4 = 0.0;
};

DiagramOnsets Onsets(const PaperClaimsOptions& options, double k3, double k4) {
  osc::BifurcationSpec spec;
  spec.base.alpha = kAlpha;
  spec.base.k3 = k3;
  spec.base.k4 = k4;
  spec.parameter = osc::SweepParameter::kAlpha;
  spec.from = 2.3;
  spec.to = 3.8;
  spec.num_values = 1501;  // step 0.001
  spec.attempts = 4;
  spec.transient = options.transient;
  spec.record = 128;
  spec.seed = options.seed;
  spec.period.transient = options.transient;
  spec.period.window = 128;
  spec.period.max_period = 32;
  const osc::BifurcationResult r = osc::ComputeBifurcation(spec);
  DiagramOnsets on{-1.0, -1.0};
  for (int k = 0; k < spec.num_values; ++k) {
    int p2 = 0, p4 = 0;
    for (int a = 0; a < r.attempts; ++a) {
      const auto& o = r.orbit[r.item(k, a)];
      if (!r.outcome[r.item(k, a)].ok()) continue;
      if (o.kind == osc::OrbitKind::kPeriodic && o.period >= 2) ++p2;
      if (o.kind == osc::OrbitKind::kPeriodic && o.period >= 4) ++p4;
    }
    const double v = r.values[static_cast<size_t>(k)];
    if (on.period2 < 0 && 2 * p2 > r.attempts) on.period2 = v;
    if (on.period4 < 0 && 2 * p4 > r.attempts) on.period4 = v;
  }
  return on;
}

PaperClaim BfDelayClaim(const PaperClaimsOptions& options, bool first_figure) {
  const double k3 = first_figure ? 0.45 : -0.45;
  const double k4 = first_figure ? 0.0 : -0.45;
  const BifurcationPoint pd1_0 = DelayedFirstBifurcation(DelayedForm::kDelayed3Eqs, 0, 0, 2.0, 3.5);
  const BifurcationPoint pd2_0 =
      DelayedSecondBifurcation(DelayedForm::kDelayed3Eqs, 0, 0, 3.2, 3.8);
  const BifurcationPoint pd1 = DelayedFirstBifurcation(DelayedForm::kDelayed3Eqs, k3, k4, 2.0, 3.5);
  const BifurcationPoint pd2 =
      DelayedSecondBifurcation(DelayedForm::kDelayed3Eqs, k3, k4, pd1.parameter + 0.05, 3.8);
  const DiagramOnsets on = Onsets(options, k3, k4);
  PaperClaim c;
  c.values = {{"pd1_no_delay", pd1_0.parameter},
              {"pd2_no_delay", pd2_0.parameter},
              {"pd1", pd1.parameter},
              {"pd2", pd2.parameter},
              {"diagram_period2_onset", on.period2},
              {"diagram_period4_onset", on.period4}};
  c.shoal_value = fmt::format(
      "first period doubling alpha = {:.6f} ({}) vs {:.6f} without delay; second alpha = "
      "{:.6f} ({}) vs {:.6f}; diagram (ICs in [0, 0.1], step 0.001): period 2 from {:.3f}, "
      "period >= 4 from {:.3f} (majority of 4 attempts)",
      pd1.parameter, ToString(pd1.type), pd1_0.parameter, pd2.parameter, ToString(pd2.type),
      pd2_0.parameter, on.period2, on.period4);
  // 1e-3: one diagram grid step; the analytic points are exact to ~1e-12.
  constexpr double kShift = 1e-3;
  if (first_figure) {
    c.id = "bfdelay-k3-0.45";
    c.label = "fig:BFDelay1";
    c.claim =
        "The term 0.45 x_{n-1} - 0 x_{n-2} shifts the first period-doubling bifurcation "
        "backwards with regard to alpha";
    c.paper_value = "first PD moves to lower alpha";
    const bool ok =
        pd1.parameter < pd1_0.parameter - kShift && pd1.type == BifurcationType::kPeriodDoubling;
    c.verdict = ok ? Verdict::kHolds : Verdict::kFails;
    c.reading =
        "eq:delayed3eqs (k3 = 0.45, k4 = 0); first period doubling = loss of stability "
        "of x = 0, whose characteristic polynomial lambda^3 - (2-a) lambda^2 - k3 "
        "lambda - k4 has the root -1 at a = 3 - k3 + k4.";
    c.test = "PaperClaimsDelayed.FirstPeriodDoublingMatchesCharacteristicPolynomial";
  } else {
    c.id = "bfdelay-k3-k4-minus-0.45";
    c.label = "fig:BFDelay2";
    c.claim =
        "The term -0.45 x_{n-1} - 0.45 x_{n-2} shifts the first bifurcation forwards and "
        "the second bifurcation backwards";
    c.paper_value = "first PD to higher alpha, second to lower alpha";
    const bool first_forward = pd1.parameter > pd1_0.parameter + kShift;
    const bool second_backward = pd2.parameter < pd2_0.parameter - kShift;
    c.verdict = first_forward && second_backward ? Verdict::kHolds : Verdict::kFails;
    c.reading = fmt::format(
        "eq:delayed3eqs (k3 = k4 = -0.45). The second shift holds ({:.4f} -> {:.4f}); the "
        "first does NOT move: the root -1 of the characteristic polynomial sits at a = 3 - k3 + "
        "k4 = 3 exactly (the other roots, +-0.671i, stay inside the unit circle).",
        pd2_0.parameter, pd2.parameter);
    c.test =
        "PaperClaimsDelayed.FirstPeriodDoublingMatchesCharacteristicPolynomial, "
        "PaperClaimsDelayed.SecondPeriodDoublingSeparatesPeriodTwoFromFour";
  }
  return c;
}

// Dominant orbit per parameter value of a single delayed map at alpha = 3.1.
struct KScan {
  std::vector<double> values;
  std::vector<int> dominant_period;  // 0: no period (aperiodic), -1: diverged
};

KScan Scan(const PaperClaimsOptions& options,
           osc::SweepParameter which,
           double k3,
           double k4,
           double from,
           double to,
           int num) {
  osc::BifurcationSpec spec;
  spec.base.alpha = kAlpha;
  spec.base.k3 = k3;
  spec.base.k4 = k4;
  spec.parameter = which;
  spec.from = from;
  spec.to = to;
  spec.num_values = num;
  spec.attempts = std::min(options.attempts, 20);
  spec.transient = options.transient;
  spec.record = 128;
  spec.seed = options.seed;
  spec.period.transient = options.transient;
  spec.period.window = 128;
  spec.period.max_period = 32;
  const osc::BifurcationResult r = osc::ComputeBifurcation(spec);
  KScan s;
  s.values = r.values;
  for (int k = 0; k < num; ++k) {
    std::map<int, int> count;
    for (int a = 0; a < r.attempts; ++a) {
      const size_t i = r.item(k, a);
      const int p = !r.outcome[i].ok() ? -1 : r.orbit[i].period;
      ++count[p];
    }
    int best = -2, best_n = -1;
    for (const auto& [p, n] : count) {
      if (n > best_n) {
        best = p;
        best_n = n;
      }
    }
    s.dominant_period.push_back(best);
  }
  return s;
}

PaperClaim K3RangeClaim(const PaperClaimsOptions& options) {
  // Linear stability of x = 0 in k3 (k4 = 0): bisection from k3 = -0.5 (stable) outwards.
  auto radius = [](double k3, std::complex<double>* c) {
    const auto st = osc::DelayedStationaryStates(DelayedForm::kDelayed3Eqs, kAlpha, k3, 0.0);
    if (c != nullptr) *c = st[0].eigenvalues[0];
    return st[0].spectral_radius;
  };
  const BifurcationPoint upper = BisectBifurcation(radius, -0.5, 0.0, 1e-12);
  const BifurcationPoint lower = BisectBifurcation(radius, -0.5, -1.5, 1e-12);
  const KScan s = Scan(options, osc::SweepParameter::kK3, 0.0, 0.0, -1.0, 0.0, 101);
  double fp_lo = 1, fp_hi = -2;
  int period2_in_claimed = 0;  // grid points in (-0.1, -0.0333] with period 2
  for (size_t k = 0; k < s.values.size(); ++k) {
    if (s.dominant_period[k] == 1) {
      fp_lo = std::min(fp_lo, s.values[k]);
      fp_hi = std::max(fp_hi, s.values[k]);
    }
    if (s.values[k] > upper.parameter && s.values[k] <= -0.0333 && s.dominant_period[k] == 2) {
      ++period2_in_claimed;
    }
  }
  PaperClaim c;
  c.id = "k3-non-periodic-range";
  c.label = "fig:BFDelayK21";
  c.claim = "Values of k3 in [-1 ... -0.0333] at alpha = 3.1 lead to non-periodic behaviour";
  c.paper_value = "[-1, -0.0333]";
  c.shoal_value = fmt::format(
      "x = 0 is stable for k3 in ({:.6f}, {:.6f}) ({} at the upper end, {} at the lower); "
      "diagram (k4 = 0, step 0.01): stationary for k3 in [{:.2f}, {:.2f}], period 2 at {} grid "
      "points of (-0.1, -0.0333]",
      lower.parameter, upper.parameter, ToString(upper.type), ToString(lower.type), fp_lo, fp_hi,
      period2_in_claimed);
  c.values = {{"k3_lower", lower.parameter},
              {"k3_upper", upper.parameter},
              {"diagram_stationary_lo", fp_lo},
              {"diagram_stationary_hi", fp_hi},
              {"period2_points_in_claimed_range", period2_in_claimed}};
  c.verdict = std::abs(upper.parameter - (-0.0333)) < 0.005 ? Verdict::kHolds : Verdict::kFails;
  c.reading =
      "eq:delayed3eqs with k4 = 0 (the caption's 'k3 = 0' must mean k4 = 0); "
      "'non-periodic' in the paper's sense = convergence to the non-periodic stationary "
      "state x = 0 (the signal is compensated to zero, cf. fig:delayZ1). The range is "
      "(-1, 3 - alpha) = (-1, -0.1): for k3 in (-0.1, -0.0333] the motion is period 2.";
  c.test = "PaperClaimsDelayed.K3StabilityRangeMatchesJuryConditions";
  return c;
}

PaperClaim K4RangeClaim(const PaperClaimsOptions& options) {
  std::string text;
  std::map<std::string, double> values;
  int period4_total = 0;
  // Readings of "k2 = 0.138": the caption's k2 = 0 (k3 = 0) and k3 = 0.138.
  for (double k3 : {0.0, 0.138}) {
    const KScan s = Scan(options, osc::SweepParameter::kK4, k3, 0.0, 0.0, 0.3, 31);
    std::map<int, int> seen;
    for (int p : s.dominant_period) ++seen[p];
    period4_total += seen.count(4) ? seen[4] : 0;
    text += fmt::format("k3 = {}: dominant periods on k4 in [0, 0.3] (31 points):", k3);
    for (const auto& [p, n] : seen) text += fmt::format(" period {} x {}", p, n);
    text += "; ";
    values[fmt::format("k3_{}_period4_points", k3)] = seen.count(4) ? seen[4] : 0;
    values[fmt::format("k3_{}_period1_points", k3)] = seen.count(1) ? seen[1] : 0;
    // Where period 4 does occur: the largest k4 <= 0 with period 4 (scan [-0.4, 0]).
    const KScan neg = Scan(options, osc::SweepParameter::kK4, k3, 0.0, -0.4, 0.0, 41);
    double top = -1.0;
    for (size_t k = 0; k < neg.values.size(); ++k) {
      if (neg.dominant_period[k] == 4) top = std::max(top, neg.values[k]);
    }
    values[fmt::format("k3_{}_largest_period4_k4", k3)] = top;
    text += fmt::format("largest k4 <= 0 with period 4 (grid 0.01 on [-0.4, 0]): {:.2f}; ", top);
  }
  PaperClaim c;
  c.id = "k4-period-four-range";
  c.label = "fig:BFDelayK31";
  c.claim =
      "Values of k4 in [0 ... 0.3] at k2 = 0.138 and alpha = 3.1 lead to period-four "
      "behaviour (sensitive to initial conditions)";
  c.paper_value = "period 4 for k4 in [0, 0.3]";
  c.shoal_value = text;
  c.values = values;
  c.verdict = period4_total > 0 ? Verdict::kHoldsUnderReading : Verdict::kFails;
  c.reading =
      "eq:delayed3eqs at alpha = 3.1, ICs in [0, 0.1], 20 attempts per point, read with "
      "k3 = 0 (caption) or k3 = 0.138 (the text's 'k2 = 0.138'). For k4 >= 0 there is "
      "no period 4 under either reading: x = 0 has the root -1 at k4 = alpha - 3 + k3 and "
      "is stable beyond it (for k3 = 0: k4 in (0.1, 0.591)). Period 4 appears for "
      "NEGATIVE k4 only, so the sign of the range looks wrong.";
  c.test = "PaperClaimsDelayed.K4FixedPointStableRangeMatchesJuryConditions";
  return c;
}

PaperClaim EigDelClaim() {
  std::map<std::string, double> values;
  bool ok = true;
  const double base = DelayedFirstBifurcation(DelayedForm::kDelayed3Eqs, 0, 0, 2.0, 3.5).parameter;
  std::string text;
  for (auto [k3, k4] : {std::pair{0.2, 0.0}, {-0.2, 0.0}, {0.0, 0.05}, {0.0, -0.2}}) {
    const double a = DelayedFirstBifurcation(DelayedForm::kDelayed3Eqs, k3, k4, 2.0, 3.5).parameter;
    values[fmt::format("pd1_k3_{}_k4_{}", k3, k4)] = a;
    text += fmt::format("(k3, k4) = ({}, {}): {:.6f}; ", k3, k4, a);
  }
  ok = values["pd1_k3_0.2_k4_0"] < base && values["pd1_k3_-0.2_k4_0"] > base &&
       values["pd1_k3_0_k4_0.05"] > base && values["pd1_k3_0_k4_-0.2"] < base;
  PaperClaim c;
  c.id = "eigdel-shift-directions";
  c.label = "fig:EigDel";
  c.claim =
      "Both k3 x_{n-1} and k4 x_{n-2} influence the eigenvalues and can shift the first "
      "period-doubling bifurcation forwards and backwards";
  c.paper_value = "both directions";
  c.shoal_value = "first period doubling at alpha = " + text;
  c.values = values;
  c.verdict = ok ? Verdict::kHolds : Verdict::kFails;
  c.reading =
      "eq:delayed3eqs; loss of stability of x = 0. Closed form a* = 3 - k3 + k4 as long "
      "as the root -1 is the first to leave the unit circle: k3 > 0 or k4 < 0 move it "
      "back, k3 < 0 or k4 > 0 forward.";
  c.test = "PaperClaimsDelayed.FirstPeriodDoublingMatchesCharacteristicPolynomial";
  return c;
}

}  // namespace

std::vector<PaperClaim> DelayedClaims(const PaperClaimsOptions& options) {
  return {StationaryFormulaClaim(),
          JacobianClaim(),
          BfDelayClaim(options, true),
          BfDelayClaim(options, false),
          K3RangeClaim(options),
          K4RangeClaim(options),
          EigDelClaim()};
}

}  // namespace shoal::tools
