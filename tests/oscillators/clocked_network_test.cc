#include "oscillators/clocked_network.h"

#include <cmath>

#include <gtest/gtest.h>

namespace shoal::osc {
namespace {

double F(double a, double x) { return x * (2.0 - a * x - a); }
constexpr double kRoundoff = 1e-15;

ClockedDeviceSpec Oscillator(double x0, double k2 = 0.0) {
  ClockedDeviceSpec d;
  d.x0 = x0;
  d.device.k2 = k2;
  return d;
}

TEST(ClockedNetwork, UncoupledDeviceIteratesTheMapOncePerTick) {
  ClockedNetworkSpec spec;
  spec.devices = {Oscillator(0.1)};
  spec.gains = Eigen::MatrixXd::Constant(1, 1, 0.5);
  ClockedNetwork net(spec);
  net.AdvanceTo(10 * 2e-3 + 1e-9);  // ticks 0..10
  EXPECT_EQ(net.ticks(0), 11);
  double x = 0.1;
  for (int k = 0; k < 11; ++k) x = F(3.1, x);
  EXPECT_NEAR(net.x(0), x, kRoundoff);
}

TEST(ClockedNetwork, ReceiverSeesSumAndDifferenceOfTwoEmitters) {
  // fig:TeorDesynch2: with g1 = g2 = 0.1 the received sum ranges between x (g1 + g2) (same
  // phase) and x (g1 - g2)-like mixed values when the phases differ. Here: device 1 starts one
  // step later (inverse phase), so the sum is g (high + low) at every overlapping instant.
  const double hi = 0.0871402, lo = -0.1194017;  // 2-cycle at alpha = 3.1 (map_test derives)
  ClockedNetworkSpec spec;
  spec.devices = {Oscillator(hi), Oscillator(lo)};
  ClockedDeviceSpec rx;
  rx.role = DeviceRole::kReceiver;
  spec.devices.push_back(rx);
  spec.gains = Eigen::Matrix3d::Zero();
  spec.gains(2, 0) = spec.gains(2, 1) = 0.1;
  ClockedNetwork net(spec);
  net.AdvanceTo(1e-3);  // after tick 0 of both, pulses on
  const double e0 = F(3.1, hi), e1 = F(3.1, lo);
  EXPECT_NEAR(net.RawReceived(2, 1e-3), 0.1 * e0 + 0.1 * e1, kRoundoff);
  EXPECT_NEAR(net.emitted(0), e0, kRoundoff);
}

TEST(ClockedNetwork, CompensatedSelfSignalLeavesMapUnchanged) {
  // The device hears only itself through an asymmetric path (0.13 positive, 0.03 negative,
  // Part 2); with k1 set to those values, xi^w - k1 xi^o = 0 and x follows f exactly, even
  // with k2 = 0.5.
  ClockedNetworkSpec spec;
  spec.devices = {Oscillator(0.1, 0.5)};
  spec.devices[0].device.k1.strategy = K1Strategy::kSignDependent;
  spec.devices[0].device.k1.k1_positive = 0.13;
  spec.devices[0].device.k1.k1_negative = 0.03;
  spec.gains = Eigen::MatrixXd::Constant(1, 1, 1.0);
  ClockedNetwork net(spec);
  net.SetReceiveTransform([](int, double, double raw) { return raw >= 0 ? 0.13 * raw : 0.03 * raw; });
  net.AdvanceTo(0.2);
  double x = 0.1;
  for (int64_t k = 0; k < net.ticks(0); ++k) x = F(3.1, x);
  EXPECT_NEAR(net.x(0), x, 1e-12);
  // Without compensation the same setup departs from f.
  ClockedNetworkSpec raw = spec;
  raw.devices[0].device.k1 = {};
  ClockedNetwork bad(raw);
  bad.SetReceiveTransform([](int, double, double r) { return r >= 0 ? 0.13 * r : 0.03 * r; });
  bad.AdvanceTo(0.2);
  EXPECT_GT(std::fabs(bad.x(0) - x), 1e-3);
}

TEST(ClockedNetwork, MirrorReturnsNegatedPreviousReading) {
  // The mirror "returns -x_{n-1}": it emits -1 times the value it read one tick earlier.
  ClockedNetworkSpec spec;
  spec.devices = {Oscillator(0.1)};
  ClockedDeviceSpec mirror;
  mirror.role = DeviceRole::kMirror;
  mirror.mirror_delay = 1;
  mirror.mirror_gain = -1.0;
  mirror.clock.start_time = 1e-3;  // ticks half a step after the oscillator
  spec.devices.push_back(mirror);
  spec.gains = Eigen::Matrix2d::Zero();
  spec.gains(1, 0) = 0.5;  // oscillator -> mirror
  ClockedNetwork net(spec);
  std::vector<double> read, sent;
  net.SetTickObserver([&](const TickRecord& r) {
    if (r.device == 1) {
      read.push_back(r.received);
      sent.push_back(r.emitted);
    }
  });
  net.AdvanceTo(20e-3);
  ASSERT_GE(read.size(), 5u);
  EXPECT_EQ(sent[0], 0.0);
  for (size_t k = 1; k < read.size(); ++k) EXPECT_EQ(sent[k], -read[k - 1]);
  // It reads the oscillator's pulse 0.5 f(x_n) (the pulse of 2 ms lasts to the next tick).
  double x = 0.1;
  x = F(3.1, x);
  EXPECT_NEAR(read[0], 0.5 * x, kRoundoff);
}

TEST(ClockedNetwork, TimeVaryingGainsFromCallback) {
  ClockedNetworkSpec spec;
  spec.devices = {Oscillator(0.1)};
  ClockedDeviceSpec rx;
  rx.role = DeviceRole::kReceiver;
  spec.devices.push_back(rx);
  spec.gains = Eigen::Matrix2d::Zero();
  ClockedNetwork net(spec);
  net.SetGainFunction([](int i, int j, double t) { return (i == 1 && j == 0) ? 10.0 * t : 0.0; });
  net.AdvanceTo(0.5e-3);
  EXPECT_NEAR(net.RawReceived(1, 0.5e-3), 10.0 * 0.5e-3 * F(3.1, 0.1), kRoundoff);
}

TEST(ClockedNetwork, DeviceSwitchedOnLaterStartsTickingThen) {
  ClockedNetworkSpec spec;
  spec.devices = {Oscillator(0.1)};
  spec.devices[0].on_time = 1.0;
  spec.gains = Eigen::MatrixXd::Zero(1, 1);
  ClockedNetwork net(spec);
  net.AdvanceTo(0.999);
  EXPECT_EQ(net.ticks(0), 0);
  net.AdvanceTo(1.0 + 1e-9);
  EXPECT_EQ(net.ticks(0), 1);
}

TEST(ClockedNetwork, DivergingDeviceReportsTick) {
  ClockedNetworkSpec spec;
  spec.devices = {Oscillator(50.0)};  // f(50) = -7805 at tick 0
  spec.gains = Eigen::MatrixXd::Zero(1, 1);
  ClockedNetwork net(spec);
  net.AdvanceTo(0.01);
  EXPECT_EQ(net.outcome(0).status, RunStatus::kDiverged);
  EXPECT_EQ(net.outcome(0).diverged_step, 1);
  EXPECT_EQ(net.Signal(0, 0.01), 0.0);
}

}  // namespace
}  // namespace shoal::osc
