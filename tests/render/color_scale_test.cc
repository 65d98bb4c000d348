#include "render/color_scale.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/error.h"

namespace shoal::render {
namespace {

constexpr double kTol = 1e-12;  // closed forms evaluated in double

TEST(ColorScale, LinearMapsRangeAffinely) {
  const ColorScale s(ScaleKind::kLinear, -2, 6);
  EXPECT_NEAR(s.Normalize(-2), 0, kTol);
  EXPECT_NEAR(s.Normalize(0), 0.25, kTol);
  EXPECT_NEAR(s.Normalize(6), 1, kTol);
  EXPECT_NEAR(s.Normalize(100), 1, kTol);  // clamped
  EXPECT_NEAR(s.Value(0.5), 2, kTol);
}

TEST(ColorScale, LogMapsDecadesEvenly) {
  const ColorScale s(ScaleKind::kLog, 1e-3, 1e1);
  EXPECT_NEAR(s.Normalize(1e-2), 0.25, kTol);
  EXPECT_NEAR(s.Normalize(1.0), 0.75, kTol);
  EXPECT_NEAR(s.Normalize(-5.0), 0.0, kTol);  // non-positive values clamp to vmin
}

TEST(ColorScale, SymLogIsOddAndLogarithmicAboveThreshold) {
  const double c = 1e-3;
  const ColorScale s(ScaleKind::kSymLog, -1, 1, c);
  EXPECT_NEAR(s.Normalize(0), 0.5, kTol);
  EXPECT_NEAR(s.Normalize(0.1) - 0.5, 0.5 - s.Normalize(-0.1), kTol);
  // Closed form: t = 0.5 + 0.5 log10(1 + v/c) / log10(1 + 1/c).
  const double v = 0.02;
  EXPECT_NEAR(s.Normalize(v), 0.5 + 0.5 * std::log10(1 + v / c) / std::log10(1 + 1 / c), kTol);
  EXPECT_NEAR(s.Value(s.Normalize(v)), v, 1e-12);
}

TEST(ColorScale, FitRoundsRangesOutwardToRoundValues) {
  const std::vector<double> v = {-0.37, 0.0, 0.81};
  const ColorScale lin = ColorScale::Fit(ScaleKind::kLinear, v, false);
  EXPECT_NEAR(lin.vmin(), -0.4, 1e-12);
  EXPECT_NEAR(lin.vmax(), 1.0, 1e-12);
  const ColorScale sym = ColorScale::Fit(ScaleKind::kLinear, v, true);
  EXPECT_NEAR(sym.vmin(), -sym.vmax(), 1e-12);
  const ColorScale sl = ColorScale::Fit(ScaleKind::kSymLog, v, true, 3);
  EXPECT_NEAR(sl.vmax(), 1.0, 1e-12);  // 0.81 rounded up to 1 x 10^0
  EXPECT_NEAR(sl.linthresh(), 1e-3, 1e-15);
  const std::vector<double> mag = {1e-6, 0.03, 3.7};
  const ColorScale lg = ColorScale::Fit(ScaleKind::kLog, mag, false, 3);
  EXPECT_NEAR(lg.vmax(), 5.0, 1e-12);
  EXPECT_NEAR(lg.vmin(), 5e-3, 1e-15);
}

TEST(ColorScale, IsolineLevelsAreRoundAndInsideRange) {
  const ColorScale s(ScaleKind::kLinear, 0, 1);
  const auto levels = s.IsolineLevels(10);
  ASSERT_EQ(levels.size(), 9u);  // 0.1 ... 0.9
  for (size_t i = 0; i < levels.size(); ++i) EXPECT_NEAR(levels[i], 0.1 * (i + 1), 1e-12);
  const ColorScale sl(ScaleKind::kSymLog, -1, 1, 0.01);
  const auto sym = sl.IsolineLevels();
  EXPECT_NE(std::find(sym.begin(), sym.end(), 0.0), sym.end());
  for (double v : sym) {
    if (v == 0) continue;
    const double m = std::fabs(v) / std::pow(10.0, std::floor(std::log10(std::fabs(v)) + 1e-9));
    EXPECT_TRUE(std::fabs(m - 1) < 1e-9 || std::fabs(m - 2) < 1e-9 || std::fabs(m - 5) < 1e-9) << v;
  }
}

TEST(ColorScale, InvalidRangesAreRejected) {
  EXPECT_THROW(ColorScale(ScaleKind::kLinear, 1, 1), InputError);
  EXPECT_THROW(ColorScale(ScaleKind::kLinear, 0, NAN), InputError);
  try {
    ColorScale(ScaleKind::kLog, 0, 1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("vmin = 0; must be > 0"));
  }
  EXPECT_THROW(ColorScale(ScaleKind::kSymLog, -1, 1, 0), InputError);
  EXPECT_THROW(ParseScaleKind("sqrt"), InputError);
}

}  // namespace
}  // namespace shoal::render
