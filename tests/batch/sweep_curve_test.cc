#include "tools/batch/sweep_curve.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace shoal::batch {
namespace {

using ::testing::HasSubstr;

// Mean and sample standard deviation of small hand-picked sets are exact in binary up to
// rounding of the final sqrt and division.
constexpr double kTol = 1e-15;

ResultsTable Table() {
  ResultsTable t;
  t.columns = {"index", "m", "status", "D1.ratio"};
  t.rows = {{"0", "5", "complete", "1"},  {"1", "5", "complete", "3"},
            {"2", "10", "complete", "2"}, {"3", "10", "failed", ""},
            {"4", "10", "complete", "x"}, {"5", "2", "complete", "-0.5"}};
  return t;
}

TEST(SweepCurve, GroupsReplicatesIntoMeanAndSampleStd) {
  const auto curves = SweepCurves(Table(), "m", "D1.ratio", {}, SourceLocation{"s.toml", 3, 1});
  ASSERT_EQ(curves.size(), 1u);
  EXPECT_EQ(curves[0].label, "D1.ratio");
  const auto& curve = curves[0].points;
  ASSERT_EQ(curve.size(), 3u);
  EXPECT_EQ(curve[0].x, 2.0);
  EXPECT_EQ(curve[0].count, 1u);
  EXPECT_EQ(curve[0].stddev, 0.0);
  EXPECT_EQ(curve[1].x, 5.0);
  EXPECT_NEAR(curve[1].mean, 2.0, kTol);
  EXPECT_NEAR(curve[1].stddev, std::sqrt(2.0), kTol);  // ((1-2)^2 + (3-2)^2) / (2-1) = 2
  EXPECT_EQ(curve[2].x, 10.0);
  EXPECT_EQ(curve[2].count, 1u);  // the failed and the non-numeric rows are left out
}

TEST(SweepCurve, UnknownMetricSuggestsAColumn) {
  try {
    SweepCurves(Table(), "m", "D1.ratoi", {}, SourceLocation{"s.toml", 3, 1});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("s.toml:3:1: sweep.plot.y = 'D1.ratoi' is not a column"));
    EXPECT_THAT(e.what(), HasSubstr("did you mean 'D1.ratio'?"));
  }
}

TEST(SweepCurve, CsvHasOneLinePerX) {
  const auto curves = SweepCurves(Table(), "m", "D1.ratio", {}, SourceLocation{});
  EXPECT_EQ(CurveCsv(curves, "m", "D1.ratio"),
            "curve,m,D1.ratio.mean,D1.ratio.std,count\nD1.ratio,2,-0.5,0,1\n"
            "D1.ratio,5,2,1.4142135623730951,2\nD1.ratio,10,2,0,1\n");
}

TEST(SweepCurve, OtherSweptColumnsSplitTheCurves) {
  ResultsTable t;
  t.columns = {"e", "m", "status", "r"};
  t.rows = {{"-0.01", "5", "complete", "1"},
            {"-0.01", "10", "complete", "2"},
            {"-0.02", "5", "complete", "3"},
            {"-0.02", "10", "complete", "5"},
            {"-0.01", "5", "complete", "3"}};
  const auto curves = SweepCurves(t, "e", "r", {"m"}, SourceLocation{});
  ASSERT_EQ(curves.size(), 2u);
  EXPECT_EQ(curves[0].label, "m = 5");  // first seen first
  EXPECT_EQ(curves[1].label, "m = 10");
  ASSERT_EQ(curves[0].points.size(), 2u);
  EXPECT_EQ(curves[0].points[0].x, -0.02);
  EXPECT_EQ(curves[0].points[0].mean, 3.0);
  EXPECT_EQ(curves[0].points[1].x, -0.01);
  EXPECT_EQ(curves[0].points[1].mean, 2.0);  // (1 + 3) / 2
  EXPECT_EQ(curves[0].points[1].count, 2u);
}

}  // namespace
}  // namespace shoal::batch
