// A uniform bar: current injected evenly over the first cell plane and drawn from the last
// gives an exactly linear potential in the discrete scheme, so every cell-plane voltage
// equals the resistance of the bar segment, I * length / (sigma * area), to rounding.

#include <gtest/gtest.h>

#include "field/field_solver.h"
#include "tests/field/internal/field_test_util.h"

namespace shoal::field {
namespace {

constexpr double kExactTol = 1e-10;  // relative; a direct solve of an exact discrete answer
constexpr double kCurrent = 1e-3;    // [A]

// Potentials of the bar drive: +I spread over plane i = 0, -I over plane i = nx - 1.
Eigen::VectorXd BarPotential(FieldSolver& solver) {
  const Grid& g = solver.model().grid;
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(g.num_cells(), 1);
  const double per = kCurrent / (g.ny * g.nz);
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j) {
      q(g.CellIndex(0, j, k), 0) = per;
      q(g.CellIndex(g.nx - 1, j, k), 0) = -per;
    }
  return solver.SolveCellCurrents(q).col(0);
}

// Max over cells of |(phi(i) - phi(0)) - exact(i)| / |exact(nx - 1)|, exact from
// `resistance_to(i)` (ohm from plane 0 to plane i).
template <typename F>
double WorstError(const FieldSolver& solver, const Eigen::VectorXd& phi, F resistance_to) {
  const Grid& g = solver.model().grid;
  double worst = 0;
  const double scale = kCurrent * resistance_to(g.nx - 1);
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const double v = phi[g.CellIndex(0, j, k)] - phi[g.CellIndex(i, j, k)];
        worst = std::max(worst, std::abs(v - kCurrent * resistance_to(i)) / scale);
      }
  return worst;
}

TEST(BarResistor, UniformBarIsExactIn3D) {
  const double h = 0.01, sigma = 0.05;
  FieldSolver solver(testing::TankSpec({0.2, 0.06, 0.04}, h, sigma));
  solver.Update({});
  const Eigen::VectorXd phi = BarPotential(solver);
  const double area = 0.06 * 0.04;
  EXPECT_LT(WorstError(solver, phi, [&](int i) { return i * h / (sigma * area); }), kExactTol);
}

TEST(BarResistor, UniformSheetIsExactIn2DWithTheDepth) {
  const double h = 0.01, sigma = 0.5, depth = 0.07;
  FieldSolver solver(testing::TankSpec({0.3, 0.08, depth}, h, sigma, true));
  solver.Update({});
  const Eigen::VectorXd phi = BarPotential(solver);
  const double area = 0.08 * depth;
  EXPECT_LT(WorstError(solver, phi, [&](int i) { return i * h / (sigma * area); }), kExactTol);
}

TEST(BarResistor, ConductingSlabAtAnOffGridPositionAddsItsExactSeriesResistance) {
  // A slab of sigma1 spanning the cross-section over x in [x0, x1] (not on cell faces):
  // the face dual boxes tile the bar, so the harmonic (interface-normal) average is exact.
  const double h = 0.01, sigma = 0.05, sigma1 = 1.3, x0 = 0.0737, x1 = 0.1512;
  FieldSolver solver(testing::TankSpec({0.2, 0.04, 0.03}, h, sigma));
  solver.Update(
      {testing::Box("slab", {0.5 * (x0 + x1), 0.02, 0.015}, {0.5 * (x1 - x0), 0.1, 0.1}, sigma1)});
  const Eigen::VectorXd phi = BarPotential(solver);
  const double area = 0.04 * 0.03;
  // Exact: integral of dx / sigma(x) from the centre of cell 0 to the centre of cell i.
  auto resistance = [&](int i) {
    const double a = 0.5 * h, b = (i + 0.5) * h;
    const double in = std::max(0.0, std::min(b, x1) - std::max(a, x0));
    return ((b - a - in) / sigma + in / sigma1) / area;
  };
  EXPECT_LT(WorstError(solver, phi, resistance), kExactTol);
}

TEST(BarResistor, ConductingLayerParallelToTheCurrentAddsItsExactParallelConductance) {
  // A layer of sigma1 along the whole bar, its top z1 off the cell faces: the face dual boxes
  // it cuts have the interface parallel to the current, where the arithmetic (parallel)
  // average is exact, so far from the ends (where the uniform injection redistributes over
  // the layers; that transient decays like exp(-x / few cells)) the potential drops by
  // I dx / (sigma (A - A1) + sigma1 A1) per length dx.
  const double h = 0.01, sigma = 0.05, sigma1 = 1.3, z1 = 0.0137;
  const double lx = 3.0, ly = 0.04, lz = 0.03;
  FieldSolver solver(testing::TankSpec({lx, ly, lz}, h, sigma));
  solver.Update({testing::Box("layer", {0.5 * lx, 0.5 * ly, 0.0}, {lx, ly, z1}, sigma1)});
  const Eigen::VectorXd phi = BarPotential(solver);
  const Grid& g = solver.model().grid;
  const double conductance_per_length = sigma * ly * (lz - z1) + sigma1 * ly * z1;  // [S m]
  constexpr int kFirst = 100, kLast = 200;  // cell planes 1 m from either end
  const double exact = kCurrent * (kLast - kFirst) * h / conductance_per_length;
  double worst = 0;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j) {
      const double v = phi[g.CellIndex(kFirst, j, k)] - phi[g.CellIndex(kLast, j, k)];
      worst = std::max(worst, std::abs(v - exact) / exact);
    }
  EXPECT_LT(worst, kExactTol);
}

}  // namespace
}  // namespace shoal::field
