// Claims about networks of m > 2 devices (Sec. II-B end, Sec. II-C end): fig:Coll1, fig:Coll2
// and fig:CollMirror, all with g^j = e - Random() (eq:couplingTermRandom), alpha = 3.1 and
// initial conditions random in [0, 0.1].
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "common/error.h"
#include "common/random.h"
#include "oscillators/bifurcation.h"
#include "oscillators/network.h"
#include "oscillators/period.h"
#include "oscillators/ratio.h"
#include "oscillators/sync.h"
#include "tools/paper_claim_sections.h"

namespace shoal::tools {
namespace {

constexpr double kAlpha = 3.1;
constexpr double kE = -0.01;  // fig:Coll1, fig:CollMirror
constexpr int kRecord = 64;   // kept steps per attempt for the period-2 ratio

osc::NetworkSpec CollSpec(int m, double e) {
  osc::NetworkSpec spec;
  spec.num_devices = m;
  spec.alpha = kAlpha;
  spec.coupling = osc::CouplingKind::kPerDipole;
  spec.random_gains = true;
  spec.gain_e = e;
  spec.gain_spread = 3e-3;   // Random() in [0, 3e-3) (eq:couplingTermRandom)
  spec.include_self = true;  // eq:coupl121 sums over all j (k1 not calibrated, as stated)
  return spec;
}

// Mean period-2 ratio per parameter value, and how many attempts were not period 2.
struct RatioCurve {
  std::vector<double> values;
  std::vector<double> mean_ratio;  // over period-2 attempts (0 when none)
  std::vector<int> not_period_two;
};

RatioCurve Curve(osc::BifurcationSpec spec) {
  const osc::BifurcationResult r = osc::ComputeBifurcation(spec);
  RatioCurve c;
  c.values = r.values;
  osc::PeriodOptions po = spec.period;
  for (int k = 0; k < static_cast<int>(r.values.size()); ++k) {
    double sum = 0.0;
    int count = 0, bad = 0;
    for (int a = 0; a < r.attempts; ++a) {
      const size_t item = r.item(k, a);
      std::optional<double> ratio;
      if (r.outcome[item].ok()) {
        ratio = osc::PeriodTwoRatio(
            std::span<const double>(r.samples.data() + item * r.record, r.record), po);
      }
      if (ratio) {
        sum += *ratio;
        ++count;
      } else {
        ++bad;
      }
    }
    c.mean_ratio.push_back(count > 0 ? sum / count : 0.0);
    c.not_period_two.push_back(bad);
  }
  return c;
}

osc::BifurcationSpec CollSweep(const PaperClaimsOptions& options, int m, double e) {
  osc::BifurcationSpec spec;
  spec.base = CollSpec(m, e);
  spec.attempts = options.attempts;
  spec.transient = options.coll_steps - kRecord;
  spec.record = kRecord;
  spec.x0_lo = 0.0;
  spec.x0_hi = 0.1;
  spec.seed = options.seed;
  spec.device = 0;
  spec.period.transient = spec.transient;
  spec.period.window = kRecord;
  spec.period.max_period = 16;
  return spec;
}

// Largest index range [0, last] where every attempt was period 2 and the curve is strictly
// monotone in the given direction.
int MonotonePrefix(const RatioCurve& c, bool increasing) {
  int last = -1;
  for (size_t k = 0; k < c.values.size(); ++k) {
    if (c.not_period_two[k] != 0) break;
    if (k > 0 && (increasing ? !(c.mean_ratio[k] > c.mean_ratio[k - 1])
                             : !(c.mean_ratio[k] < c.mean_ratio[k - 1]))) {
      break;
    }
    last = static_cast<int>(k);
  }
  return last;
}

PaperClaim Coll1Claim(const PaperClaimsOptions& options) {
  osc::BifurcationSpec spec = CollSweep(options, 2, kE);
  spec.parameter = osc::SweepParameter::kM;
  spec.from = 2;
  spec.to = 30;
  spec.num_values = 29;
  const RatioCurve c = Curve(spec);
  const int last = MonotonePrefix(c, true);
  int first_bad = -1;
  for (size_t k = 0; k < c.values.size(); ++k) {
    if (c.not_period_two[k] != 0) {
      first_bad = static_cast<int>(c.values[k]);
      break;
    }
  }
  PaperClaim row;
  row.id = "coll1-ratio-vs-m";
  row.label = "fig:Coll1";
  row.claim =
      "x_{n-1}/x_n shows a clear dependence on m (m = 2..30, e = -0.01, 100 attempts, "
      "alpha = 3.1, ICs in [0, 0.1]), even with different distances between robots";
  row.paper_value = "clear dependence on m";
  row.shoal_value = fmt::format(
      "mean ratio {:.4f} (m=2), {:.4f} (m=5), {:.4f} (m=10), {:.4f} (m=15), {:.4f} (m=20); "
      "strictly increasing up to m = {}; first m with non-period-2 attempts: {}",
      c.mean_ratio[0], c.mean_ratio[3], c.mean_ratio[8], c.mean_ratio[13], c.mean_ratio[18],
      last >= 0 ? static_cast<int>(c.values[static_cast<size_t>(last)]) : 0, first_bad);
  for (size_t k = 0; k < c.values.size(); ++k) {
    row.values[fmt::format("mean_ratio_m{}", static_cast<int>(c.values[k]))] = c.mean_ratio[k];
    row.values[fmt::format("not_period2_m{}", static_cast<int>(c.values[k]))] = c.not_period_two[k];
  }
  row.values["monotone_up_to_m"] = last >= 0 ? c.values[static_cast<size_t>(last)] : 0.0;
  row.values["first_m_not_period2"] = first_bad;
  row.verdict = last >= 10 ? Verdict::kHoldsUnderReading : Verdict::kFails;
  row.reading =
      "Ratio R = x_{n-1}/x_n at the step where x_n is the low value of the period-2 "
      "motion (= x_high/x_low; the paper does not say which phase), device 1, after "
      "all but the last 64 steps, averaged over attempts. The sum in eq:coupl121 "
      "includes j = i. All devices synchronise, so R is that of x' = f(x) + G x with "
      "G = sum g^j ~ m (e - 1.5e-3): a smooth function of m. Beyond G* = "
      "((2-a)^2 + 2a - 9)/(2a) = -0.2565 (m ~ 22) the synchronous 2-cycle is "
      "transversally unstable and attempts leave period 2.";
  row.test = "PaperClaimsCollective.Coll1RatioMatchesSynchronousClosedForm";
  return row;
}

PaperClaim Coll2Claim(const PaperClaimsOptions& options) {
  PaperClaim row;
  row.id = "coll2-ratio-vs-e";
  row.label = "fig:Coll2";
  row.claim =
      "x_{n-1}/x_n depends on e of eq:couplingTermRandom at fixed m = 5, 10, 15, so the "
      "local ratio estimates the global spatial configuration";
  row.paper_value = "ratio determined by e";
  std::string text;
  bool all_ok = true;
  for (int m : {5, 10, 15}) {
    osc::BifurcationSpec spec = CollSweep(options, m, kE);
    spec.parameter = osc::SweepParameter::kE;
    spec.from = -0.030;
    spec.to = 0.010;
    spec.num_values = 41;
    const RatioCurve c = Curve(spec);
    // From the first e where every attempt is period 2, the range over which the mean ratio
    // keeps decreasing strictly with e (the synchronised branch).
    int lo = -1;
    for (size_t k = 0; k < c.values.size() && lo < 0; ++k) {
      if (c.not_period_two[k] == 0) lo = static_cast<int>(k);
    }
    int hi = lo;
    while (lo >= 0 && hi + 1 < static_cast<int>(c.values.size()) &&
           c.not_period_two[static_cast<size_t>(hi + 1)] == 0 &&
           c.mean_ratio[static_cast<size_t>(hi + 1)] < c.mean_ratio[static_cast<size_t>(hi)]) {
      ++hi;
    }
    // At least 10 grid points (0.01 in e) of strictly monotone dependence.
    const bool monotone = lo >= 0 && hi - lo >= 10;
    all_ok = all_ok && monotone;
    if (lo >= 0) {
      text += fmt::format(
          "m={}: ratio strictly decreasing from {:.4f} to {:.4f} for e in [{:.3f}, {:.3f}]{}; ", m,
          c.mean_ratio[static_cast<size_t>(lo)], c.mean_ratio[static_cast<size_t>(hi)],
          c.values[static_cast<size_t>(lo)], c.values[static_cast<size_t>(hi)],
          hi + 1 < static_cast<int>(c.values.size()) ? ", not beyond" : "");
      row.values[fmt::format("m{}_e_lo", m)] = c.values[static_cast<size_t>(lo)];
      row.values[fmt::format("m{}_e_hi", m)] = c.values[static_cast<size_t>(hi)];
      row.values[fmt::format("m{}_ratio_at_e_lo", m)] = c.mean_ratio[static_cast<size_t>(lo)];
      row.values[fmt::format("m{}_ratio_at_e_hi", m)] = c.mean_ratio[static_cast<size_t>(hi)];
    } else {
      text += fmt::format("m={}: no e with period 2 in every attempt; ", m);
    }
    // e = -0.01 is the common point of fig:Coll1 and fig:Coll2.
    row.values[fmt::format("m{}_ratio_at_e_-0.01", m)] = c.mean_ratio[20];
  }
  row.shoal_value = text;
  row.verdict = all_ok ? Verdict::kHoldsUnderReading : Verdict::kFails;
  row.reading =
      "The paper gives no e range: e in [-0.03, 0.01] in steps of 0.001, 100 attempts "
      "each, same ratio definition as fig:Coll1. The mean ratio is a strictly "
      "monotone function of e only on the synchronised branch: below it (G = sum g^j < "
      "-0.2565) the synchronous 2-cycle is transversally unstable, and for e > ~0.003 "
      "(m = 5) other period-2 cluster states are reached from some ICs, so the ratio "
      "is no longer a function of e alone.";
  row.test = "PaperClaimsCollective.Coll2RatioAtFixedMMatchesSynchronousClosedForm";
  return row;
}

// One fig:CollMirror attempt's statistics.
struct MirrorRun {
  int period = 0;            // common period of all devices over the final window (0: none)
  int64_t sync_coarse = -1;  // AnalyzeSync step with tolerance 1e-2 (-1: never)
  int64_t sync_fine = -1;    // with tolerance 1e-6
};

std::vector<MirrorRun> MirrorRuns(const PaperClaimsOptions& options, bool mirror) {
  constexpr int kM = 10;
  constexpr int64_t kSteps = 3000;
  std::vector<MirrorRun> runs(static_cast<size_t>(options.attempts));
#pragma omp parallel for schedule(dynamic)
  for (int a = 0; a < options.attempts; ++a) {
    osc::NetworkSpec spec = CollSpec(kM, kE);
    spec.gain_seed = StreamSeed(options.seed, {0xC011u, static_cast<uint64_t>(a), 0});
    if (mirror) {
      spec.mirror.enabled = true;
      spec.mirror.delay = 2;   // x_{n-2}
      spec.mirror.gain = 2.0;  // 2 sum gt^j x^j_{n-2}, gt^j = g^j
    }
    const osc::NetworkModel model(spec);
    Rng rng(StreamSeed(options.seed, {0xC011u, static_cast<uint64_t>(a), 1}));
    Eigen::VectorXd x0(kM);
    for (int i = 0; i < kM; ++i) x0[i] = rng.Uniform(0.0, 0.1);
    const osc::Trajectory t = osc::Simulate(model, osc::MakeInitialState(model, x0), kSteps);
    MirrorRun run;
    if (t.outcome.ok()) {
      osc::PeriodOptions po;
      po.window = 256;
      po.max_period = 64;
      run.period = osc::DetectPeriod(Eigen::MatrixXd(t.x.bottomRows(256)), po);
      osc::SyncOptions coarse;
      coarse.tolerance = 1e-2;
      osc::SyncOptions fine;
      fine.tolerance = 1e-6;
      const auto sc = osc::AnalyzeSync(t.x, coarse);
      const auto sf = osc::AnalyzeSync(t.x, fine);
      run.sync_coarse = sc.synchronised ? sc.sync_step : -1;
      run.sync_fine = sf.synchronised ? sf.sync_step : -1;
    }
    runs[static_cast<size_t>(a)] = run;
  }
  return runs;
}

struct MirrorSummary {
  int period2 = 0, period4 = 0, period8 = 0, other = 0;
  int synced = 0;
  double median_coarse = -1, max_coarse = -1, median_fine = -1, max_fine = -1;
};

MirrorSummary Summarise(const std::vector<MirrorRun>& runs) {
  MirrorSummary s;
  std::vector<double> coarse, fine;
  for (const auto& r : runs) {
    if (r.period == 2) {
      ++s.period2;
    } else if (r.period == 4) {
      ++s.period4;
    } else if (r.period == 8) {
      ++s.period8;
    } else {
      ++s.other;
    }
    if (r.sync_coarse >= 0) coarse.push_back(static_cast<double>(r.sync_coarse));
    if (r.sync_fine >= 0) fine.push_back(static_cast<double>(r.sync_fine));
  }
  s.synced = static_cast<int>(coarse.size());
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  };
  if (!coarse.empty()) {
    s.median_coarse = median(coarse);
    s.max_coarse = *std::max_element(coarse.begin(), coarse.end());
  }
  if (!fine.empty()) {
    s.median_fine = median(fine);
    s.max_fine = *std::max_element(fine.begin(), fine.end());
  }
  return s;
}

std::vector<PaperClaim> MirrorClaims(const PaperClaimsOptions& options) {
  const MirrorSummary off = Summarise(MirrorRuns(options, false));
  const MirrorSummary on = Summarise(MirrorRuns(options, true));
  const int n = options.attempts;

  PaperClaim a;
  a.id = "collmirror-without-mirror";
  a.label = "fig:CollMirror1";
  a.claim =
      "m = 10, e = -0.01: period-two motion without electrical mirror, global "
      "synchronisation within the first ten steps";
  a.paper_value = "period 2, sync <= ~10 steps";
  a.shoal_value = fmt::format(
      "period 2 in {}/{} attempts; synchronised in {}/{}; sync step median {:.0f} (max {:.0f}) "
      "at tolerance 1e-2, median {:.0f} (max {:.0f}) at 1e-6",
      off.period2, n, off.synced, n, off.median_coarse, off.max_coarse, off.median_fine,
      off.max_fine);
  a.values = {{"period2_attempts", off.period2},           {"synced_attempts", off.synced},
              {"sync_median_tol_1e-2", off.median_coarse}, {"sync_max_tol_1e-2", off.max_coarse},
              {"sync_median_tol_1e-6", off.median_fine},   {"sync_max_tol_1e-6", off.max_fine}};
  const bool a_ok = off.period2 == n && off.synced == n && off.median_coarse <= 12;
  a.verdict = a_ok ? Verdict::kHoldsUnderReading : Verdict::kFails;
  a.reading =
      "Synchronised = max_ij |x^i_n - x^j_n| <= tol from step n on (osc::AnalyzeSync), "
      "3000 steps per attempt. 'Within ten steps' holds for the median at tol = 1e-2 "
      "(about 5% of the 2-cycle amplitude); at tol = 1e-6 it takes about twice as long. "
      "The paper states no tolerance.";
  a.test = "PaperClaimsCollective.SyncStepsWithoutMirrorMatchIndependentSimulation";

  PaperClaim b;
  b.id = "collmirror-mirror-period-four";
  b.label = "fig:CollMirror2, eq:coupl12";
  b.claim =
      "With the electrical mirror 2 sum g~^j x^j_{n-2} (m = 10, e = -0.01) the system shows "
      "period-four motion";
  b.paper_value = "period 4";
  b.shoal_value = fmt::format(
      "period 4 in {}/{} attempts, period 8 in {}, period 2 in {}, "
      "other (no period <= 64) in {}",
      on.period4, n, on.period8, on.period2, on.other);
  b.values = {{"period4_attempts", on.period4},
              {"period8_attempts", on.period8},
              {"period2_attempts", on.period2},
              {"other_attempts", on.other}};
  b.verdict = 2 * on.period4 > n ? Verdict::kHoldsUnderReading : Verdict::kFails;
  b.reading =
      "eq:coupl12 with gamma = 2, g~^j = g^j, mirror gain 2, mirror on from step 0; "
      "common period of all devices over the last 256 of 3000 steps. Period 4 is the "
      "majority outcome, not the only one.";
  b.test =
      "PaperClaimsCollective.MirrorPeriodFourFractionMatchesIndependentSimulation, "
      "PaperClaimsCollective.MirrorSyncManifoldCycleHasPeriodFour";

  PaperClaim c;
  c.id = "collmirror-mirror-sync";
  c.label = "fig:CollMirror2";
  c.claim =
      "With the electrical mirror a global synchronisation is observed within the first "
      "80 steps";
  c.paper_value = "sync <= ~80 steps";
  c.shoal_value = fmt::format(
      "synchronised (tol 1e-2) in {}/{} attempts within 3000 steps{}", on.synced, n,
      on.synced > 0 ? fmt::format(", median step {:.0f}", on.median_coarse) : std::string());
  c.values = {{"synced_attempts", on.synced}, {"sync_median_tol_1e-2", on.median_coarse}};
  c.verdict = on.synced == n && on.median_coarse <= 100 ? Verdict::kHolds : Verdict::kFails;
  c.reading =
      "Same model and tolerance as the row without mirror. The mirror term is common to "
      "all devices, so differences between devices evolve with prod_k f'(x_k) over the "
      "cycle; on the synchronous period-4 cycle this transverse multiplier is close to "
      "-1 (between about -0.7 and -1.3 depending on the drawn gains), so synchrony is "
      "marginal: most attempts end in two clusters on the same period-4 cycle, shifted "
      "by two steps, and the attempts that do synchronise take longer than 80 steps.";
  c.test = "PaperClaimsCollective.MirrorSyncFractionMatchesIndependentSimulation";
  return {a, b, c};
}

}  // namespace

std::vector<PaperClaim> CollectiveClaims(const PaperClaimsOptions& options) {
  std::vector<PaperClaim> rows{Coll1Claim(options), Coll2Claim(options)};
  for (auto& r : MirrorClaims(options)) rows.push_back(std::move(r));
  return rows;
}

}  // namespace shoal::tools
