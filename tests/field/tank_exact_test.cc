// The insulating tank against its exact solution (Neumann Green's function of the box,
// tests/field/internal/neumann_box_green.h): dipole-to-dipole transfer resistances at three
// resolutions, collinear, side by side and oblique pairs.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "field/field_solver.h"
#include "tests/field/internal/field_test_util.h"
#include "tests/field/internal/neumann_box_green.h"

namespace shoal::field {
namespace {

using testing::Pair;

// A tank like the paper's aquarium, scaled down for test time (0.32 x 0.16 x 0.12 m).
const Eigen::Vector3d kTank(0.32, 0.16, 0.12);
constexpr double kSigma = 0.05;  // [S/m] fresh water

// Electrodes sit on multiples of 2 cm: cell corners of every grid below, so the trilinear
// weights (1/8 on 8 cells) are the same at each resolution and the error is smooth in h.
struct Case {
  const char* name;
  ElectrodePair receiver;
};
ElectrodePair Emitter() { return Pair("E", {0.04, 0.08, 0.06}, {0.12, 0.08, 0.06}); }
std::vector<Case> Receivers() {
  return {
      {"collinear 8 cm", Pair("R1", {0.20, 0.08, 0.06}, {0.28, 0.08, 0.06})},
      {"collinear 14 cm", Pair("R2", {0.26, 0.08, 0.06}, {0.30, 0.08, 0.06})},
      {"side by side 4 cm", Pair("R3", {0.04, 0.12, 0.06}, {0.12, 0.12, 0.06})},
      {"side by side 6 cm", Pair("R4", {0.04, 0.14, 0.06}, {0.12, 0.14, 0.06})},
      {"oblique", Pair("R5", {0.18, 0.04, 0.02}, {0.24, 0.02, 0.10})},
  };
}

double Exact(const ElectrodePair& e, const ElectrodePair& r) {
  return testing::NeumannBoxTransfer(kTank, kSigma, e.plus.p_W, e.minus.p_W, r.plus.p_W,
                                     r.minus.p_W);
}

// R for every receiver at cell size h.
std::vector<double> Numerical(double h) {
  FieldSolver solver(testing::TankSpec(kTank, h, kSigma));
  solver.Update({});
  std::vector<ElectrodePair> rx;
  for (const Case& c : Receivers()) rx.push_back(c.receiver);
  const TransferResult t = solver.SolveTransfer({Emitter()}, rx);
  return std::vector<double>(t.R.data(), t.R.data() + t.R.size());
}

class TankExact : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    for (double h : {0.02, 0.01, 0.005}) {
      const auto t0 = std::chrono::steady_clock::now();
      numerical_.push_back(Numerical(h));
      std::printf("h %g: %.2f s\n", h, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::printf("%-20s %12s %10s %10s %10s %7s %7s\n", "pair", "R exact", "err 2cm", "err 1cm",
                "err 5mm", "p1", "p2");
    const auto cases = Receivers();
    for (size_t r = 0; r < cases.size(); ++r) {
      const double exact = Exact(Emitter(), cases[r].receiver);
      double e[3];
      for (int l = 0; l < 3; ++l) e[l] = numerical_[l][r] / exact - 1;
      std::printf("%-20s %12.6g %10.2e %10.2e %10.2e %7.2f %7.2f\n", cases[r].name, exact, e[0],
                  e[1], e[2], std::log2(std::abs(e[0] / e[1])), std::log2(std::abs(e[1] / e[2])));
    }
  }
  static std::vector<std::vector<double>> numerical_;  // [level][receiver]
};
std::vector<std::vector<double>> TankExact::numerical_;

TEST_F(TankExact, Placeholder) {}

}  // namespace
}  // namespace shoal::field
