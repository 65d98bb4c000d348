// Bad input names the parameter, the value and the allowed range.
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.h"
#include "oscillators/bifurcation.h"
#include "oscillators/clocked_network.h"
#include "oscillators/network.h"
#include "oscillators/validation.h"

namespace shoal::osc {
namespace {

using ::testing::HasSubstr;

std::string MessageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(Validation, NetworkAlphaNotFinite) {
  NetworkSpec s;
  s.alpha = NAN;
  EXPECT_THAT(MessageOf([&] { s.Validate(); }), HasSubstr("network.alpha = nan; must be finite"));
  std::string why;
  EXPECT_FALSE(s.IsValid(&why));
  EXPECT_THAT(why, HasSubstr("alpha"));
}

TEST(Validation, PerDipoleGainsOfWrongSize) {
  NetworkSpec s;
  s.num_devices = 3;
  s.coupling = CouplingKind::kPerDipole;
  s.gains = {0.1, 0.2};
  EXPECT_THAT(MessageOf([&] { NetworkModel m(s); }),
              HasSubstr("network.gains.size() = 2; must be num_devices = 3"));
}

TEST(Validation, NumDevicesBelowOne) {
  NetworkSpec s;
  s.num_devices = 0;
  EXPECT_THAT(MessageOf([&] { s.Validate("scene.swarm"); }),
              HasSubstr("scene.swarm.num_devices = 0; must be an integer in [1, 1000000]"));
}

TEST(Validation, MirrorNegativeDelay) {
  NetworkSpec s;
  s.coupling = CouplingKind::kPerDipole;
  s.gains = {0.1};
  s.mirror.enabled = true;
  s.mirror.delay = -1;
  EXPECT_THAT(MessageOf([&] { s.Validate(); }), HasSubstr("network.mirror.delay = -1"));
}

TEST(Validation, ClockPeriodMustBePositive) {
  ClockedNetworkSpec s;
  s.devices.resize(2);
  s.devices[1].clock.period = -2e-3;
  s.gains = Eigen::Matrix2d::Zero();
  EXPECT_THAT(MessageOf([&] { ClockedNetwork n(s); }),
              HasSubstr("clocked.devices[1].clock.period = -0.002; must be finite and > 0"));
}

TEST(Validation, BifurcationNumValuesAndNonIntegerM) {
  BifurcationSpec b;
  b.num_values = 0;
  EXPECT_THAT(MessageOf([&] { b.Validate(); }), HasSubstr("bifurcation.num_values = 0"));
  b.num_values = 3;
  b.parameter = SweepParameter::kM;
  b.from = 2;
  b.to = 3;  // 2, 2.5, 3: 2.5 is not a device count
  EXPECT_THAT(MessageOf([&] { b.Validate(); }), HasSubstr("m = 2.5; must be an integer >= 1"));
}

TEST(Validation, UnknownEnumNameListsAllowedNames) {
  EXPECT_THAT(MessageOf([] { ParseSweepParameter("beta"); }),
              HasSubstr("parameter = 'beta'; must be one of: alpha, k2, k3, k4, e, m, gamma"));
  EXPECT_THAT(MessageOf([] { ParseUpdateKind("parallel"); }), HasSubstr("sync, async-sequential"));
}

TEST(Validation, GenericIsValidReportsTheMessage) {
  DacMapping dac;
  dac.bits = 40;
  std::string why;
  EXPECT_FALSE(IsValid(dac, &why, "hardware.dac"));
  EXPECT_THAT(why, HasSubstr("hardware.dac.bits = 40; must be an integer in [2, 24]"));
  EXPECT_TRUE(IsValid(DacMapping{}));
}

}  // namespace
}  // namespace shoal::osc
