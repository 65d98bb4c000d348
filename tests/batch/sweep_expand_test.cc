#include "tools/batch/sweep_expand.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>

#include "tests/batch/test_util.h"
#include "tools/batch/hash.h"

namespace shoal::batch {
namespace {

using testing::ParseToml;

const std::string kBase = R"(
[simulation]
seed = 5
[tank]
water_conductivity = 0.05
[[auv]]
name = "A1"
position = [0.0, 0.0, 0.0]
[[auv]]
name = "A2"
position = [0.2, -0.1, 0.05]
)";

SweepSpec Parse(const std::string& text) { return ParseSweepSpec(ParseToml(text), "sweep.toml"); }

TEST(SweepExpand, ProductVariesFirstParameterSlowestAndReplicatesFastest) {
  const SweepSpec spec = Parse(kBase + R"(
[sweep]
replicates = 2
[[sweep.parameter]]
path = "tank.water_conductivity"
values = [0.01, 0.02]
[[sweep.parameter]]
path = "auv.A2.position.x"
values = [0.1, 0.2, 0.3]
)");
  const auto points = ExpandSweep(spec);
  ASSERT_EQ(points.size(), 12u);
  // Hand-enumerated nested loops: conductivity outer, x inner, replicate innermost.
  const double sigma[] = {0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.02, 0.02, 0.02, 0.02, 0.02, 0.02};
  const double x[] = {0.1, 0.1, 0.2, 0.2, 0.3, 0.3, 0.1, 0.1, 0.2, 0.2, 0.3, 0.3};
  for (size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(points[i].index, i);
    EXPECT_EQ(std::get<double>(points[i].values[0]), sigma[i]) << i;
    EXPECT_EQ(std::get<double>(points[i].values[1]), x[i]) << i;
    EXPECT_EQ(points[i].replicate, static_cast<int>(i % 2)) << i;
    EXPECT_EQ(points[i].combination, i / 2) << i;
  }
}

TEST(SweepExpand, ZipPairsTheIthValues) {
  const auto points = ExpandSweep(Parse(kBase + R"(
[sweep]
mode = "zip"
[[sweep.parameter]]
path = "tank.water_conductivity"
values = [0.01, 0.02, 0.03]
[[sweep.parameter]]
path = "auv.A2.position.x"
values = [0.1, 0.2, 0.3]
)"));
  ASSERT_EQ(points.size(), 3u);
  EXPECT_EQ(std::get<double>(points[2].values[0]), 0.03);
  EXPECT_EQ(std::get<double>(points[2].values[1]), 0.3);
}

TEST(SweepExpand, SeedsDependOnCombinationAndReplicateOnly) {
  // Two sweeps whose other parameter differs: same (combination, replicate) -> same seed.
  const auto a = ExpandSweep(Parse(kBase + R"(
[sweep]
replicates = 3
[[sweep.parameter]]
path = "tank.water_conductivity"
values = [0.01, 0.02]
)"));
  const auto b = ExpandSweep(Parse(kBase + R"(
[sweep]
replicates = 3
[[sweep.parameter]]
path = "tank.water_conductivity"
values = [0.5, 0.7]
)"));
  std::set<int64_t> distinct;
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_TRUE(a[i].seed && b[i].seed);
    EXPECT_EQ(*a[i].seed, *b[i].seed);
    EXPECT_GE(*a[i].seed, 0);  // a valid TOML integer and scene seed
    distinct.insert(*a[i].seed);
  }
  EXPECT_EQ(distinct.size(), a.size());
}

TEST(SweepExpand, ExplicitSeedsAreUsedVerbatim) {
  const auto points = ExpandSweep(Parse(kBase + R"(
[sweep]
seeds = [11, 12]
[[sweep.parameter]]
path = "tank.water_conductivity"
values = [0.01, 0.02]
)"));
  ASSERT_EQ(points.size(), 4u);
  EXPECT_EQ(*points[0].seed, 11);
  EXPECT_EQ(*points[1].seed, 12);
  EXPECT_EQ(*points[2].seed, 11);
  EXPECT_EQ(*points[3].seed, 12);
}

TEST(SweepExpand, PointSceneDropsSweepAndCarriesValuesAndSeed) {
  const toml::table scene = ParseToml(kBase + R"(
[sweep]
seeds = [42]
[[sweep.parameter]]
path = "auv.A2.position.y"
values = [0.125]
)");
  const SweepSpec spec = ParseSweepSpec(scene, "sweep.toml");
  const auto points = ExpandSweep(spec);
  const toml::table generated = ParseToml(PointScene(scene, spec, points[0]));
  EXPECT_FALSE(generated.contains("sweep"));
  EXPECT_EQ(*generated["auv"][1]["position"][1].value<double>(), 0.125);
  EXPECT_EQ(*generated["auv"][1]["position"][0].value<double>(), 0.2);
  EXPECT_EQ(*generated["simulation"]["seed"].value<int64_t>(), 42);
  EXPECT_EQ(*generated["tank"]["water_conductivity"].value<double>(), 0.05);
}

TEST(SweepExpand, SeedKeyIsCreatedWhenTheSceneLeavesItOut) {
  const toml::table scene = ParseToml(R"(
[tank]
water_conductivity = 0.05
[sweep]
seeds = [7, 8]
)");
  const SweepSpec spec = ParseSweepSpec(scene, "sweep.toml");
  const toml::table generated = ParseToml(PointScene(scene, spec, ExpandSweep(spec)[0]));
  EXPECT_EQ(*generated["simulation"]["seed"].value<int64_t>(), 7);
}

TEST(SweepExpand, PointScenesAreReproducibleAndDistinct) {
  const toml::table scene = ParseToml(kBase + R"(
[[sweep.parameter]]
path = "tank.water_conductivity"
values = [0.01, 0.02]
)");
  const SweepSpec spec = ParseSweepSpec(scene, "sweep.toml");
  const auto points = ExpandSweep(spec);
  EXPECT_EQ(PointScene(scene, spec, points[0]), PointScene(ParseToml(kBase + R"(
[[sweep.parameter]]
path = "tank.water_conductivity"
values = [0.01, 0.02]
)"),
                                                           spec, points[0]));
  EXPECT_NE(Fnv1a64(PointScene(scene, spec, points[0])),
            Fnv1a64(PointScene(scene, spec, points[1])));
}

TEST(Hash, Fnv1a64MatchesPublishedTestVectors) {
  // Test vectors from the FNV reference (Fowler/Noll/Vo, isthe.com/chongo/tech/comp/fnv).
  EXPECT_EQ(Fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(Fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(Fnv1a64("foobar"), 0x85944171f73967e8ull);
  EXPECT_EQ(HexDigest(0xaf63dc4c8601ec8cull), "af63dc4c8601ec8c");
}

}  // namespace
}  // namespace shoal::batch
