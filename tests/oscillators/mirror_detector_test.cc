#include "oscillators/mirror_detector.h"

#include <cmath>

#include <gtest/gtest.h>

#include "oscillators/network.h"
#include "oscillators/random_gains.h"

namespace shoal::osc {
namespace {

std::vector<double> SteadyState(const NetworkSpec& spec, const Eigen::VectorXd& x0, int64_t transient) {
  const NetworkModel m(spec);
  NetworkState st = MakeInitialState(m, x0);
  NetworkWorkspace ws(m);
  EXPECT_TRUE(osc::Run(m, st, ws, transient).ok());
  const Trajectory t = Simulate(m, st, 63);
  return std::vector<double>(t.x.col(0).data(), t.x.col(0).data() + t.x.rows());
}

TEST(MirrorDetector, SingleMapPeriodTwoAndPeriodFour) {
  NetworkSpec s;
  s.alpha = 3.1;
  EXPECT_EQ(DetectMirror(SteadyState(s, Eigen::VectorXd::Constant(1, 0.1), 2000)).verdict,
            MirrorVerdict::kPeriodTwo);
  s.alpha = 3.5;  // between 1 + sqrt(6) and the next doubling (3.5441)
  EXPECT_EQ(DetectMirror(SteadyState(s, Eigen::VectorXd::Constant(1, 0.1), 5000)).verdict,
            MirrorVerdict::kPeriodFour);
  s.alpha = 3.9;
  EXPECT_EQ(DetectMirror(SteadyState(s, Eigen::VectorXd::Constant(1, 0.1), 2000)).verdict,
            MirrorVerdict::kOther);
}

TEST(MirrorDetector, PaperCollMirrorTurnsPeriodTwoIntoPeriodFour) {
  // fig:CollMirror: m = 10, g^j = e - Random(), e = -0.01; (a) without mirror: period 2;
  // (b) with mirror 2 sum_j gt^j x^j_{n-2}: period 4.
  NetworkSpec s;
  s.num_devices = 10;
  s.coupling = CouplingKind::kPerDipole;
  s.random_gains = true;
  s.gain_e = -0.01;
  s.gain_seed = 5;
  Eigen::VectorXd x0(10);
  for (int i = 0; i < 10; ++i) x0[i] = 0.01 * (i + 0.5);
  EXPECT_EQ(DetectMirror(SteadyState(s, x0, 3000)).verdict, MirrorVerdict::kPeriodTwo);
  s.mirror.enabled = true;
  s.mirror.delay = 2;
  s.mirror.gain = 2.0;
  EXPECT_EQ(DetectMirror(SteadyState(s, x0, 3000)).verdict, MirrorVerdict::kPeriodFour);
}

}  // namespace
}  // namespace shoal::osc
