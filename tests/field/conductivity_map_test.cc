#include "field/conductivity_map.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "tests/field/internal/field_test_util.h"

namespace shoal::field {
namespace {

using testing::Box;
using testing::Sphere;

constexpr double kSigma = 0.05;  // [S/m]

Grid Cube(double side, double h) {
  return MakeTankGrid(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(side), h, false);
}

double InsulatorVolume(const Grid& g, const ConductivityMap& map) {
  double v = 0;
  for (float f : map.insulator_fraction) v += f;
  return v * g.h * g.h * g.h;
}

// Volume fractions from 4^3 ramp-smoothed samples per cell: the error is second order in
// the sample spacing h/4 over the surface; 0.5% covers radius/h = 5 (measured ~0.1%).
constexpr double kVolumeTol = 5e-3;

TEST(RasteriseConductivity, InsulatorVolumeFractionsIntegrateToTheShapeVolume) {
  const Grid g = Cube(0.2, 0.01);
  Shape shapes[4];
  shapes[0] = Sphere("ball", {0.1, 0.1, 0.1}, 0.05, 0);
  shapes[1] = Box("crate", {0.1, 0.1, 0.1}, {0.04, 0.03, 0.05}, 0,
                  Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix());
  shapes[2] = shapes[0];
  shapes[2].kind = ShapeKind::kCapsule;
  shapes[2].radius = 0.03;
  shapes[2].half_length = 0.04;
  shapes[2].R_WB = Eigen::AngleAxisd(0.9, Eigen::Vector3d(0, 1, 1).normalized()).toRotationMatrix();
  shapes[3] = shapes[2];
  shapes[3].kind = ShapeKind::kCylinder;
  for (const Shape& s : shapes) {
    const ConductivityMap map = RasteriseConductivity(g, kSigma, {s}, RasterOptions{});
    EXPECT_NEAR(InsulatorVolume(g, map) / Volume(s), 1.0, kVolumeTol) << ToString(s.kind);
  }
}

TEST(RasteriseConductivity, OpenFaceAreaOfAPlaneMatchesTheSphereCrossSection) {
  const double h = 0.01, r = 0.05;
  const Grid g = Cube(0.2, h);
  const Eigen::Vector3d c(0.1031, 0.0977, 0.1012);
  const ConductivityMap map = RasteriseConductivity(g, kSigma, {Sphere("ball", c, r, 0)}, {});
  const FaceSystem& s = map.system;
  for (int i = 7; i <= 13; ++i) {  // x-face planes crossing the sphere
    double closed = 0;
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j) closed += 1.0 - s.gx[s.XFace(i, j, k)] / (kSigma * h);
    const double d = i * h - c.x();
    const double exact = std::numbers::pi * (r * r - d * d);
    // Disc area from 4 x 4 smoothed samples per face: second order; 1% at radius/h = 5.
    constexpr double kAreaTol = 1e-2;
    EXPECT_NEAR(closed * h * h / exact, 1.0, kAreaTol) << "plane " << i;
  }
}

TEST(RasteriseConductivity, CellsInsideAnInsulatorDropOut) {
  const Grid g = Cube(0.2, 0.01);
  const ConductivityMap map =
      RasteriseConductivity(g, kSigma, {Sphere("ball", {0.1, 0.1, 0.1}, 0.05, 0)}, {});
  const int centre = g.CellIndex(10, 10, 10);
  EXPECT_EQ(map.system.active[centre], 0);
  EXPECT_EQ(map.cell_state[centre], CellState::kInsulator);
  EXPECT_EQ(map.system.active[g.CellIndex(0, 0, 0)], 1);
  EXPECT_EQ(map.sealed_pockets, 0);
}

TEST(RasteriseConductivity, ConductanceIsContinuousInThePose) {
  // Move a sphere by 1e-7 m: every face conductance moves by O(1e-7 / h) relative, never by
  // a jump (a staircase map jumps by a whole face conductance).
  const double h = 0.01;
  const Grid g = Cube(0.2, h);
  const Eigen::Vector3d c(0.1, 0.1, 0.1);
  double worst = 0;
  for (double x0 : {0.1, 0.105, 0.1025}) {  // boundaries on, between and across cells
    Eigen::Vector3d p = c;
    p.x() = x0;
    const ConductivityMap a = RasteriseConductivity(g, kSigma, {Sphere("b", p, 0.047, 0.0)}, {});
    p.x() += 1e-7;
    const ConductivityMap b = RasteriseConductivity(g, kSigma, {Sphere("b", p, 0.047, 0.0)}, {});
    for (size_t f = 0; f < a.system.gx.size(); ++f) {
      worst = std::max(worst, std::abs(a.system.gx[f] - b.system.gx[f]) / (kSigma * h));
    }
  }
  // Ramp width h/4: slope of a face's open fraction <= 4/h per metre of motion, so a 1e-7 m
  // step moves it by at most 4e-5.
  constexpr double kContinuityBound = 4e-5;
  EXPECT_LT(worst, kContinuityBound);
}

TEST(RasteriseConductivity, ConductorAboveTheContrastCapIsCappedAndCounted) {
  const Grid g = Cube(0.1, 0.01);
  RasterOptions options;
  options.max_conductivity_contrast = 1e3;
  const ConductivityMap map =
      RasteriseConductivity(g, kSigma, {Sphere("metal", {0.05, 0.05, 0.05}, 0.03, 1e6)}, options);
  EXPECT_EQ(map.clamped_shapes, 1);
  EXPECT_NEAR(map.cell_sigma[g.CellIndex(5, 5, 5)], 1e3 * kSigma, 1e-9);
}

TEST(RasteriseConductivity, FaceInsideAConductorHasTheConductorsConductance) {
  const double h = 0.01, sigma1 = 2.0;
  const Grid g = Cube(0.1, h);
  const ConductivityMap map =
      RasteriseConductivity(g, kSigma, {Sphere("metal", {0.05, 0.05, 0.05}, 0.035, sigma1)}, {});
  EXPECT_NEAR(map.system.gx[map.system.XFace(5, 5, 5)], sigma1 * h, 1e-12);
  EXPECT_NEAR(map.system.gx[map.system.XFace(1, 1, 1)], kSigma * h, 1e-12);
}

TEST(ChangedCells, ListsExactlyTheCellsOfChangedFaces) {
  const Grid g = Cube(0.1, 0.01);
  const ConductivityMap a = RasteriseConductivity(g, kSigma, {}, {});
  ConductivityMap b = a;
  b.system.gx[b.system.XFace(3, 4, 5)] *= 0.5;
  const std::vector<int> cells = ChangedCells(a.system, b.system);
  EXPECT_EQ(cells, (std::vector<int>{g.CellIndex(2, 4, 5), g.CellIndex(3, 4, 5)}));
  EXPECT_TRUE(ChangedCells(a.system, a.system).empty());
}

TEST(RasterOptions, RejectsOutOfRangeSubsamples) {
  RasterOptions o;
  o.subsamples = 1;
  EXPECT_THROW(o.Validate(), InputError);
}

}  // namespace
}  // namespace shoal::field
