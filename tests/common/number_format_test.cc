#include "common/number_format.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>

namespace shoal {
namespace {

TEST(FormatShortest, PrintsTheShortestDecimalOfCommonStepSizes) {
  EXPECT_EQ(FormatShortest(0.0006), "0.0006");
  EXPECT_EQ(FormatShortest(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(FormatShortest(0.01), "0.01");
  EXPECT_EQ(FormatShortest(2.0), "2");
  EXPECT_EQ(FormatShortest(-1.5e-7), "-1.5e-07");
  EXPECT_EQ(FormatShortest(1e-5), "1e-05");
  EXPECT_EQ(FormatShortest(123456.5), "123456.5");
  EXPECT_EQ(FormatShortest(1e16), "1e+16");
  EXPECT_EQ(FormatShortest(0.0), "0");
}

TEST(FormatShortest, EveryPrintedValueParsesBackToTheSameDouble) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> exponent(-300, 300);
  for (int k = 0; k < 20000; ++k) {
    const double v = std::pow(10.0, exponent(rng)) * (k % 2 ? -1 : 1) * (1 + (rng() % 997) / 1e3);
    const std::string s = FormatShortest(v);
    EXPECT_EQ(std::strtod(s.c_str(), nullptr), v) << s;
  }
}

TEST(FormatShortest, NamesNonFiniteValues) {
  EXPECT_EQ(FormatShortest(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(FormatShortest(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(FormatShortest(-std::numeric_limits<double>::infinity()), "-inf");
}

}  // namespace
}  // namespace shoal
