#include "oscillators/network.h"

#include <cmath>

#include <gtest/gtest.h>

#include "oscillators/random_gains.h"

namespace shoal::osc {
namespace {

double F(double a, double x) { return x * (2.0 - a * x - a); }  // eq:transformedSystem

// Hand-evaluated expressions may group additions differently from the library.
constexpr double kRoundoff = 1e-15;

NetworkState StepOnce(const NetworkModel& m, const Eigen::VectorXd& x0) {
  NetworkState s = MakeInitialState(m, x0);
  NetworkWorkspace ws(m);
  EXPECT_TRUE(Step(m, s, ws));
  return s;
}

TEST(Network, PerDipoleSumIncludesOwnTermAsPrinted) {
  // eq:coupl121: x^i' = f(x^i) + sum_{j=1..m} g^j x^j.
  NetworkSpec s;
  s.num_devices = 3;
  s.coupling = CouplingKind::kPerDipole;
  s.gains = {0.1, -0.05, 0.02};
  const Eigen::Vector3d x(0.1, -0.05, 0.08);
  const double sum = 0.1 * 0.1 - 0.05 * -0.05 + 0.02 * 0.08;
  const NetworkState next = StepOnce(NetworkModel(s), x);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(next.x[i], F(3.1, x[i]) + sum, kRoundoff);
  s.include_self = false;
  const NetworkState excl = StepOnce(NetworkModel(s), x);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(excl.x[i], F(3.1, x[i]) + sum - s.gains[i] * x[i], kRoundoff);
}

TEST(Network, MatrixCouplingWithEqualColumnsEqualsPerDipole) {
  NetworkSpec s;
  s.num_devices = 3;
  s.coupling = CouplingKind::kMatrix;
  s.gain_matrix = Eigen::Matrix3d::Zero();
  s.gain_matrix.row(0) << 0.0, 0.3, 0.0;
  s.gain_matrix.row(1) << 0.1, 0.0, 0.2;
  s.gain_matrix.row(2) << 0.0, 0.0, -0.4;
  const Eigen::Vector3d x(0.1, -0.05, 0.08);
  const NetworkState next = StepOnce(NetworkModel(s), x);
  EXPECT_NEAR(next.x[0], F(3.1, 0.1) + 0.3 * -0.05, kRoundoff);
  EXPECT_NEAR(next.x[1], F(3.1, -0.05) + 0.1 * 0.1 + 0.2 * 0.08, kRoundoff);
  EXPECT_NEAR(next.x[2], F(3.1, 0.08) - 0.4 * 0.08, kRoundoff);
}

TEST(Network, NeighbourCouplingRingAndOpenChain) {
  NetworkSpec s;
  s.num_devices = 3;
  s.coupling = CouplingKind::kNeighbour;
  s.k2 = 0.5;
  const Eigen::Vector3d x(0.1, -0.05, 0.08);
  const NetworkState ring = StepOnce(NetworkModel(s), x);
  EXPECT_NEAR(ring.x[0], F(3.1, 0.1) + 0.5 * -0.05, kRoundoff);
  EXPECT_NEAR(ring.x[1], F(3.1, -0.05) + 0.5 * 0.08, kRoundoff);
  EXPECT_NEAR(ring.x[2], F(3.1, 0.08) + 0.5 * 0.1, kRoundoff);  // wraps to device 0
  s.boundary = Boundary::kOpenChain;
  const NetworkState open = StepOnce(NetworkModel(s), x);
  EXPECT_NEAR(open.x[2], F(3.1, 0.08), kRoundoff);  // last device has no i+1
}

TEST(Network, SynchronousAndSequentialUpdatesDifferAsDefined) {
  // m = 2 ring: sync uses x_n for both; sequential updates device 0 first, so device 1 sees
  // x^0_{n+1}.
  NetworkSpec s;
  s.num_devices = 2;
  s.coupling = CouplingKind::kNeighbour;
  s.k2 = 0.3;
  const Eigen::Vector2d x(0.1, -0.05);
  const double x0_new = F(3.1, 0.1) + 0.3 * -0.05;
  const NetworkState sync = StepOnce(NetworkModel(s), x);
  EXPECT_NEAR(sync.x[0], x0_new, kRoundoff);
  EXPECT_NEAR(sync.x[1], F(3.1, -0.05) + 0.3 * 0.1, kRoundoff);
  s.update = UpdateKind::kAsyncSequential;
  const NetworkState seq = StepOnce(NetworkModel(s), x);
  EXPECT_NEAR(seq.x[0], x0_new, kRoundoff);
  EXPECT_NEAR(seq.x[1], F(3.1, -0.05) + 0.3 * x0_new, kRoundoff);
  EXPECT_GT(std::fabs(seq.x[1] - sync.x[1]), 1e-3);
}

TEST(Network, SequentialPerDipoleUsesUpdatedValuesOfEarlierDevices) {
  NetworkSpec s;
  s.num_devices = 2;
  s.coupling = CouplingKind::kPerDipole;
  s.gains = {0.2, 0.1};
  s.update = UpdateKind::kAsyncSequential;
  const Eigen::Vector2d x(0.1, -0.05);
  const double a0 = F(3.1, 0.1) + 0.2 * 0.1 + 0.1 * -0.05;
  const double a1 = F(3.1, -0.05) + 0.2 * a0 + 0.1 * -0.05;
  const NetworkState next = StepOnce(NetworkModel(s), x);
  EXPECT_NEAR(next.x[0], a0, kRoundoff);
  EXPECT_NEAR(next.x[1], a1, kRoundoff);
}

TEST(Network, RandomOrderIsSeededAndCoversBothOrders) {
  // Over many steps a random order must use both 0-first and 1-first: device 1's value then
  // equals the sequential formula in some steps and the reversed one in others.
  NetworkSpec s;
  s.num_devices = 2;
  s.coupling = CouplingKind::kNeighbour;
  s.k2 = 0.3;
  s.update = UpdateKind::kAsyncRandom;
  s.update_seed = 7;
  const NetworkModel m(s);
  NetworkState st = MakeInitialState(m, Eigen::Vector2d(0.1, -0.05));
  NetworkWorkspace ws(m);
  int zero_first = 0, one_first = 0;
  for (int n = 0; n < 200; ++n) {
    const Eigen::Vector2d x = st.x;
    ASSERT_TRUE(Step(m, st, ws));
    const double fwd1 = F(3.1, x[1]) + 0.3 * (F(3.1, x[0]) + 0.3 * x[1]);
    const double rev0 = F(3.1, x[0]) + 0.3 * (F(3.1, x[1]) + 0.3 * x[0]);
    if (std::fabs(st.x[1] - fwd1) < 1e-14) ++zero_first;
    if (std::fabs(st.x[0] - rev0) < 1e-14) ++one_first;
  }
  EXPECT_GT(zero_first, 50);
  EXPECT_GT(one_first, 50);
  EXPECT_EQ(zero_first + one_first, 200);
  // Same seed, same orbit.
  NetworkState again = MakeInitialState(m, Eigen::Vector2d(0.1, -0.05));
  osc::Run(m, again, ws, 200);
  EXPECT_EQ(again.x, st.x);
}

TEST(Network, DelayedFeedbackUsesInitialHistoryThenPastStates) {
  NetworkSpec s;
  s.k3 = 0.2;
  s.k4 = -0.1;
  const NetworkModel m(s);
  NetworkState st = MakeInitialState(m, 0.1);
  NetworkWorkspace ws(m);
  // x_{-1} = x_{-2} = x_0 = 0.1.
  double xm2 = 0.1, xm1 = 0.1, x = 0.1;
  for (int n = 0; n < 5; ++n) {
    const double next = F(3.1, x) + 0.2 * xm1 - 0.1 * xm2;
    xm2 = xm1;
    xm1 = x;
    x = next;
    ASSERT_TRUE(Step(m, st, ws));
    EXPECT_NEAR(st.x[0], x, kRoundoff) << "step " << n;
  }
}

TEST(Network, MirrorReturnsDelayedCommonSignalWhileSwitchedOn) {
  // One device, mirror gains {1}, gamma = 1, gain = -1: the paper's "mirror returns -x_{n-1}",
  // switched on at step 3 and off at step 6.
  NetworkSpec s;
  s.mirror.enabled = true;
  s.mirror.delay = 1;
  s.mirror.gain = -1.0;
  s.mirror.gains = {1.0};
  s.mirror.on_step = 3;
  s.mirror.off_step = 6;  // and off again at step 6
  const NetworkModel m(s);
  NetworkState st = MakeInitialState(m, 0.1);
  NetworkWorkspace ws(m);
  std::vector<double> xs{0.1};
  for (int n = 0; n < 10; ++n) {
    const double term = (n >= 3 && n < 6) ? -xs[static_cast<size_t>(n - 1)] : 0.0;
    xs.push_back(F(3.1, xs.back()) + term);
    ASSERT_TRUE(Step(m, st, ws));
    EXPECT_NEAR(st.x[0], xs.back(), kRoundoff) << "step " << n;
  }
}

TEST(Network, MirrorDefaultGainsArePerDipoleGainsAndDelayTwo) {
  // fig:CollMirror's term 2 sum_j g^j x^j_{n-2} for m = 2.
  NetworkSpec s;
  s.num_devices = 2;
  s.coupling = CouplingKind::kPerDipole;
  s.gains = {-0.01, -0.012};
  s.mirror.enabled = true;
  s.mirror.delay = 2;
  s.mirror.gain = 2.0;
  const NetworkModel m(s);
  NetworkState st = MakeInitialState(m, Eigen::Vector2d(0.05, 0.02));
  NetworkWorkspace ws(m);
  std::vector<Eigen::Vector2d> xs{Eigen::Vector2d(0.05, 0.02)};
  for (int n = 0; n < 6; ++n) {
    const Eigen::Vector2d& x = xs.back();
    const double sum = -0.01 * x[0] - 0.012 * x[1];
    double mirror = 0.0;
    if (n >= 2) mirror = 2.0 * (-0.01 * xs[n - 2][0] - 0.012 * xs[n - 2][1]);
    xs.push_back(Eigen::Vector2d(F(3.1, x[0]) + sum + mirror, F(3.1, x[1]) + sum + mirror));
    ASSERT_TRUE(Step(m, st, ws));
    EXPECT_NEAR(st.x[0], xs.back()[0], kRoundoff);
    EXPECT_NEAR(st.x[1], xs.back()[1], kRoundoff);
  }
}

TEST(Network, RandomGainsLieInPaperInterval) {
  // eq:couplingTermRandom: g^j = e - Random(), Random() in [0, 3e-3).
  const auto g = RandomGains(1000, -0.01, 3e-3, 42);
  double lo = 1, hi = -1;
  for (double v : g) {
    EXPECT_LE(v, -0.01);
    EXPECT_GT(v, -0.01 - 3e-3);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  // 1000 uniform draws cover the interval: the gaps at both ends are ~3e-6 on average.
  EXPECT_LT(hi - lo, 3e-3);
  EXPECT_GT(hi - lo, 2.9e-3);
  EXPECT_EQ(RandomGains(1000, -0.01, 3e-3, 42), g);
}

TEST(Network, DivergenceFreezesStateAndReportsStep) {
  NetworkSpec s;
  s.num_devices = 2;
  const NetworkModel m(s);
  // x^1 = 50: f = 50 (2 - 155 - 3.1) = -7805 > 1e3 at step 1.
  const Trajectory t = Simulate(m, MakeInitialState(m, Eigen::Vector2d(0.1, 50.0)), 10);
  EXPECT_EQ(t.outcome.status, RunStatus::kDiverged);
  EXPECT_EQ(t.outcome.diverged_step, 1);
  EXPECT_EQ(t.x.rows(), 1);
  EXPECT_TRUE(t.x.allFinite());
}

}  // namespace
}  // namespace shoal::osc
