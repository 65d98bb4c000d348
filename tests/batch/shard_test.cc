#include "tools/batch/shard.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>

#include "common/error.h"

namespace shoal::batch {
namespace {

using ::testing::HasSubstr;

EnvLookup Env(std::map<std::string, std::string> vars) {
  return [vars](const std::string& name) -> std::optional<std::string> {
    auto it = vars.find(name);
    if (it == vars.end()) return std::nullopt;
    return it->second;
  };
}

TEST(Shard, ShardsPartitionTheRunIndices) {
  for (int n : {1, 2, 3, 7}) {
    for (size_t index = 0; index < 50; ++index) {
      int owners = 0;
      for (int k = 0; k < n; ++k) owners += Shard{k, n}.Contains(index) ? 1 : 0;
      EXPECT_EQ(owners, 1) << "index " << index << " n " << n;
    }
  }
}

TEST(Shard, ParsesExplicitKOverN) {
  const Shard s = ParseShard("2/5", Env({}));
  EXPECT_EQ(s.k, 2);
  EXPECT_EQ(s.n, 5);
}

TEST(Shard, AutoTakesTheSlurmArrayTaskRelativeToItsMinimum) {
  EXPECT_EQ(ParseShard("auto/4", Env({{"SLURM_ARRAY_TASK_ID", "3"}})).k, 3);
  EXPECT_EQ(
      ParseShard("auto/4", Env({{"SLURM_ARRAY_TASK_ID", "3"}, {"SLURM_ARRAY_TASK_MIN", "1"}})).k,
      2);
}

TEST(Shard, RejectsKOutsideRange) {
  try {
    ParseShard("4/4", Env({}));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--shard: '4/4': K must be an integer in [0, 3]"));
  }
}

TEST(Shard, AutoWithoutSlurmFailsWithAHint) {
  try {
    ParseShard("auto/4", Env({}));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("SLURM_ARRAY_TASK_ID"));
  }
}

TEST(Shard, AutoTaskBeyondNSuggestsTheArraySpec) {
  try {
    ParseShard("auto/4", Env({{"SLURM_ARRAY_TASK_ID", "4"}}));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--array=0-3"));
  }
}

TEST(Shard, RejectsMalformedText) {
  EXPECT_THROW(ParseShard("3", Env({})), InputError);
  EXPECT_THROW(ParseShard("a/b", Env({})), InputError);
  EXPECT_THROW(ParseShard("0/0", Env({})), InputError);
}

}  // namespace
}  // namespace shoal::batch
