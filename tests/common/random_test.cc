#include "common/random.h"

#include <gtest/gtest.h>

#include <cmath>

namespace shoal {
namespace {

TEST(Rng, SameSeedGivesSameSequence) {
  Rng a(42), b(42);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.NextU64(), b.NextU64());
}

TEST(Rng, UniformMomentsMatchTheUniformDistribution) {
  // Mean 1/2 and variance 1/12; with N = 1e6 the standard error of the mean is 2.9e-4.
  Rng rng(7);
  const int n = 1000000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.5, 5 * 2.9e-4);
  EXPECT_NEAR(var, 1.0 / 12.0, 2e-3);
}

TEST(Rng, NormalHasUnitVariance) {
  Rng rng(9);
  const int n = 400000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = rng.Normal();
    sum += z;
    sum2 += z * z;
  }
  EXPECT_NEAR(sum / n, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(sum2 / n, 1.0, 0.01);
}

TEST(StreamSeed, DistinctStreamsGiveDistinctSeeds) {
  EXPECT_NE(StreamSeed(1, {0}), StreamSeed(1, {1}));
  EXPECT_NE(StreamSeed(1, {0, 1}), StreamSeed(1, {1, 0}));
  EXPECT_NE(StreamSeed(1, {5}), StreamSeed(2, {5}));
  EXPECT_EQ(StreamSeed(3, {4, 5}), StreamSeed(3, {4, 5}));
}

}  // namespace
}  // namespace shoal
