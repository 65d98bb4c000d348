#include "render/ticks.h"

#include <gtest/gtest.h>

namespace shoal::render {
namespace {

TEST(Ticks, NiceStepIsOneTwoOrFiveTimesPowerOfTen) {
  EXPECT_DOUBLE_EQ(NiceStep(0, 1, 5), 0.2);
  EXPECT_DOUBLE_EQ(NiceStep(0, 1, 10), 0.1);
  EXPECT_DOUBLE_EQ(NiceStep(0, 7, 3), 2.0);
  EXPECT_DOUBLE_EQ(NiceStep(-0.03, 0.03, 6), 0.01);
  EXPECT_DOUBLE_EQ(NiceStep(0, 1000, 2), 500);
}

TEST(Ticks, LinearTicksAreMultiplesOfStepInsideRange) {
  const auto t = LinearTicks(-0.13, 0.52, 6);  // step 0.1: -0.1, 0, ..., 0.5
  ASSERT_EQ(t.size(), 7u);
  EXPECT_NEAR(t.front(), -0.1, 1e-12);
  EXPECT_NEAR(t.back(), 0.5, 1e-12);
  EXPECT_EQ(t[1], 0.0);  // exactly zero, not -1e-17
}

TEST(Ticks, LogTicksAreDecadesOrOneTwoFive) {
  const auto wide = LogTicks(1e-3, 10);
  ASSERT_EQ(wide.size(), 5u);
  EXPECT_NEAR(wide[0], 1e-3, 1e-15);
  EXPECT_NEAR(wide[4], 10, 1e-12);
  const auto narrow = LogTicks(1, 10);  // one decade: 1, 2, 5, 10
  ASSERT_EQ(narrow.size(), 4u);
  EXPECT_NEAR(narrow[1], 2, 1e-12);
  EXPECT_NEAR(narrow[2], 5, 1e-12);
}

TEST(Ticks, FormatUsesStepDecimalsAndSuperscriptsForTinyValues) {
  EXPECT_EQ(FormatTick(0.25, 0.05), "0.25");
  EXPECT_EQ(FormatTick(-0.5, 0.1), "−0.5");
  EXPECT_EQ(FormatTick(3, 1), "3");
  EXPECT_EQ(FormatTick(1e-4, 0), "10⁻⁴");
  EXPECT_EQ(FormatTick(2e-5, 0), "2×10⁻⁵");
  EXPECT_EQ(FormatTick(0.01, 0), "0.01");
}

}  // namespace
}  // namespace shoal::render
