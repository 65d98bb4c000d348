#include "oscillators/bifurcation.h"

#include <omp.h>

#include <cmath>
#include <cstring>
#include <set>

#include <gtest/gtest.h>

#include "common/random.h"

namespace shoal::osc {
namespace {

BifurcationSpec AlphaDiagram() {
  BifurcationSpec b;
  b.parameter = SweepParameter::kAlpha;
  b.from = 2.8;
  b.to = 4.0;
  b.num_values = 61;
  b.attempts = 3;
  b.transient = 3000;
  b.record = 64;
  b.seed = 11;
  return b;
}

bool BitwiseEqual(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(Bifurcation, BitwiseIdenticalForOneAndTwoThreads) {
  for (const BifurcationSpec& spec : [] {
         std::vector<BifurcationSpec> v{AlphaDiagram()};
         BifurcationSpec coll;  // fig:Coll-like: random gains, sweep m (batched path)
         coll.base.coupling = CouplingKind::kPerDipole;
         coll.base.random_gains = true;
         coll.parameter = SweepParameter::kM;
         coll.from = 2;
         coll.to = 9;
         coll.num_values = 8;
         coll.attempts = 5;
         coll.transient = 500;
         coll.record = 8;
         v.push_back(coll);
         BifurcationSpec async = coll;  // generic path with random update order
         async.base.update = UpdateKind::kAsyncRandom;
         v.push_back(async);
         return v;
       }()) {
    omp_set_num_threads(1);
    const BifurcationResult one = ComputeBifurcation(spec);
    omp_set_num_threads(2);
    const BifurcationResult two = ComputeBifurcation(spec);
    EXPECT_TRUE(BitwiseEqual(one.samples, two.samples));
  }
}

TEST(Bifurcation, ItemsFollowTheDocumentedSeedsAndMatchDirectSimulation) {
  // The item (k, a) starts at x0 = lo + (hi - lo) U from Rng(StreamSeed(seed, {k, a, 0})); the
  // diagram must equal a direct Simulate of that network bit for bit (batched and generic
  // paths use the same operation order).
  BifurcationSpec spec = AlphaDiagram();
  spec.base.k3 = 0.1;
  spec.base.k4 = -0.05;
  const BifurcationResult r = ComputeBifurcation(spec);
  for (int k : {0, 17, 45, 60}) {
    for (int a = 0; a < spec.attempts; ++a) {
      Rng rng(StreamSeed(spec.seed, {static_cast<uint64_t>(k), static_cast<uint64_t>(a), 0}));
      const double x0 = spec.x0_lo + (spec.x0_hi - spec.x0_lo) * rng.Uniform();
      NetworkSpec n = spec.base;
      n.alpha = r.values[static_cast<size_t>(k)];
      const NetworkModel m(n);
      const Trajectory t = Simulate(m, MakeInitialState(m, x0), spec.transient + spec.record - 1);
      // With these delays alpha = 4 escapes: then both report the same divergence step.
      const RunOutcome& o = r.outcome[r.item(k, a)];
      EXPECT_EQ(o.status, t.outcome.status);
      EXPECT_EQ(o.diverged_step, t.outcome.diverged_step);
      if (!t.outcome.ok()) continue;
      for (int q = 0; q < spec.record; ++q) {
        EXPECT_EQ(r.sample(k, a, q), t.x(spec.transient + q, 0)) << k << " " << a << " " << q;
      }
    }
  }
}

TEST(Bifurcation, DistinctValuesDoubleAtThePeriodDoublings) {
  BifurcationSpec spec = AlphaDiagram();
  spec.from = 2.9;
  spec.to = 3.5;
  spec.num_values = 3;  // 2.9 (fixed point), 3.2 (period 2), 3.5 (period 4)
  spec.transient = 5000;
  const BifurcationResult r = ComputeBifurcation(spec);
  const int expected[3] = {1, 2, 4};
  for (int k = 0; k < 3; ++k) {
    for (int a = 0; a < spec.attempts; ++a) {
      EXPECT_EQ(r.orbit[r.item(k, a)].period, expected[k]) << "alpha " << r.values[k];
      std::set<long> distinct;
      for (double v : r.series(k, a)) distinct.insert(std::lround(v * 1e8));
      EXPECT_EQ(static_cast<int>(distinct.size()), expected[k]);
    }
  }
}

TEST(Bifurcation, DivergedItemsCarryStepAndNoNaN) {
  BifurcationSpec spec = AlphaDiagram();
  spec.from = 4.2;  // beyond 4 almost every orbit escapes
  spec.to = 4.4;
  spec.num_values = 5;
  const BifurcationResult r = ComputeBifurcation(spec);
  int diverged = 0;
  for (size_t i = 0; i < r.outcome.size(); ++i) {
    if (!r.outcome[i].ok()) {
      ++diverged;
      EXPECT_GT(r.outcome[i].diverged_step, 0);
      EXPECT_EQ(r.orbit[i].kind, OrbitKind::kDiverged);
    }
  }
  EXPECT_EQ(diverged, static_cast<int>(r.outcome.size()));
  for (double v : r.samples) EXPECT_TRUE(std::isfinite(v));
}

}  // namespace
}  // namespace shoal::osc
