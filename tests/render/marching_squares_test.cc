#include "render/marching_squares.h"

#include <gtest/gtest.h>

#include <cmath>

namespace shoal::render {
namespace {

// phi = x^2 + y^2 on [-1, 1]^2 with n x n cells; the level-L isoline is the circle r = sqrt(L).
ScalarField2D Paraboloid(int n) {
  ScalarField2D f{n, n, -1.0, -1.0, 2.0 / n, 2.0 / n, {}};
  f.values.resize(static_cast<size_t>(n * n));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = -1 + (i + 0.5) * f.dx, y = -1 + (j + 0.5) * f.dy;
      f.at(i, j) = x * x + y * y;
    }
  return f;
}

double MaxRadiusError(int n, double level) {
  double err = 0;
  for (const IsoSegment& s : Isolines(Paraboloid(n), level)) {
    for (const auto& p : {s.a, s.b}) err = std::max(err, std::fabs(std::hypot(p[0], p[1]) - std::sqrt(level)));
  }
  return err;
}

TEST(Isolines, CircleOfParaboloidLiesOnAnalyticRadius) {
  // Linear interpolation of a quadratic along an edge of length h errs by <= h^2/(8 r) in r.
  const int n = 64;
  const double h = 2.0 / n, level = 0.25;
  EXPECT_LT(MaxRadiusError(n, level), h * h / (8 * std::sqrt(level)) * 2);
}

TEST(Isolines, ErrorConvergesAtSecondOrder) {
  const double e1 = MaxRadiusError(32, 0.3), e2 = MaxRadiusError(64, 0.3), e3 = MaxRadiusError(128, 0.3);
  const double order = std::log2(e1 / e2), order2 = std::log2(e2 / e3);
  EXPECT_GE(order, 1.8);
  EXPECT_GE(order2, 1.8);
}

TEST(Isolines, FormClosedCurveWithoutDanglingEnds) {
  // Every end point of a closed contour is shared by exactly two segments.
  const auto segs = Isolines(Paraboloid(40), 0.4);
  ASSERT_GT(segs.size(), 20u);
  for (const auto& s : segs) {
    for (const auto& p : {s.a, s.b}) {
      int shared = 0;
      for (const auto& t : segs) {
        if (std::hypot(t.a[0] - p[0], t.a[1] - p[1]) < 1e-12) ++shared;
        if (std::hypot(t.b[0] - p[0], t.b[1] - p[1]) < 1e-12) ++shared;
      }
      EXPECT_EQ(shared, 2);
    }
  }
}

TEST(Isolines, SkipsSquaresWithMissingData) {
  ScalarField2D f = Paraboloid(16);
  for (double& v : f.values) v = NAN;
  EXPECT_TRUE(Isolines(f, 0.5).empty());
}

}  // namespace
}  // namespace shoal::render
