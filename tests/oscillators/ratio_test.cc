#include "oscillators/ratio.h"

#include <cmath>

#include <gtest/gtest.h>

#include "oscillators/network.h"
#include "oscillators/sync.h"

namespace shoal::osc {
namespace {

// Period-2 values of a map A x^2 + B x: (-(B+1) +- sqrt((B+1)(B-3))) / (2A), derived by
// dividing f(f(x)) - x by f(x) - x.
std::pair<double, double> TwoCycle(double A, double B) {
  const double r = std::sqrt((B + 1) * (B - 3));
  const double p = (-(B + 1) + r) / (2 * A), q = (-(B + 1) - r) / (2 * A);
  return {std::max(p, q), std::min(p, q)};
}

constexpr double kConverged = 1e-9;  // cycle converged to the period tolerance

TEST(Ratio, UncoupledDeviceGivesPaperValueRatio) {
  // 0.08714 / -0.11940 = -0.7298 (Sec. III values).
  NetworkSpec s;
  const NetworkModel m(s);
  NetworkState st = MakeInitialState(m, 0.1);
  NetworkWorkspace ws(m);
  osc::Run(m, st, ws, 2000);
  const Trajectory t = Simulate(m, st, 63);
  const Eigen::VectorXd col = t.x.col(0);
  const auto r = PeriodTwoRatio(std::span<const double>(col.data(), col.size()));
  ASSERT_TRUE(r.has_value());
  const auto [hi, lo] = TwoCycle(-3.1, 2 - 3.1);
  EXPECT_NEAR(*r, hi / lo, kConverged);
  EXPECT_NEAR(*r, 0.08714 / -0.11940, 1e-4);  // the paper's 5 printed digits
}

TEST(Ratio, SynchronisedRandomGainNetworkMatchesEffectiveMap) {
  // fig:Coll setting: m = 10, g^j = e - Random(), e = -0.01, sync update. Once synchronised
  // (x^i = x), every device follows x' = f(x) + G x with G = sum_j g^j, i.e. A = -alpha,
  // B = 2 - alpha + G: the ratio is that map's high/low 2-cycle values.
  NetworkSpec s;
  s.num_devices = 10;
  s.coupling = CouplingKind::kPerDipole;
  s.random_gains = true;
  s.gain_e = -0.01;
  s.gain_seed = 3;
  const NetworkModel m(s);
  Eigen::VectorXd x0(10);
  for (int i = 0; i < 10; ++i) x0[i] = 0.01 * (i + 1);  // in [0, 0.1]
  NetworkState st = MakeInitialState(m, x0);
  NetworkWorkspace ws(m);
  osc::Run(m, st, ws, 3000);
  const Trajectory t = Simulate(m, st, 63);
  const SyncResult sync = AnalyzeSync(t.x);
  ASSERT_TRUE(sync.synchronised);
  EXPECT_EQ(sync.num_clusters, 1);
  double G = 0;
  for (double g : m.gains()) G += g;
  const auto [hi, lo] = TwoCycle(-3.1, 2 - 3.1 + G);
  for (const auto& r : PeriodTwoRatios(t.x)) {
    ASSERT_TRUE(r.has_value());
    EXPECT_NEAR(*r, hi / lo, kConverged);
  }
}

TEST(Ratio, NotPeriodTwoHasNoRatio) {
  const std::vector<double> fixed(32, 0.0);
  EXPECT_FALSE(PeriodTwoRatio(fixed).has_value());
  std::vector<double> four;
  for (int n = 0; n < 32; ++n) four.push_back(std::array<double, 4>{0.1, -0.2, 0.15, -0.25}[n % 4]);
  EXPECT_FALSE(PeriodTwoRatio(four).has_value());
}

}  // namespace
}  // namespace shoal::osc
