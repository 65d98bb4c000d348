// Smooth motion: an insulating sphere (radius 6 cells) moved across three cells in steps of
// h/10 must change the receiver voltage without jumps.
//
// Measure: with V_k the transfer resistance at step k, first differences D1_k = V_{k+1} - V_k
// and second differences D2_k = V_{k+2} - 2 V_{k+1} + V_k. A smooth V has |D2| ~ |V''| (h/10)^2
// plus the grid's cell-periodic "cogging" (the discretisation error depends on where the
// surface sits inside a cell), both well below mean|D1|; a jump J where a cell flips gives
// |D2| ~ J, about the change over a whole cell, i.e. several mean|D1|.
// Assertion: max|D2| <= kSmoothness * mean|D1| (measured: 0.19 in 3D, 0.42 in 2D), and a
// staircase map must fail it by a wide margin (measured: 2.8 in 3D, 6.0 in 2D).
// Conducting spheres (100 x and 1e4 x water) move with a larger cell-periodic cogging
// (D2 repeats every 10 steps, no isolated spike): max|D2| <= kConductorSmoothness * mean|D1|
// (measured 0.39 / 0.30 in 3D, 0.72 / 0.36 in 2D; the former column rule gave 1.35 / 2.38
// and 1.26 / 1.43), still far below a jump's several mean|D1|.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "field/cholmod_solver.h"
#include "field/field_solver.h"
#include "tests/field/internal/field_test_util.h"
#include "tests/field/internal/roughness.h"

namespace shoal::field {
namespace {

using testing::Pair;

constexpr double kH = 0.01;
constexpr int kSteps = 31;  // 3 cells in steps of h/10
constexpr double kSmoothness = 0.5;
constexpr double kConductorSmoothness = 1.0;  // cogging of conductors, see above

using testing::Measure;
using testing::Roughness;

const ElectrodePair kEmitter = Pair("E", {0.035, 0.072, 0.12}, {0.035, 0.172, 0.12});
const ElectrodePair kReceiver = Pair("R", {0.262, 0.043, 0.12}, {0.298, 0.198, 0.12});

// The sphere at step k; conductivity 0 = insulator [S/m].
Shape Ball(int step, double sigma = 0.0) {
  return testing::Sphere("ball", {0.15 + 0.1 * kH * step, 0.121, 0.119}, 0.061, sigma);
}

FieldSpec Spec(bool two_d, RasterMethod method) {
  FieldSpec spec = testing::TankSpec({0.36, 0.24, 0.24}, kH, 0.05, two_d);
  spec.raster.method = method;
  return spec;
}

// Receiver voltage per ampere along the path of the sphere.
std::vector<double> Sweep(FieldSolver& solver, double sigma = 0.0) {
  std::vector<double> v;
  for (int k = 0; k < kSteps; ++k) {
    solver.Update({Ball(k, sigma)});
    v.push_back(solver.SolveTransfer({kEmitter}, {kReceiver}).R(0, 0));
  }
  return v;
}

void Report(const char* what, const Roughness& r) {
  std::printf("%s: max|D2| = %.3e, mean|D1| = %.3e, ratio %.3f\n", what, r.max_d2, r.mean_d1,
              r.ratio());
}

TEST(SmoothMotion, InsulatingSphereMovesWithoutJumpsIn3D) {
  FieldSolver solver(Spec(false, RasterMethod::kSmooth));
  const Roughness r = Measure(Sweep(solver));
  Report("3D smooth", r);
  EXPECT_LT(r.ratio(), kSmoothness);
}

TEST(SmoothMotion, InsulatingSphereMovesWithoutJumpsIn2DThroughUpdowns) {
  FieldSolver solver(Spec(true, RasterMethod::kSmooth));
  const std::vector<double> v = Sweep(solver);
  const Roughness r = Measure(v);
  Report("2D smooth", r);
  EXPECT_LT(r.ratio(), kSmoothness);
  // The 2D steps went through rank up/downdates; the last one matches a fresh factor.
  EXPECT_GE(solver.solver_stats().low_rank_updates, kSteps / 2);
  FieldSpec fresh_spec = Spec(true, RasterMethod::kSmooth);
  CholmodOptions refactor;
  refactor.update_policy = CholmodUpdatePolicy::kRefactor;
  fresh_spec.solver_factory = MakeCholmodFactory(refactor);
  FieldSolver fresh(fresh_spec);
  fresh.Update({Ball(kSteps - 1)});
  constexpr double kUpdownTol = 1e-9;  // the solver's residual limit after up/downdates
  EXPECT_NEAR(fresh.SolveTransfer({kEmitter}, {kReceiver}).R(0, 0) / v.back(), 1.0, kUpdownTol);
}

TEST(SmoothMotion, ConductingSpheresMoveWithoutJumps) {
  // The conductor face rule (conductivity_map.h) at 100 x water and at the 1e4 cap, 3D and 2D.
  for (bool two_d : {false, true}) {
    for (double contrast : {100.0, 1e4}) {
      FieldSolver solver(Spec(two_d, RasterMethod::kSmooth));
      const Roughness r = Measure(Sweep(solver, contrast * 0.05));
      std::printf("%s conductor %g x: ", two_d ? "2D" : "3D", contrast);
      Report("smooth", r);
      EXPECT_LT(r.ratio(), kConductorSmoothness)
          << (two_d ? "2D" : "3D") << ", contrast " << contrast;
    }
  }
}

TEST(SmoothMotion, TheMeasureDetectsTheJumpsOfAStaircaseMap) {
  // The same sweep with a staircase map (cells in or out by their centre) must fail the
  // criterion clearly: otherwise the measure could not see jumps.
  FieldSolver solver(Spec(true, RasterMethod::kStaircase));
  const Roughness r = Measure(Sweep(solver));
  Report("2D staircase", r);
  EXPECT_GT(r.ratio(), 4 * kSmoothness);
}

}  // namespace
}  // namespace shoal::field
