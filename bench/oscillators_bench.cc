// Benchmarks of the oscillators library (Google Benchmark). The diagram and sweep cases are the
// exact workloads of bench/baselines/bifurcation_diagram.py and coll_sweep.py; their counters
// carry the same statistics so that bench/report_oscillators.sh can check that shoal and numpy
// agree.
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "common/random.h"
#include "oscillators/bifurcation.h"
#include "oscillators/map.h"
#include "oscillators/network.h"
#include "oscillators/ratio.h"

namespace {

namespace osc = shoal::osc;
constexpr double kAlpha = 3.1;

// One orbit: a dependent chain x_{n+1} = f(x_n) (latency bound).
void BM_MapUpdateSingleOrbit(benchmark::State& state) {
  double x = 0.1;
  for (auto _ : state) {
    for (int i = 0; i < 1000; ++i) x = osc::EvalMap(osc::MapKind::kTransformed, kAlpha, x);
    benchmark::DoNotOptimize(x);
  }
  state.SetItemsProcessed(state.iterations() * 1000);
}
BENCHMARK(BM_MapUpdateSingleOrbit);

// 1024 independent orbits (throughput bound; the compiler may vectorise across lanes).
void BM_MapUpdateLanes(benchmark::State& state) {
  std::vector<double> x(1024);
  for (size_t i = 0; i < x.size(); ++i) x[i] = 0.001 * static_cast<double>(i % 100);
  for (auto _ : state) {
    for (int n = 0; n < 100; ++n) {
      for (double& v : x) v = osc::EvalMap(osc::MapKind::kTransformed, kAlpha, v);
    }
    benchmark::DoNotOptimize(x.data());
  }
  state.SetItemsProcessed(state.iterations() * 100 * static_cast<int64_t>(x.size()));
}
BENCHMARK(BM_MapUpdateLanes);

Eigen::VectorXd RandomX0(int m) {
  shoal::Rng rng(7);
  Eigen::VectorXd x0(m);
  for (int i = 0; i < m; ++i) x0[i] = rng.Uniform(0.0, 0.1);
  return x0;
}

// One synchronous step of m devices with per-dipole gains (eq:coupl121): O(m).
void BM_NetworkStepPerDipole(benchmark::State& state) {
  const int m = static_cast<int>(state.range(0));
  osc::NetworkSpec spec;
  spec.num_devices = m;
  spec.alpha = kAlpha;
  spec.coupling = osc::CouplingKind::kPerDipole;
  spec.random_gains = true;
  spec.gain_e = -0.2 / m;  // sum of gains ~ -0.2: bounded synchronous period-2 motion
  spec.gain_spread = 0.1 / m;
  const osc::NetworkModel model(spec);
  osc::NetworkState s = osc::MakeInitialState(model, RandomX0(m));
  osc::NetworkWorkspace ws(model);
  for (auto _ : state) {
    osc::Step(model, s, ws);
    benchmark::DoNotOptimize(s.x.data());
  }
  if (!s.outcome.ok()) state.SkipWithError("network diverged");
  state.SetItemsProcessed(state.iterations() * m);
}
BENCHMARK(BM_NetworkStepPerDipole)->RangeMultiplier(10)->Range(10, 10000);

// One synchronous step with a full m x m gain matrix: O(m^2).
void BM_NetworkStepMatrix(benchmark::State& state) {
  const int m = static_cast<int>(state.range(0));
  osc::NetworkSpec spec;
  spec.num_devices = m;
  spec.alpha = kAlpha;
  spec.coupling = osc::CouplingKind::kMatrix;
  shoal::Rng rng(3);
  spec.gain_matrix.resize(m, m);
  for (int j = 0; j < m; ++j) {
    for (int i = 0; i < m; ++i) spec.gain_matrix(i, j) = (-0.2 - 0.1 * rng.Uniform()) / m;
  }
  const osc::NetworkModel model(spec);
  spec.gain_matrix.resize(0, 0);  // keep one copy of the (up to 800 MB) matrix
  osc::NetworkState s = osc::MakeInitialState(model, RandomX0(m));
  osc::NetworkWorkspace ws(model);
  for (auto _ : state) {
    osc::Step(model, s, ws);
    benchmark::DoNotOptimize(s.x.data());
  }
  if (!s.outcome.ok()) state.SkipWithError("network diverged");
  state.SetItemsProcessed(state.iterations() * m);
  state.counters["gains_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * m * m, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_NetworkStepMatrix)
    ->RangeMultiplier(10)
    ->Range(10, 10000)
    ->Unit(benchmark::kMicrosecond);

// 2000 alpha values in [2.8, 3.6] x (1000 transient + 1000 kept) steps of the transformed map,
// one attempt each from U[0, 0.1) (= bench/baselines/bifurcation_diagram.py).
void BM_BifurcationDiagram2000x2000(benchmark::State& state) {
  osc::BifurcationSpec spec;
  spec.base.alpha = kAlpha;
  spec.parameter = osc::SweepParameter::kAlpha;
  spec.from = 2.8;
  spec.to = 3.6;
  spec.num_values = 2000;
  spec.attempts = 1;
  spec.transient = 1001;  // 2000 steps in all, keeping x_1001 .. x_2000 as the numpy script
  spec.record = 1000;
  spec.classify = false;
  osc::BifurcationResult r;
  for (auto _ : state) {
    r = osc::ComputeBifurcation(spec);
    benchmark::DoNotOptimize(r.samples.data());
  }
  state.SetItemsProcessed(state.iterations() * 2000 * 2000);
  // Mean kept x over 10 equal alpha bins (the numpy script's statistic).
  for (int b = 0; b < 10; ++b) {
    double sum = 0;
    int n = 0;
    for (int k = b * 200; k < (b + 1) * 200; ++k) {
      if (!r.outcome[r.item(k, 0)].ok()) continue;
      for (int s = 0; s < r.record; ++s) sum += r.sample(k, 0, s);
      n += r.record;
    }
    state.counters["mean_x_bin" + std::to_string(b)] = n > 0 ? sum / n : 0.0;
  }
}
BENCHMARK(BM_BifurcationDiagram2000x2000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

// fig:Coll1: m = 2..30, 100 attempts, 1e4 steps each, g^j = -0.01 - U[0, 3e-3), ICs U[0, 0.1)
// (= bench/baselines/coll_sweep.py). Counters: mean period-2 ratio per m (oscillators/ratio.h).
void BM_CollSweep(benchmark::State& state) {
  osc::BifurcationSpec spec;
  spec.base.alpha = kAlpha;
  spec.base.coupling = osc::CouplingKind::kPerDipole;
  spec.base.random_gains = true;
  spec.base.gain_e = -0.01;
  spec.base.gain_spread = 3e-3;
  spec.parameter = osc::SweepParameter::kM;
  spec.from = 2;
  spec.to = 30;
  spec.num_values = 29;
  spec.attempts = 100;
  spec.transient = 10000 - 3;  // 1e4 steps in all, keeping x_9997 .. x_10000 as coll_sweep.py
  spec.record = 4;
  spec.classify = false;
  osc::BifurcationResult r;
  for (auto _ : state) {
    r = osc::ComputeBifurcation(spec);
    benchmark::DoNotOptimize(r.samples.data());
  }
  int64_t device_steps = 0;
  for (int m = 2; m <= 30; ++m) device_steps += static_cast<int64_t>(m) * 100 * 10000;
  state.SetItemsProcessed(state.iterations() * device_steps);
  osc::PeriodOptions po;
  po.window = 4;
  po.max_period = 2;
  po.abs_tolerance = 1e-6;  // 4 kept states only; a 2-cycle converged to ~1e-12
  for (int k = 0; k < 29; ++k) {
    double sum = 0;
    int n = 0;
    for (int a = 0; a < 100; ++a) {
      const size_t item = r.item(k, a);
      if (!r.outcome[item].ok()) continue;
      const auto ratio =
          osc::PeriodTwoRatio(std::span<const double>(r.samples.data() + item * 4, 4), po);
      if (ratio) {
        sum += *ratio;
        ++n;
      }
    }
    state.counters["ratio_m" + std::to_string(k + 2)] = n > 0 ? sum / n : 0.0;
    state.counters["p2_m" + std::to_string(k + 2)] = n;
  }
}
BENCHMARK(BM_CollSweep)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();
