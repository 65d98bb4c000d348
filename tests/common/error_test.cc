#include "common/error.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace shoal {
namespace {

TEST(InputError, MessageStartsWithFileLineColumn) {
  const InputError e(SourceLocation{"scenes/mirror.toml", 42, 7}, "conductivity = -2 S/m");
  EXPECT_THAT(e.what(), testing::StartsWith("scenes/mirror.toml:42:7: conductivity"));
}

TEST(InputError, LocationWithoutColumnOmitsIt) {
  EXPECT_EQ(SourceLocation({"--alpha", 0, 0}).ToString(), "--alpha");
  EXPECT_EQ(SourceLocation({"a.toml", 3, 0}).ToString(), "a.toml:3");
}

TEST(ShoalCheckDeathTest, FailedCheckAbortsWithFileAndValues) {
  EXPECT_DEATH({ SHOAL_CHECK(1 + 1 == 3) << "value=" << 2; }, "error_test.cc:.*value=2");
}

}  // namespace
}  // namespace shoal
