// The accuracy study of the perception estimators (oscillators/perception/), behind every
// table of docs/perception.md:
//
//   build/tests/oscillators/perception_study            # all sections, Markdown on stdout
//   build/tests/oscillators/perception_study ratio      # one section (ratio, coupling_m,
//       strength, noise, conditions, detection, beats, current, target, cost)
//   build/tests/oscillators/perception_study --quick    # reduced seeds (the ctest smoke run)
//
// Truth comes from the forward models, never from the estimators: the oscillators' network
// (fig:Coll), the testbed (tests/oscillators/perception/testbed.h: known gain matrix, the
// engine's receiver chain, self-calibration and noise) and the current-mode bed (field
// solves of a 2D tank, current_bed.h).

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <string>
#include <vector>

#include "common/random.h"
#include "oscillators/network.h"
#include "oscillators/perception/beat_analyzer.h"
#include "oscillators/perception/change_detector.h"
#include "oscillators/perception/coupling_estimator.h"
#include "oscillators/perception/impedance_monitor.h"
#include "oscillators/perception/neighbour_count.h"
#include "oscillators/perception/ratio_estimator.h"
#include "tests/oscillators/perception/current_bed.h"
#include "tests/oscillators/perception/scenario.h"

namespace shoal::testbed {
namespace {

using namespace shoal::osc::perception;

bool g_quick = false;
int Seeds(int full) { return g_quick ? std::max(1, full / 5) : full; }

double Mean(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}
double Sd(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = Mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}
double Max(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}

// ---------------------------------------------------------------------------------------
// The paper's ratio estimator on fig:Coll networks (eq:coupl121, g^j = e - U[0, 3e-3)).

void SectionRatio() {
  std::printf("### Ratio estimator on the fig:Coll networks\n\n");
  std::printf(
      "`perception_study ratio`: eq:coupl121 with g^j = -0.01 - U[0, 3e-3) (j = i included, "
      "alpha = 3.1, x0 in [0, 0.1]), %d networks per m, 3000 steps; the device's tracker "
      "(horizon 64) on x^1 only. m_hat = G_hat / (e - 1.5e-3).\n\n",
      Seeds(20));
  std::printf(
      "| m | G (mean) | mean abs(G_hat - G)/abs(G) | valid | m_hat exact | mean abs(m_hat - m) "
      "|\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (int m : {2, 5, 10, 15, 20, 22, 25, 30}) {
    std::vector<double> err, g_truth, m_err;
    int valid = 0, exact = 0;
    const int nets = Seeds(20);
    for (int a = 0; a < nets; ++a) {
      osc::NetworkSpec spec;
      spec.num_devices = m;
      spec.alpha = 3.1;
      spec.coupling = osc::CouplingKind::kPerDipole;
      spec.random_gains = true;
      spec.gain_seed = static_cast<uint64_t>(1000 * m + a);
      const osc::NetworkModel model(spec);
      const double truth = std::accumulate(model.gains().begin(), model.gains().end(), 0.0);
      Eigen::VectorXd x0(m);
      Rng rng(StreamSeed(5, {uint64_t(m), uint64_t(a)}));
      for (int i = 0; i < m; ++i) x0[i] = rng.Uniform(0.0, 0.1);
      osc::NetworkState st = osc::MakeInitialState(model, x0);
      osc::NetworkWorkspace ws(model);
      RatioEstimatorSpec es;
      es.form = SyncCouplingForm::kState;
      RatioEstimatorState est;
      bool ok = true;
      for (int n = 0; n < 3000 && ok; ++n) {
        ok = osc::Step(model, st, ws);
        StepRatioEstimator(es, est, st.x[0]);
      }
      const RatioEstimate e = ReadRatioEstimator(es, est);
      g_truth.push_back(truth);
      if (ok && e.valid) {
        ++valid;
        err.push_back(std::abs(e.coupling_sum - truth) / std::abs(truth));
        const NeighbourEstimate nb = NeighboursFromCouplingSum(e.coupling_sum, 0.0, -0.0115, 0.0);
        exact += nb.count == m ? 1 : 0;
        m_err.push_back(std::abs(nb.value - m));
      }
    }
    std::printf("| %d | %.4f | %s | %d/%d | %d/%d | %s |\n", m, Mean(g_truth),
                err.empty() ? "-" : fmt::format("{:.1e}", Mean(err)).c_str(), valid, nets, exact,
                nets, m_err.empty() ? "-" : fmt::format("{:.2f}", Mean(m_err)).c_str());
  }
  std::printf("\n");
}

// ---------------------------------------------------------------------------------------
// Coupling-sum estimator in the testbed.

struct Summary {
  std::vector<double> mean_err;    // per device x seed: mean rel. error over the 2nd half
  std::vector<double> ratio_err;   // same for the ratio estimator
  std::vector<double> crb;         // reported std error / |G| at the end (fit and calibration)
  std::vector<double> crb_fit;     // the fit's part
  std::vector<double> final_rel;   // (G_hat - G)/|G| at the end
  std::vector<double> m_abs;       // |m_hat - m| (uniform gains)
  std::vector<double> scaled_err;  // mean abs error / sum_j abs(g_ij)
  int m_exact = 0, m_total = 0;
  int invalid = 0;
};

Summary RunSeeds(GroupScenario s, int seeds) {
  Summary out;
  for (int k = 1; k <= seeds; ++k) {
    s.seed = static_cast<uint64_t>(k);
    const GroupOutcome o = RunGroup(s);
    for (const DeviceOutcome& d : o.devices) {
      out.mean_err.push_back(d.mean_rel_error);
      out.ratio_err.push_back(d.mean_rel_error_ratio);
      out.crb.push_back(d.final_std_error / std::abs(d.truth));
      out.crb_fit.push_back(d.final_fit_std_error / std::abs(d.truth));
      out.final_rel.push_back((d.final_estimate - d.truth) / std::abs(d.truth));
      out.invalid += d.valid_at_end ? 0 : 1;
      out.scaled_err.push_back(d.mean_abs_error / d.abs_scale);
      if (s.uniform_gain != 0.0) {
        const NeighbourEstimate nb =
            NeighboursFromCouplingSum(d.final_estimate, d.final_std_error, s.uniform_gain, 0.0);
        out.m_abs.push_back(std::abs(nb.value - (s.m - 1)));
        out.m_exact += nb.count == s.m - 1 ? 1 : 0;
        ++out.m_total;
      }
    }
  }
  return out;
}

void SectionCouplingM() {
  const int seeds = Seeds(5);
  std::printf("### Coupling sum and neighbours against m\n\n");
  std::printf(
      "`perception_study coupling_m`: static groups, engine default chain (16 Hz high-pass, "
      "gain 10, offset -7 mV, 5 mV noise, 12-bit ADC), 2 ms ticks with aligned clocks, "
      "k2 = 0.2, alpha = 3.1, own path g_ii = 1.16, 2 s runs, error = mean over the second "
      "second of abs(G_hat - G)/abs(G) per device; %d seeds. Uniform: every g_ij = 0.01, so "
      "G = (m - 1) 0.01 and neighbours = G_hat / 0.01. Grid: devices on a grid of "
      "ceil(sqrt m) columns, 0.15 m apart, g_ij = 0.05 (0.15/r)^2 cos 2theta (unequal row "
      "sums, mixed signs; rows 0.12 m apart; its error is over sum_j abs(g_ij), since some G_i "
      "nearly cancel). CRB: the reported standard error over abs(G) (the fit's Cramer-Rao bound "
      "and the calibration's error of g_ii); sd: the spread of the final estimates over "
      "devices and seeds.\n\n",
      seeds);
  std::printf(
      "| m | uniform: mean err | max err | CRB | sd | neighbours exact | ratio est. mean err "
      "| grid: mean err / sum abs g | max | min abs(G)/sum abs g |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (int m : {2, 3, 4, 6, 8, 10, 14, 20}) {
    GroupScenario u;
    u.m = m;
    u.k2 = 0.2;
    u.uniform_gain = 0.01;
    const Summary su = RunSeeds(u, seeds);
    GroupScenario g;
    g.m = m;
    g.k2 = 0.2;
    g.columns = 0;
    const Summary sg = RunSeeds(g, seeds);
    double min_ratio = 1e9;
    {
      const Eigen::MatrixXd gg = ScenarioGains(g);
      for (int i = 0; i < m; ++i) {
        double sum = 0, abs_sum = 0;
        for (int j = 0; j < m; ++j) {
          if (j == i) continue;
          sum += gg(i, j);
          abs_sum += std::abs(gg(i, j));
        }
        min_ratio = std::min(min_ratio, std::abs(sum) / abs_sum);
      }
    }
    std::printf("| %d | %.4f | %.4f | %.1e | %.1e | %d/%d | %.3f | %.4f | %.4f | %.2f |\n", m,
                Mean(su.mean_err), Max(su.mean_err), Mean(su.crb), Sd(su.final_rel), su.m_exact,
                su.m_total, Mean(su.ratio_err), Mean(sg.scaled_err), Max(sg.scaled_err), min_ratio);
  }
  std::printf("\n");
}

void SectionStrength() {
  const int seeds = Seeds(5);
  std::printf("### Coupling strength, up to the loss of period two\n\n");
  std::printf(
      "`perception_study strength`: 6 devices, uniform gains g chosen so that c = k2 G "
      "(k2 = 0.5, G = 5 g) spans the synchronised period-two range (-0.0909, 0.3173) "
      "of the emission form at alpha = 3.1 and beyond; chain and noise as above; %d seeds. "
      "`valid`: device-ticks of the second half with a valid estimate.\n\n",
      seeds);
  std::printf(
      "| c = k2 G | G | mean err | max err | CRB | invalid at end | ratio est. mean err |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (double c : {-0.12, -0.08, -0.05, -0.02, 0.02, 0.05, 0.1, 0.2, 0.3, 0.35, 0.45}) {
    GroupScenario s;
    s.k2 = 0.5;
    s.uniform_gain = c / s.k2 / 5.0;
    const Summary r = RunSeeds(s, seeds);
    std::printf("| %.2f | %.3f | %.4f | %.4f | %.1e | %d/%d | %.3f |\n", c, c / s.k2,
                Mean(r.mean_err), Max(r.mean_err), Mean(r.crb), r.invalid, 6 * seeds,
                Mean(r.ratio_err));
  }
  std::printf("\n");
}

void SectionNoise() {
  const int seeds = Seeds(10);
  std::printf("### Receiver noise\n\n");
  std::printf(
      "`perception_study noise`: 6 devices, uniform g_ij = 0.01 (G = 0.05), k2 = 0.2, "
      "%d seeds. The scatter of the final estimates (sd of the relative error over devices and "
      "seeds) against the bounds the estimator reports: the fit's Cramer-Rao bound, and with "
      "it the calibration's (g_ii from 48 calibration samples); the mean final error is the "
      "bias. ADC rounding alone (lsb 4.9 mV) acts as 1.4 mV rms.\n\n",
      seeds);
  std::printf(
      "| noise rms [mV] | mean err | max err | bound: fit | bound: fit + calibration | sd of final "
      "error "
      "| mean final error (bias) | no ADC rounding: bound | sd | bias |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (double mv : {0.0, 1.0, 5.0, 20.0, 50.0, 100.0}) {
    GroupScenario s;
    s.k2 = 0.2;
    s.uniform_gain = 0.01;
    s.noise = mv * 1e-3;
    const Summary r = RunSeeds(s, seeds);
    s.ideal_adc = true;
    const Summary q = RunSeeds(s, seeds);
    std::printf("| %.0f | %.4f | %.4f | %.1e | %.1e | %.1e | %+.4f | %.1e | %.1e | %+.4f |\n", mv,
                Mean(r.mean_err), Max(r.mean_err), Mean(r.crb_fit), Mean(r.crb), Sd(r.final_rel),
                Mean(r.final_rel), Mean(q.crb), Sd(q.final_rel), Mean(q.final_rel));
  }
  std::printf(
      "\nThe paper's ratio estimator against the same noise, with an ideal chain (no "
      "high-pass, symmetric gain, no offset, no ADC rounding; noise kept) where its model "
      "holds, next to the coupling-sum estimator on the same runs (mean relative error over "
      "the second half, and the sd of the final estimates):\n\n");
  std::printf(
      "| noise rms [mV] | ratio: mean err | coupling sum: mean err | coupling sum: sd final |\n");
  std::printf("|---|---|---|---|\n");
  for (double mv : {0.0, 1.0, 5.0, 20.0, 50.0}) {
    GroupScenario s;
    s.k2 = 0.2;
    s.uniform_gain = 0.01;
    s.ideal_chain = true;
    s.ideal_chain_noise = true;
    s.noise = mv * 1e-3;
    const Summary r = RunSeeds(s, seeds);
    std::printf("| %.0f | %.4f | %.4f | %.1e |\n", mv, Mean(r.ratio_err), Mean(r.mean_err),
                Sd(r.final_rel));
  }
  std::printf("\n");
}

void SectionConditions() {
  const int seeds = Seeds(5);
  std::printf("### Where the coupling estimate holds: k2, clock phases, partner timing model\n\n");
  std::printf(
      "`perception_study conditions`: 6 devices on the 3 x 2 grid, default chain, %d seeds; "
      "`phases`: start phases uniform in [0, spread) periods (0: aligned clocks); x0 = 0.1 "
      "for all. Max over devices and seeds of the mean absolute error (second half) over "
      "sum_j abs(g_ij) (some G_i of this grid nearly cancel: relative errors would say "
      "nothing); the ratio estimator's mean relative error in brackets.\n\n",
      seeds);
  std::printf(
      "| k2 | phases 0, aligned model | phases 0.05 | phases 0.3 | phases 1 | phases 1, "
      "uniform-lag model |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (double k2 : {0.0, 0.1, 0.2, 0.5, 0.7, -0.3}) {
    std::printf("| %.1f |", k2);
    for (int col = 0; col < 5; ++col) {
      GroupScenario s;
      s.k2 = k2;
      const double spreads[5] = {0.0, 0.05, 0.3, 1.0, 1.0};
      s.phase_spread = spreads[col];
      s.timing = col == 4 ? PartnerTiming::kUniform : PartnerTiming::kAligned;
      const Summary r = RunSeeds(s, seeds);
      if (k2 == 0.0) {
        std::printf(" %.3f |", Max(r.scaled_err));
      } else {
        std::printf(" %.3f (%.2f) |", Max(r.scaled_err), Mean(r.ratio_err));
      }
    }
    std::printf("\n");
  }
  std::printf("\n");
}

// ---------------------------------------------------------------------------------------
// Change detection: ROC from recorded (u, w) streams.

struct Stream {
  std::vector<double> t, u, w;
};

// Records every device's usable regression samples of one testbed run.
std::vector<Stream> Record(const TestbedSpec& spec, double duration) {
  Testbed tb(spec);
  const int m = tb.num_devices();
  std::vector<CouplingEstimatorModel> models;
  std::vector<CouplingEstimatorState> est(m);
  for (int i = 0; i < m; ++i) models.emplace_back(EstimatorFor(tb, i, PartnerTiming::kAligned));
  std::vector<Stream> out(m);
  tb.Run(duration, [&](const TestbedTick& t) {
    StepCouplingEstimator(models[t.device], est[t.device], t.sample);
    if (!est[t.device].last_used) return;
    out[t.device].t.push_back(t.sample.time);
    out[t.device].u.push_back(est[t.device].last_u);
    out[t.device].w.push_back(t.sample.received);
  });
  return out;
}

void SectionDetection() {
  const int seeds = Seeds(10);
  std::printf("### Change detection: detection against false alarms\n\n");
  std::printf(
      "`perception_study detection`: 6 devices (3 x 2 grid, k2 = 0.2, default chain, 5 mV); "
      "CUSUM designed for a 0.1%% change of T = g_ii + G (training 256 ticks). False alarms: "
      "%d static runs of 20 s (6 devices, ~1.2e5 device-ticks per run, re-training after each "
      "alarm). Detection: a step at t = 1 s of the own path g_ii (an object next to every "
      "device) or of every partner gain (the group contracting), detected within 50 ticks "
      "(0.1 s) and not before; %d runs per size.\n\n",
      seeds, seeds);
  const double intervals[] = {1e2, 1e3, 1e4, 1e5, 1e6};
  // False alarms.
  std::vector<double> fa(5, 0.0);
  double device_ticks = 0;
  for (int k = 1; k <= seeds; ++k) {
    GroupScenario s;
    s.k2 = 0.2;
    s.seed = static_cast<uint64_t>(k);
    const std::vector<Stream> rec = Record(ScenarioSpec(s), 20.0);
    for (const Stream& st : rec) {
      device_ticks += static_cast<double>(st.t.size());
      for (int c = 0; c < 5; ++c) {
        ChangeDetectorSpec cd;
        cd.relative_shift = 1e-3;
        cd.false_alarm_interval = intervals[c];
        ChangeDetectorState ds;
        for (size_t n = 0; n < st.t.size(); ++n)
          StepChangeDetector(cd, ds, st.t[n], st.u[n], st.w[n]);
        fa[c] += static_cast<double>(ds.alarms);
      }
    }
  }
  // Detection of steps.
  struct Case {
    const char* name;
    bool self;
    double size;
  };
  const Case cases[] = {{"g_ii +0.03%", true, 3e-4}, {"g_ii +0.1%", true, 1e-3},
                        {"g_ii +0.3%", true, 3e-3},  {"g_ii -0.3%", true, -3e-3},
                        {"g_ij +3%", false, 0.03},   {"g_ij +10%", false, 0.1}};
  std::vector<std::vector<double>> pd(std::size(cases), std::vector<double>(5, 0.0));
  std::vector<double> relative_t(std::size(cases), 0.0);
  int trials = 0;
  for (size_t ci = 0; ci < std::size(cases); ++ci) {
    trials = 0;
    for (int k = 1; k <= seeds; ++k) {
      GroupScenario s;
      s.k2 = 0.2;
      s.seed = static_cast<uint64_t>(100 + k);
      TestbedSpec spec = ScenarioSpec(s);
      Eigen::MatrixXd g = spec.g;
      for (int i = 0; i < s.m; ++i) {
        for (int j = 0; j < s.m; ++j) {
          if ((i == j) == cases[ci].self) g(i, j) *= 1.0 + cases[ci].size;
        }
      }
      spec.steps.push_back({1.0, g});
      double rel = 0;
      for (int i = 0; i < s.m; ++i) {
        rel += std::abs((g.row(i).sum() - spec.g.row(i).sum()) / spec.g.row(i).sum());
      }
      relative_t[ci] += rel / s.m;
      const std::vector<Stream> rec = Record(spec, 1.2);
      for (const Stream& st : rec) {
        ++trials;
        for (int c = 0; c < 5; ++c) {
          ChangeDetectorSpec cd;
          cd.relative_shift = 1e-3;
          cd.false_alarm_interval = intervals[c];
          ChangeDetectorState ds;
          double first = -1;
          for (size_t n = 0; n < st.t.size(); ++n) {
            const int64_t before = ds.alarms;
            StepChangeDetector(cd, ds, st.t[n], st.u[n], st.w[n]);
            if (ds.alarms > before && first < 0) first = st.t[n];
          }
          pd[ci][c] += (first >= 1.0 && first <= 1.0 + 50 * 2e-3) ? 1.0 : 0.0;
        }
      }
    }
    relative_t[ci] /= seeds;
  }
  std::printf("| designed interval [ticks] | measured false alarms per 1e5 ticks |");
  for (const Case& c : cases) std::printf(" P_d %s |", c.name);
  std::printf("\n|---|---|");
  for (size_t c = 0; c < std::size(cases); ++c) std::printf("---|");
  std::printf("\n");
  for (int c = 0; c < 5; ++c) {
    std::printf("| %.0e | %.2f |", intervals[c], fa[c] / device_ticks * 1e5);
    for (size_t ci = 0; ci < std::size(cases); ++ci) std::printf(" %.2f |", pd[ci][c] / trials);
    std::printf("\n");
  }
  std::printf(
      "\nDesigned: %.2f false alarms per 1e5 ticks at 1e5; %.0f device-ticks observed. "
      "Mean relative change of T per case:",
      1.0, device_ticks);
  for (size_t ci = 0; ci < std::size(cases); ++ci)
    std::printf(" %s %.2e;", cases[ci].name, relative_t[ci]);
  std::printf("\n\n");
}

// ---------------------------------------------------------------------------------------
// Desynchronisation beats.

void SectionBeats() {
  const int seeds = Seeds(5);
  std::printf("### Other clocks from desynchronisation beats (k2 = 0)\n\n");
  std::printf(
      "`perception_study beats`: devices in a row 0.15 m apart along the dipoles' axis "
      "(g_0j = 0.05 (0.15/r)^2), k2 = 0, clocks offset by the listed Hz from device 0, start "
      "phases random; device 0 analyses 60 s (window 51.2 s, one analysis at the end); %d "
      "seeds per row. `count ok`: number of lines = m - 1; errors over the lines found.\n\n",
      seeds);
  std::printf(
      "| m | offsets [Hz] | noise [mV] | count ok | mean abs offset error [Hz] | mean abs gain "
      "error (rel.) "
      "| sign ok |\n|---|---|---|---|---|---|---|\n");
  struct Row {
    std::vector<double> offsets;
    double noise;
  };
  const Row rows[] = {{{0, 0.2}, 5},
                      {{0, 0.2, 0.5}, 5},
                      {{0, 0.2, 0.5, -0.9}, 5},
                      {{0, 0.2, 0.5, -0.9, 1.4}, 5},
                      {{0, 0.2, 0.5, -0.9, 1.4, -2.1}, 5},
                      {{0, 0.2, 0.5, -0.9}, 50},
                      {{0, 0.2, 0.5, -0.9}, 200},
                      {{0, 0.2, -0.2}, 5},
                      {{0, 0.2, 0.24}, 5},
                      {{0, 0.03}, 5}};
  for (const Row& row : rows) {
    const int m = static_cast<int>(row.offsets.size());
    int ok = 0, sign_ok = 0, lines_total = 0;
    std::vector<double> off_err, gain_err;
    for (int k = 1; k <= seeds; ++k) {
      TestbedSpec spec;
      Rng rng(StreamSeed(77, {uint64_t(k), uint64_t(m)}));
      for (int i = 0; i < m; ++i) {
        TestbedDevice d = DefaultDevice(0.0);
        d.noise_sigma = row.noise * 1e-3;
        d.frequency_offset = row.offsets[i];
        d.start_time = rng.Uniform(0.0, d.period);
        spec.devices.push_back(d);
      }
      spec.g = DipoleSheetGains(GridPositions(m, m, 0.15), 1.16, 0.05, 0.15);
      spec.seed = static_cast<uint64_t>(k);
      Testbed tb(spec);
      BeatAnalyzerSpec bs;
      bs.receiver = tb.ReplicaSpec(0);
      bs.analysis_every = 100000;  // one analysis, when the window first fills
      const BeatAnalyzerModel model(bs);
      BeatAnalyzerWorkspace ws(model);
      BeatAnalyzerState st = MakeBeatAnalyzerState(model);
      tb.Run(60.0, [&](const TestbedTick& t) {
        if (t.device == 0) StepBeatAnalyzer(model, st, ws, t.sample);
      });
      ok += static_cast<int>(st.lines.size()) == m - 1 ? 1 : 0;
      for (const BeatLine& l : st.lines) {
        // Match to the nearest true |offset|.
        int best = 1;
        for (int j = 1; j < m; ++j) {
          if (std::abs(std::abs(row.offsets[j]) - l.offset) <
              std::abs(std::abs(row.offsets[best]) - l.offset))
            best = j;
        }
        off_err.push_back(std::abs(std::abs(row.offsets[best]) - l.offset));
        gain_err.push_back(std::abs(l.gain - std::abs(spec.g(0, best))) /
                           std::abs(spec.g(0, best)));
        sign_ok += l.faster == (row.offsets[best] > 0) ? 1 : 0;
        ++lines_total;
      }
    }
    std::string offs;
    for (int i = 1; i < m; ++i) offs += fmt::format("{}{:+.2f}", i > 1 ? ", " : "", row.offsets[i]);
    std::printf("| %d | %s | %.0f | %d/%d | %.4f | %.3f | %d/%d |\n", m, offs.c_str(), row.noise,
                ok, seeds, Mean(off_err), Mean(gain_err), sign_ok, lines_total);
  }
  std::printf("\n");
}

// ---------------------------------------------------------------------------------------
// Current mode.

void SectionCurrent() {
  const int seeds = Seeds(5);
  std::printf("### Current mode: object or dipole\n\n");
  std::printf(
      "`perception_study current`: 2D tank 0.6 x 0.3 m (0.3 m deep, 0.05 S/m, 5 mm cells, "
      "field solves), dipole D0 (7.5 cm, 100 Hz, 1 V) at (-0.1, 0) sensing, 20 kHz sampling, "
      "50 ms windows, current noise 1e-3 of its amplitude rms; D1 (150 Hz or 100 Hz, 1 V) "
      "starts 0.3 m away. After 20 training windows the geometry changes once: an insulating "
      "disc enters (radius, distance of its edge from D0's axis) or D1 moves closer. %d "
      "noise seeds per row; detection within 5 windows; class by the monitor's rule "
      "(interference, or abs(dZ/Z) >= 5%%).\n\n",
      seeds);
  CurrentBed bed{CurrentBedSpec{}};
  std::vector<CurrentPort> base(2);
  base[0].centre = {-0.1, 0.0};
  base[0].frequency = 100.0;
  base[1].centre = {0.2, 0.0};
  base[1].frequency = 150.0;
  const Eigen::MatrixXd r0 = bed.Resistance(base, {});
  struct Case {
    std::string name;
    bool dipole;
    double a, b;  // disc: radius, edge distance; dipole: distance, frequency
  };
  std::vector<Case> cases = {
      {"disc r 2 cm at 2 cm", false, 0.02, 0.02},  {"disc r 2 cm at 5 cm", false, 0.02, 0.05},
      {"disc r 2 cm at 10 cm", false, 0.02, 0.10}, {"disc r 5 cm at 5 cm", false, 0.05, 0.05},
      {"D1 150 Hz to 0.15 m", true, 0.15, 150.0},  {"D1 150 Hz to 0.10 m", true, 0.10, 150.0},
      {"D1 150 Hz to 0.25 m", true, 0.25, 150.0},  {"D1 100 Hz to 0.15 m", true, 0.15, 100.0},
      {"D1 100 Hz to 0.10 m", true, 0.10, 100.0}};
  std::printf(
      "| change | abs(dZ_own/Z) | dZ_rms/Z | q after | detected | called object | called dipole "
      "|\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  const double rate = 20000.0;
  const int per_window = 1000;
  for (const Case& c : cases) {
    std::vector<CurrentPort> before = base, after = base;
    std::vector<field::Shape> obstacles;
    if (c.dipole) {
      before[1].frequency = after[1].frequency = c.b;
      after[1].centre = {-0.1 + c.a, 0.0};
    } else {
      obstacles.push_back(Disc({-0.1, c.b + c.a}, c.a));
    }
    const Eigen::MatrixXd rb = bed.Resistance(before, {});
    const Eigen::MatrixXd ra = bed.Resistance(after, obstacles);
    int detected = 0, object = 0, dipole = 0;
    double dz_own = 0, dz_rms = 0, q_after = 0;
    for (int k = 1; k <= seeds; ++k) {
      ImpedanceMonitorSpec ms;
      ms.frequency = 100.0;
      ms.samples_per_window = per_window;
      ImpedanceMonitorState st;
      const double i_amp = 1.0 / rb(0, 0);
      double z0_own = 0, z0_rms = 0, z1_own = 0, z1_rms = 0;
      const int64_t n_before = int64_t{per_window} * 25;
      SamplePort(before, rb, 0, 0.0, n_before, rate, 1e-3 * i_amp, StreamSeed(k, {1}),
                 [&](double t, double v, double i) {
                   StepImpedanceMonitor(ms, st, t, v, i);
                   if (st.window_ready) {
                     z0_own = st.z_own;
                     z0_rms = st.z_rms;
                   }
                 });
      const int64_t alarms_before = st.alarms;
      int windows = 0;
      bool hit = false;
      SamplePort(after, ra, 0, n_before / rate, int64_t{per_window} * 5, rate, 1e-3 * i_amp,
                 StreamSeed(k, {2}), [&](double t, double v, double i) {
                   StepImpedanceMonitor(ms, st, t, v, i);
                   if (!st.window_ready) return;
                   ++windows;
                   z1_own = st.z_own;
                   z1_rms = st.z_rms;
                   q_after = st.q;
                   if (!hit && st.alarms > alarms_before) {
                     hit = true;
                     object += st.last_event == ImpedanceEvent::kObject ? 1 : 0;
                     dipole += st.last_event == ImpedanceEvent::kDipole ? 1 : 0;
                   }
                 });
      detected += hit && alarms_before == 0 ? 1 : 0;
      dz_own = std::abs(z1_own / z0_own - 1);
      dz_rms = z1_rms / z0_rms - 1;
    }
    std::printf("| %s | %.2e | %+.2e | %.3f | %d/%d | %d | %d |\n", c.name.c_str(), dz_own, dz_rms,
                q_after, detected, seeds, object, dipole);
  }
  (void)r0;
  std::printf("\n");
}

void SectionTarget() {
  std::printf("### The engine-phase target on the testbed\n\n");
  std::printf(
      "`perception_study target`: six static devices on a 3 x 2 grid 0.15 m apart "
      "(G_i = 0.0185 at the corners, 0.05 in the middle), own path 1.16, k2 = 0.7, default "
      "chain with 5 mV noise, aligned clocks; mean relative error of G_i over the second "
      "half of a 2 s run (1000 ticks).\n\n| seed | worst device | mean over devices "
      "|\n|---|---|---|\n");
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    GroupScenario s;
    s.k2 = 0.7;
    s.row_spacing = 0.15;
    s.seed = seed;
    const GroupOutcome o = RunGroup(s);
    std::printf("| %llu | %.4f | %.4f |\n", static_cast<unsigned long long>(seed), o.max_error(),
                o.mean_error());
  }
  // What one device's calibration gives and what the timing model assumes.
  GroupScenario s;
  Testbed tb(ScenarioSpec(s));
  const SelfPath p =
      SelfPathFromSignK1(tb.Replay(0), tb.calibration(0).k1_positive, tb.calibration(0).k1_negative,
                         tb.calibration(0).residual_rms);
  const ReceiverReplicaModel rm(tb.ReplicaSpec(0));
  std::printf(
      "\nDevice 0's self-calibration (seed 1): k1_+ = %.4f, k1_- = %.4f, residual rms %.2e; "
      "recovered g_ii = %.5f +- %.1e (truth 1.16), offset b = %.3e (truth %.3e). Partner lag "
      "factor kappa: %.3f for a partner ticking a whole period (minus 1%%) before the read, "
      "%.3f averaged over a uniform lag.\n\n",
      tb.calibration(0).k1_positive, tb.calibration(0).k1_negative, tb.calibration(0).residual_rms,
      p.self_gain, p.self_gain_std_error, p.offset, tb.offset_map_units(0),
      PartnerLagFactor(rm, 0.99 * rm.spec().period), UniformLagFactor(rm));
}

void SectionCost() {
  std::printf("### State sizes\n\n");
  std::printf(
      "`perception_study cost`: sizeof of each estimator's state on this build (doubles; a "
      "float port halves the arrays), and the beat analyser's ring buffer with the default "
      "window.\n\n| state | bytes |\n|---|---|\n");
  std::printf("| PeriodTwoTrackerState | %zu |\n", sizeof(PeriodTwoTrackerState));
  std::printf("| RatioEstimatorState | %zu |\n", sizeof(RatioEstimatorState));
  std::printf("| ReceiverReplicaState | %zu |\n", sizeof(ReceiverReplicaState));
  std::printf("| CouplingEstimatorState (replica included) | %zu |\n",
              sizeof(CouplingEstimatorState));
  std::printf("| ChangeDetectorState | %zu |\n", sizeof(ChangeDetectorState));
  std::printf("| ImpedanceMonitorState | %zu |\n", sizeof(ImpedanceMonitorState));
  const BeatAnalyzerModel bm{BeatAnalyzerSpec{}};
  const BeatAnalyzerState bs = MakeBeatAnalyzerState(bm);
  std::printf("| BeatAnalyzerState + ring (%d envelope samples) | %zu |\n", bm.spec().window,
              sizeof(BeatAnalyzerState) + bs.ring.size() * sizeof(double) +
                  bs.lines.capacity() * sizeof(BeatLine));
  const BeatAnalyzerWorkspace ws(bm);
  std::printf("| BeatAnalyzerWorkspace (analysis scratch) | %zu |\n",
              ws.fft.size() * sizeof(std::complex<double>) +
                  (ws.residual.size() + ws.power.size() + ws.band.capacity() + ws.tmpl.size() +
                   ws.centred.size() + ws.template_mean.size()) *
                      sizeof(double) +
                  static_cast<size_t>(ws.templates.size()) * sizeof(double));
  std::printf("\n");
}

}  // namespace
}  // namespace shoal::testbed

int main(int argc, char** argv) {
  using namespace shoal::testbed;
  std::vector<std::string> sections;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) {
      g_quick = true;
    } else {
      sections.emplace_back(argv[i]);
    }
  }
  auto want = [&](const char* s) {
    return sections.empty() || std::find(sections.begin(), sections.end(), s) != sections.end();
  };
  if (want("ratio")) SectionRatio();
  if (want("coupling_m")) SectionCouplingM();
  if (want("strength")) SectionStrength();
  if (want("noise")) SectionNoise();
  if (want("conditions")) SectionConditions();
  if (want("detection")) SectionDetection();
  if (want("beats")) SectionBeats();
  if (want("current")) SectionCurrent();
  if (want("target")) SectionTarget();
  if (want("cost")) SectionCost();
  return 0;
}
