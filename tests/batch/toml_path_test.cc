#include "tools/batch/toml_path.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/batch/test_util.h"

namespace shoal::batch {
namespace {

using ::testing::HasSubstr;
using testing::ParseToml;

const char* const kScene = R"(
[tank]
water_conductivity = 0.05
size = [0.6, 0.3, 0.3]

[[auv]]
name = "A1"
position = [0.0, 0.0, 0.0]

[[auv]]
name = "A2"
position = [0.2, -0.1, 0.05]

[[device]]
name = "D1"
[device.oscillator]
alpha = 3.1
k2 = -0.05
)";

const SourceLocation kWhere{"sweep.toml", 7, 8};

TEST(TomlPath, ResolvesNestedTableKeys) {
  const toml::table scene = ParseToml(kScene);
  const TomlPath path = ResolveTomlPath(scene, "tank.water_conductivity", kWhere);
  ASSERT_EQ(path.steps.size(), 2u);
  EXPECT_EQ(path.target_type, toml::node_type::floating_point);
  EXPECT_DOUBLE_EQ(*NodeAtPath(scene, path)->value<double>(), 0.05);
}

TEST(TomlPath, AddressesArrayOfTablesEntriesByName) {
  const toml::table scene = ParseToml(kScene);
  const TomlPath path = ResolveTomlPath(scene, "auv.A2.position.x", kWhere);
  ASSERT_EQ(path.steps.size(), 4u);
  EXPECT_TRUE(path.steps[1].is_index);
  EXPECT_EQ(path.steps[1].index, 1u);  // A2 is the second [[auv]]
  EXPECT_DOUBLE_EQ(*NodeAtPath(scene, path)->value<double>(), 0.2);
}

TEST(TomlPath, VectorComponentsAreXYZOrIndices) {
  const toml::table scene = ParseToml(kScene);
  EXPECT_DOUBLE_EQ(
      *NodeAtPath(scene, ResolveTomlPath(scene, "auv.A2.position.y", kWhere))->value<double>(),
      -0.1);
  EXPECT_DOUBLE_EQ(
      *NodeAtPath(scene, ResolveTomlPath(scene, "auv.1.position.2", kWhere))->value<double>(),
      0.05);
}

TEST(TomlPath, TypoNamesLocationAndSuggestsNearestKey) {
  const toml::table scene = ParseToml(kScene);
  try {
    ResolveTomlPath(scene, "device.D1.oscilator.k2", kWhere);
    FAIL() << "typo accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("sweep.toml:7:8:"));
    EXPECT_THAT(e.what(), HasSubstr("no key 'oscilator' in 'device.D1'"));
    EXPECT_THAT(e.what(), HasSubstr("did you mean 'oscillator'?"));
  }
}

TEST(TomlPath, UnknownEntryNameSuggestsExistingName) {
  const toml::table scene = ParseToml(kScene);
  try {
    ResolveTomlPath(scene, "auv.A3.position.x", kWhere);
    FAIL() << "unknown name accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no entry of 'auv' is named 'A3'"));
    EXPECT_THAT(e.what(), HasSubstr("did you mean 'A1'?"));
  }
}

TEST(TomlPath, RejectsPathsEndingOnTables) {
  const toml::table scene = ParseToml(kScene);
  EXPECT_THROW(ResolveTomlPath(scene, "device.D1.oscillator", kWhere), InputError);
  EXPECT_THROW(ResolveTomlPath(scene, "tank.size", kWhere), InputError);
}

TEST(TomlPath, RejectsIndexOutOfRange) {
  const toml::table scene = ParseToml(kScene);
  try {
    ResolveTomlPath(scene, "auv.2.position.x", kWhere);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("index 2 is out of range: 'auv' has 2 entries"));
  }
}

TEST(TomlPath, AssignReplacesOnlyTheNamedValue) {
  toml::table scene = ParseToml(kScene);
  const TomlPath path = ResolveTomlPath(scene, "auv.A2.position.x", kWhere);
  AssignAtPath(scene, path, 0.25);
  EXPECT_DOUBLE_EQ(*scene["auv"][1]["position"][0].value<double>(), 0.25);
  EXPECT_DOUBLE_EQ(*scene["auv"][1]["position"][1].value<double>(), -0.1);
  EXPECT_DOUBLE_EQ(*scene["auv"][0]["position"][0].value<double>(), 0.0);
}

TEST(TomlPath, NearestNameIgnoresFarCandidates) {
  EXPECT_EQ(NearestName("conductivty", {"conductivity", "size"}), "conductivity");
  EXPECT_EQ(NearestName("xyz", {"conductivity", "alpha"}), "");
}

}  // namespace
}  // namespace shoal::batch
