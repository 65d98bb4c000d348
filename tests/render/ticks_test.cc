#include "render/ticks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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


TEST(Ticks, RangesWiderThanTheLargestDoubleGetFiniteRoundTicks) {
  // hi - lo overflows to inf for these ranges; the ticks must still be finite round values.
  constexpr double kMax = std::numeric_limits<double>::max();
  EXPECT_DOUBLE_EQ(NiceStep(-1e308, 1e308, 4), 5e307);
  EXPECT_DOUBLE_EQ(NiceStep(-kMax, kMax, 1), 1e308);  // 2e308 would overflow: largest decade
  const auto t = LinearTicks(-kMax, kMax, 1);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0], -1e308);
  EXPECT_EQ(t[1], 0.0);
  EXPECT_EQ(t[2], 1e308);
  for (double v : LinearTicks(-1e308, 1e308, 6)) EXPECT_TRUE(std::isfinite(v));
}

TEST(Ticks, RangeOfAFewUlpEndsWithFewTicks) {
  // |lo / step| > 2^53: k + 1 == k in doubles; the tick loop must still end.
  const double lo = 1e300, hi = std::nextafter(std::nextafter(lo, 2e300), 2e300);
  const auto t = LinearTicks(lo, hi, 5);
  EXPECT_LE(t.size(), 3u);
  for (size_t i = 1; i < t.size(); ++i) EXPECT_GT(t[i], t[i - 1]);
}

TEST(Ticks, LargeValuesGetAsManyDigitsAsTheStepNeeds) {
  // 123456.02 and 123456.04 must not both read "1.23×10⁵".
  EXPECT_EQ(FormatTick(123456.02, 0.02), "1.2345602×10⁵");
  EXPECT_EQ(FormatTick(123456.04, 0.02), "1.2345604×10⁵");
  EXPECT_EQ(FormatTick(2e5, 1e5), "2×10⁵");
  EXPECT_EQ(FormatTick(1e308, 1e308), "10³⁰⁸");
  EXPECT_EQ(FormatTick(-1e308, 5e307), "−10³⁰⁸");
}

}  // namespace
}  // namespace shoal::render
