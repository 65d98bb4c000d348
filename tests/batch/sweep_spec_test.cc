#include "tools/batch/sweep_spec.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tests/batch/test_util.h"

namespace shoal::batch {
namespace {

using ::testing::HasSubstr;
using testing::ParseToml;

// Relative tolerance of range values against decimal literals: one exp/log round trip
// costs a few ulp (2.2e-16 each).
constexpr double kRangeRelTol = 1e-15;

const std::string kBase = R"(
[simulation]
seed = 5
[tank]
water_conductivity = 0.05
[field]
dimension = 2
[[auv]]
name = "A2"
position = [0.2, -0.1, 0.05]
[[device]]
name = "D1"
[device.oscillator]
k2 = -0.05
)";

SweepSpec Parse(const std::string& sweep) {
  return ParseSweepSpec(ParseToml(kBase + sweep), "sweep.toml");
}

std::string ErrorOf(const std::string& sweep) {
  try {
    Parse(sweep);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(SweepRange, LinearIncludesEndpointsWithEvenSteps) {
  const std::vector<double> v = LinearRange(0.1, 1.0, 10);
  ASSERT_EQ(v.size(), 10u);
  for (int i = 0; i < 10; ++i) EXPECT_NEAR(v[i], 0.1 * (i + 1), kRangeRelTol * 1.0) << i;
  EXPECT_EQ(v.back(), 1.0);
}

TEST(SweepRange, LogGivesDecades) {
  const std::vector<double> v = LogRange(1e-3, 10.0, 5);
  const double expected[] = {1e-3, 1e-2, 1e-1, 1.0, 10.0};
  ASSERT_EQ(v.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(v[i], expected[i], kRangeRelTol * expected[i] * 4) << i;
  EXPECT_EQ(v.front(), 1e-3);
  EXPECT_EQ(v.back(), 10.0);
}

TEST(SweepSpec, ValuesListKeepsOrderAndConvertsIntegersForRealKeys) {
  const SweepSpec spec = Parse(R"(
[[sweep.parameter]]
path = "device.D1.oscillator.k2"
values = [-0.3, 0, 0.2]
)");
  ASSERT_EQ(spec.parameters.size(), 1u);
  const auto& v = spec.parameters[0].values;
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(std::get<double>(v[0]), -0.3);
  EXPECT_EQ(std::get<double>(v[1]), 0.0);
  EXPECT_EQ(std::get<double>(v[2]), 0.2);
  EXPECT_EQ(spec.num_points(), 3u);
}

TEST(SweepSpec, ProductMultipliesAndReplicatesMultiplyAgain) {
  const SweepSpec spec = Parse(R"(
[sweep]
replicates = 4
[[sweep.parameter]]
path = "tank.water_conductivity"
log = { start = 0.005, stop = 5.0, count = 4 }
[[sweep.parameter]]
path = "auv.A2.position.x"
linear = { start = 0.1, stop = 0.2, count = 3 }
)");
  EXPECT_EQ(spec.num_combinations(), 12u);
  EXPECT_EQ(spec.num_points(), 48u);
  EXPECT_NEAR(std::get<double>(spec.parameters[0].values[1]), 0.05, 0.05 * kRangeRelTol * 4);
}

TEST(SweepSpec, ZipRejectsUnequalLengthsAtTheParameter) {
  const std::string e = ErrorOf(R"(
[sweep]
mode = "zip"
[[sweep.parameter]]
path = "tank.water_conductivity"
values = [0.01, 0.02]
[[sweep.parameter]]
path = "device.D1.oscillator.k2"
values = [0.1, 0.2, 0.3]
)");
  // The second parameter's path is on line 22 of kBase + this text.
  EXPECT_THAT(e, HasSubstr("sweep.toml:22:8:"));
  EXPECT_THAT(e, HasSubstr("zip mode needs equal lengths"));
}

TEST(SweepSpec, TypoInPathFailsWithSuggestion) {
  const std::string e = ErrorOf(R"(
[[sweep.parameter]]
path = "tank.water_conductivty"
values = [0.01]
)");
  EXPECT_THAT(e, HasSubstr("sweep.toml:17:8:"));
  EXPECT_THAT(e, HasSubstr("did you mean 'water_conductivity'?"));
}

TEST(SweepSpec, UnknownParameterKeySuggestsAllowedKey) {
  const std::string e = ErrorOf(R"(
[[sweep.parameter]]
path = "tank.water_conductivity"
valeus = [0.01]
)");
  EXPECT_THAT(e, HasSubstr("sweep.toml:18:1:"));
  EXPECT_THAT(e, HasSubstr("unknown key 'valeus' (did you mean 'values'?)"));
}

TEST(SweepSpec, LogRangeRejectsNonPositiveStartAtItsLocation) {
  const std::string e = ErrorOf(R"(
[[sweep.parameter]]
path = "tank.water_conductivity"
log = { start = 0.0, stop = 5.0, count = 3 }
)");
  EXPECT_THAT(e, HasSubstr("sweep.toml:18:"));
  EXPECT_THAT(e, HasSubstr("both must be > 0"));
}

TEST(SweepSpec, RangeCountMustBeAPositiveInteger) {
  EXPECT_THAT(ErrorOf(R"(
[[sweep.parameter]]
path = "tank.water_conductivity"
linear = { start = 0.01, stop = 0.1, count = 0 }
)"),
              HasSubstr("count = 0; must be in [1, 1000000]"));
}

TEST(SweepSpec, IntegerKeyNeedsWholeLinearSteps) {
  EXPECT_THAT(ErrorOf(R"(
[[sweep.parameter]]
path = "field.dimension"
linear = { start = 2, stop = 3, count = 3 }
)"),
              HasSubstr("'field.dimension' is an integer key but value #1 is 2.5"));
}

TEST(SweepSpec, IntegerKeyLogRangeRoundsToPowers) {
  const std::string base = R"(
[swarm]
count = 2
[sweep]
[[sweep.parameter]]
path = "swarm.count"
log = { start = 2, stop = 16, count = 4 }
)";
  const SweepSpec spec = ParseSweepSpec(ParseToml(base), "sweep.toml");
  const int64_t expected[] = {2, 4, 8, 16};
  for (int i = 0; i < 4; ++i)
    EXPECT_EQ(std::get<int64_t>(spec.parameters[0].values[i]), expected[i]);
}

TEST(SweepSpec, ValuesMustMatchTheKeyType) {
  EXPECT_THAT(ErrorOf(R"(
[[sweep.parameter]]
path = "field.dimension"
values = [2, 3.5]
)"),
              HasSubstr("holds an integer in the scene; value 3.5 is not an integer"));
}

TEST(SweepSpec, SeedDefaultsToTheScenesSeedKey) {
  const SweepSpec spec = Parse(R"(
[sweep]
replicates = 3
)");
  ASSERT_TRUE(spec.seed_path.has_value());
  EXPECT_EQ(spec.seed_path->text, "simulation.seed");
  EXPECT_EQ(spec.base_seed, 5u);
  EXPECT_EQ(spec.num_points(), 3u);
}

TEST(SweepSpec, SweepingTheSeedKeyIsRejected) {
  EXPECT_THAT(ErrorOf(R"(
[[sweep.parameter]]
path = "simulation.seed"
values = [1, 2]
)"),
              HasSubstr("receives each run's seed"));
}

TEST(SweepSpec, EmptySweepIsRejected) {
  EXPECT_THAT(ErrorOf("[sweep]\nmode = \"product\"\n"), HasSubstr("[sweep] varies nothing"));
}

TEST(SweepSpec, MissingSweepSectionIsRejected) {
  EXPECT_THAT(ErrorOf(""), HasSubstr("no [sweep] section"));
}

TEST(SweepSpec, PlotXMustBeASweptPath) {
  EXPECT_THAT(ErrorOf(R"(
[[sweep.parameter]]
path = "tank.water_conductivity"
values = [0.01, 0.02]
[sweep.plot]
x = "tank.water_conductivty"
y = "D1.ratio"
)"),
              HasSubstr("is not a swept path (did you mean 'tank.water_conductivity'?)"));
}

TEST(SweepSpec, TooManyPointsFailEarly) {
  EXPECT_THAT(ErrorOf(R"(
[sweep]
replicates = 1000
[[sweep.parameter]]
path = "tank.water_conductivity"
linear = { start = 0.01, stop = 0.1, count = 2000 }
)"),
              HasSubstr("describes 2000000 runs"));
}

}  // namespace
}  // namespace shoal::batch
