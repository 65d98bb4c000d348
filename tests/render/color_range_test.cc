#include "render/color_range.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "common/error.h"

namespace shoal::render {
namespace {

// The exact percentile of the definition in color_range.h: the k-th smallest value,
// k = max(1, ceil(p / 100 n)).
double ExactPercentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const size_t k = std::max<size_t>(1, static_cast<size_t>(std::ceil(p / 100.0 * v.size())));
  return v[k - 1];
}

// One histogram bin is 1e-3 decade: a result at most that far above the exact percentile.
constexpr double kBinRatio = 1.0023052380778996;  // 10^(1/1000)

TEST(PooledPercentile, IsADataValueAtMostOneBinAboveTheExactPercentile) {
  for (unsigned seed : {1u, 2u, 3u, 4u, 5u}) {
    std::mt19937 rng(seed);
    std::lognormal_distribution<double> mag(0.0, 2.0);
    std::bernoulli_distribution negative(0.3);
    // Three spans of different sizes, pooled.
    std::vector<std::vector<double>> parts(3);
    std::vector<double> all;
    for (size_t s = 0; s < parts.size(); ++s) {
      for (int i = 0; i < 2000 + 1500 * static_cast<int>(s); ++i) {
        const double v = (negative(rng) ? -1 : 1) * mag(rng);
        parts[s].push_back(v);
        all.push_back(v);
      }
    }
    parts[1].push_back(std::numeric_limits<double>::quiet_NaN());  // ignored
    const std::vector<std::span<const double>> spans(parts.begin(), parts.end());
    for (double p : {1.0, 30.0, 50.0, 90.0, 99.5, 100.0}) {
      const double got = PooledPercentile(spans, p, PercentileOf::kValue);
      const double want = ExactPercentile(all, p);
      EXPECT_TRUE(std::find(all.begin(), all.end(), got) != all.end()) << "seed " << seed << " p " << p;
      EXPECT_GE(got, want) << "seed " << seed << " p " << p;
      // Same sign as the exact value; |got| within one bin of |want| (towards zero for negatives).
      if (want > 0) {
        EXPECT_LE(got, want * kBinRatio) << "seed " << seed << " p " << p;
      } else {
        EXPECT_LE(-got, -want) << "seed " << seed << " p " << p;
        EXPECT_GE(-got * kBinRatio, -want) << "seed " << seed << " p " << p;
      }
    }
    std::vector<double> mags(all.size());
    std::transform(all.begin(), all.end(), mags.begin(), [](double v) { return std::fabs(v); });
    for (double p : {50.0, 99.5}) {
      const double got = PooledPercentile(spans, p, PercentileOf::kMagnitude);
      const double want = ExactPercentile(mags, p);
      EXPECT_GE(got, want);
      EXPECT_LE(got, want * kBinRatio);
    }
    EXPECT_EQ(PooledPercentile(spans, 100, PercentileOf::kValue), *std::max_element(all.begin(), all.end()));
  }
}

TEST(PooledPercentile, NothingRankedGivesNaN) {
  const std::vector<double> v = {-1.0, 0.0, std::nan("")};
  EXPECT_TRUE(std::isnan(PooledPercentile({std::span<const double>(v)}, 50, PercentileOf::kPositive)));
}

// A potential slice of values in [-0.8, 0.8] V plus four electrode cells at +-400 V.
std::vector<double> PotentialWithSingularCells() {
  std::vector<double> v;
  for (int i = 0; i < 5000; ++i) v.push_back(0.8 * std::sin(0.01 * i));
  v[100] = 400;
  v[101] = 390;
  v[3000] = -400;
  v[3001] = -380;
  return v;
}

TEST(CommonColorScale, ElectrodeCellsDoNotSetThePotentialRange) {
  const std::vector<double> a = PotentialWithSingularCells();
  const std::vector<double> b(a.begin(), a.begin() + 2000);  // a second, smaller map
  const std::vector<std::span<const double>> maps = {a, b};
  const ColorScale robust = CommonColorScale(maps, Quantity::kPotential);
  // Symlog, symmetric about 0, top = 0.8 rounded up to a 1-2-5 value; linthresh 3 decades down.
  EXPECT_EQ(robust.kind(), ScaleKind::kSymLog);
  EXPECT_DOUBLE_EQ(robust.vmax(), 1.0);
  EXPECT_DOUBLE_EQ(robust.vmin(), -1.0);
  EXPECT_DOUBLE_EQ(robust.linthresh(), 1e-3);
  // Percentile 100 is the plain fit over all values: the electrode cells set the range.
  CommonRangeOptions all;
  all.percentile = 100;
  const ColorScale fit = CommonColorScale(maps, Quantity::kPotential, all);
  EXPECT_DOUBLE_EQ(fit.vmax(), 500.0);
  EXPECT_DOUBLE_EQ(fit.vmax(), ColorScale::Fit(ScaleKind::kSymLog, a, true).vmax());
}

TEST(CommonColorScale, OneRangeCoversEveryMap) {
  // Two |E| maps, one ten times stronger: the common log scale tops at the stronger one's top.
  std::vector<double> weak(1000), strong(1000);
  for (int i = 0; i < 1000; ++i) {
    weak[static_cast<size_t>(i)] = 0.3 * (i + 1) / 1000.0;
    strong[static_cast<size_t>(i)] = 3.0 * (i + 1) / 1000.0;
  }
  const ColorScale s = CommonColorScale({std::span<const double>(weak), std::span<const double>(strong)},
                                        Quantity::kFieldMagnitude);
  EXPECT_EQ(s.kind(), ScaleKind::kLog);
  // 99.5 % of the 2000 pooled values are <= 2.97 V/m: rounded up to 5, 3 decades shown.
  EXPECT_DOUBLE_EQ(s.vmax(), 5.0);
  EXPECT_DOUBLE_EQ(s.vmin(), 5e-3);
}

TEST(CommonColorScale, LinearAsymmetricRangeClipsBothEnds) {
  std::vector<double> v;
  for (int i = 0; i <= 1000; ++i) v.push_back(2.0 + 0.001 * i);  // 2 .. 3
  v.push_back(-100);  // one outlier at each end
  v.push_back(100);
  CommonRangeOptions o;
  o.scale = ScaleKind::kLinear;
  o.symmetric = false;
  const ColorScale s = CommonColorScale({std::span<const double>(v)}, Quantity::kFieldMagnitude, o);
  EXPECT_DOUBLE_EQ(s.vmin(), 2.0);
  EXPECT_DOUBLE_EQ(s.vmax(), 3.0);
}

TEST(CommonColorScale, BadPercentileIsAnInputError) {
  const std::vector<double> v = {1, 2, 3};
  CommonRangeOptions o;
  o.percentile = 0;
  try {
    CommonColorScale({std::span<const double>(v)}, Quantity::kPotential, o);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("percentile = 0; must be in (0, 100]"));
  }
}

}  // namespace
}  // namespace shoal::render
