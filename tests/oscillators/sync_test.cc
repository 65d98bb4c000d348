#include "oscillators/sync.h"

#include <gtest/gtest.h>

#include "common/random.h"
#include "oscillators/network.h"

namespace shoal::osc {
namespace {

TEST(Sync, SyncStepIsFirstRowFromWhichAllAgree) {
  // Device 1 approaches device 0 as 2^-n: |diff| = 0.5^n <= 1e-6 first at n = 20.
  Eigen::MatrixXd t(40, 2);
  for (int n = 0; n < 40; ++n) {
    t(n, 0) = (n % 2 == 0) ? 0.1 : -0.1;
    t(n, 1) = t(n, 0) + std::pow(0.5, n);
  }
  const SyncResult r = AnalyzeSync(t, {});
  EXPECT_TRUE(r.synchronised);
  EXPECT_EQ(r.sync_step, 20);
  EXPECT_EQ(r.num_clusters, 1);
}

TEST(Sync, TwoAntiPhaseGroupsAreTwoClusters) {
  Eigen::MatrixXd t(30, 4);
  for (int n = 0; n < 30; ++n) {
    const double v = (n % 2 == 0) ? 0.1 : -0.1;
    t.row(n) << v, -v, v, -v;
  }
  const SyncResult r = AnalyzeSync(t, {});
  EXPECT_FALSE(r.synchronised);
  EXPECT_EQ(r.sync_step, -1);
  EXPECT_EQ(r.num_clusters, 2);
  EXPECT_EQ(r.cluster[0], r.cluster[2]);
  EXPECT_EQ(r.cluster[1], r.cluster[3]);
  EXPECT_NE(r.cluster[0], r.cluster[1]);
}

TEST(Sync, TemporaryAgreementDoesNotCountAsSynchronised) {
  Eigen::MatrixXd t(10, 2);
  t.setZero();
  t(9, 1) = 0.5;  // agree until row 8, then split
  EXPECT_FALSE(AnalyzeSync(t, {}).synchronised);
}

TEST(Sync, PaperCollNetworkSynchronisesWithinTenSteps) {
  // fig:CollMirror(a): m = 10, g^j = e - Random(), e = -0.01, initial conditions random in
  // [0, 0.1]: "global synchronization within the first ten steps". The figure resolves
  // ~1e-2 (its x range is ~0.2), so agreement is judged at that tolerance; two steps of slack
  // for the period-2 phase.
  SyncOptions visual;
  visual.tolerance = 1e-2;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    NetworkSpec s;
    s.num_devices = 10;
    s.coupling = CouplingKind::kPerDipole;
    s.random_gains = true;
    s.gain_e = -0.01;
    s.gain_seed = seed;
    const NetworkModel m(s);
    Rng rng(seed + 100);
    Eigen::VectorXd x0(10);
    for (int i = 0; i < 10; ++i) x0[i] = 0.1 * rng.Uniform();
    const Trajectory t = Simulate(m, MakeInitialState(m, x0), 400);
    const SyncResult r = AnalyzeSync(t.x, visual);
    EXPECT_TRUE(r.synchronised);
    EXPECT_LE(r.sync_step, 12) << "seed " << seed;
  }
}

}  // namespace
}  // namespace shoal::osc
