// The insulating tank against its exact solution (Neumann Green's function of the box,
// tests/field/internal/neumann_box_green.h): dipole-to-dipole transfer resistances at three
// resolutions, collinear, side by side and oblique pairs, with the plain finite-volume scheme
// (TransferMethod::kGrid). The default method is exact in this tank (split_accuracy_test.cc).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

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
      {"side by side 6 cm", Pair("R3", {0.04, 0.14, 0.06}, {0.12, 0.14, 0.06})},
      {"side by side 6 cm -y", Pair("R4", {0.04, 0.02, 0.06}, {0.12, 0.02, 0.06})},
      {"crossed", Pair("R5", {0.10, 0.02, 0.06}, {0.10, 0.12, 0.06})},
      {"oblique", Pair("R6", {0.18, 0.04, 0.02}, {0.24, 0.02, 0.10})},
  };
}

// Cancellation factor: sum of |G| of the four electrode couplings over |R|. The relative
// error of R is about this times the relative error of a single coupling.
double Cancellation(const ElectrodePair& e, const ElectrodePair& r) {
  double sum = 0;
  for (const auto* a : {&r.plus.p_W, &r.minus.p_W}) {
    for (const auto* b : {&e.plus.p_W, &e.minus.p_W}) {
      sum += 1 / (4 * 3.141592653589793 * kSigma * (*a - *b).norm());
    }
  }
  return sum / std::abs(testing::NeumannBoxTransfer(kTank, kSigma, e.plus.p_W, e.minus.p_W,
                                                    r.plus.p_W, r.minus.p_W));
}

// An emitter whose electrodes sit at cell centres at h = 1 cm (single-cell sources there).
ElectrodePair CentredEmitter() {
  return Pair("C", {0.105, 0.045, 0.045}, {0.205, 0.115, 0.075}, 5e-4);
}

// Exact self-resistance of a pair of small spheres of radius a in the box: per electrode
// 1/(4 pi sigma a) plus the regular part of G at the electrode, minus twice the coupling.
// The regular part is the mean of G(e +- d u, e) - 1/(4 pi sigma d) over the six axis
// directions u at d = 2 mm: the odd (gradient) terms cancel, what is left is O(d^2 / L^3)
// relative, < 1e-6 of the total.
double ExactSelf(const ElectrodePair& p) {
  const double d = 2e-3;
  double r = 0;
  for (const Electrode* e : {&p.plus, &p.minus}) {
    double regular = 0;
    for (int axis = 0; axis < 3; ++axis) {
      for (double sign : {-1.0, 1.0}) {
        const Eigen::Vector3d off = e->p_W + sign * d * Eigen::Vector3d::Unit(axis);
        regular += testing::NeumannBoxGreen(kTank, kSigma, off, e->p_W) -
                   1 / (4 * 3.141592653589793 * kSigma * d);
      }
    }
    r += 1 / (4 * 3.141592653589793 * kSigma * e->radius) + regular / 6;
  }
  return r - 2 * testing::NeumannBoxGreen(kTank, kSigma, p.plus.p_W, p.minus.p_W);
}

double Exact(const ElectrodePair& e, const ElectrodePair& r) {
  return testing::NeumannBoxTransfer(kTank, kSigma, e.plus.p_W, e.minus.p_W, r.plus.p_W,
                                     r.minus.p_W);
}

// R for every receiver at cell size h, then the two emitters' self-resistances.
std::vector<double> Numerical(double h,
                              TransferCalibration calibration = TransferCalibration::kNone) {
  FieldSpec spec = testing::TankSpec(kTank, h, kSigma);
  spec.method = TransferMethod::kGrid;  // the plain scheme (the default is exact here)
  spec.calibration = calibration;
  FieldSolver solver(spec);
  solver.Update({});
  std::vector<ElectrodePair> rx;
  for (const Case& c : Receivers()) rx.push_back(c.receiver);
  const TransferResult t = solver.SolveTransfer({Emitter(), CentredEmitter()}, rx);
  std::vector<double> out(t.R.data(), t.R.data() + rx.size());  // column of Emitter()
  out.push_back(t.self_R[0]);
  out.push_back(t.self_R[1]);
  return out;
}

class TankExact : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    for (double h : {0.02, 0.01, 0.005}) numerical_.push_back(Numerical(h));
    std::printf("%-20s %12s %6s %10s %10s %10s %7s %7s\n", "pair", "R exact", "kappa", "err 2cm",
                "err 1cm", "err 5mm", "p1", "p2");
    std::printf("(next line: error of the Richardson extrapolation (4 R_5mm - R_1cm) / 3)\n");
    const auto cases = Receivers();
    for (size_t r = 0; r < cases.size(); ++r) {
      const double exact = Exact(Emitter(), cases[r].receiver);
      double e[3];
      for (int l = 0; l < 3; ++l) e[l] = numerical_[l][r] / exact - 1;
      std::printf("%-20s %12.6g %6.1f %10.2e %10.2e %10.2e %7.2f %7.2f\n", cases[r].name, exact,
                  Cancellation(Emitter(), cases[r].receiver), e[0], e[1], e[2],
                  std::log2(std::abs(e[0] / e[1])), std::log2(std::abs(e[1] / e[2])));
      std::printf("%90.2e\n", (4 * numerical_[2][r] - numerical_[1][r]) / 3 / exact - 1);
    }
  }
  static std::vector<std::vector<double>> numerical_;  // [level][receiver]
  friend double TankExactNumerical(int level, size_t r);
};
std::vector<std::vector<double>> TankExact::numerical_;
double TankExactNumerical(int level, size_t r) { return TankExact::numerical_[level][r]; }

double Error(int level, size_t r) {
  const auto cases = Receivers();
  return TankExactNumerical(level, r) / Exact(Emitter(), cases[r].receiver) - 1;
}

TEST_F(TankExact, SelfResistanceWithTheSubgridCorrectionMatchesSmallSpheres) {
  // The corrected grid value against two spheres of radius a (1 mm at cell corners, 0.5 mm
  // at cell centres). The correction removes the 1/a singularity exactly; what is left is
  // the grid's error in the pair's mutual and wall terms (second order in h), small
  // against the self terms: measured <= 5.2e-5 at 1 cm, 1.2e-5 at 5 mm; 2e-4 leaves room
  // for the reference's regular-part estimate (< 1e-6) and rounding by a factor 4.
  constexpr double kSelfTol = 2e-4;
  const size_t n = Receivers().size();
  for (int level : {1, 2}) {
    EXPECT_NEAR(TankExactNumerical(level, n) / ExactSelf(Emitter()), 1.0, kSelfTol) << level;
    EXPECT_NEAR(TankExactNumerical(level, n + 1) / ExactSelf(CentredEmitter()), 1.0, kSelfTol)
        << level;
  }
  std::printf(
      "self-resistance: corner pair exact %.6g, error %.2e (1 cm) %.2e (5 mm);"
      " centred pair exact %.6g, error %.2e (1 cm) %.2e (5 mm)\n",
      ExactSelf(Emitter()), TankExactNumerical(1, n) / ExactSelf(Emitter()) - 1,
      TankExactNumerical(2, n) / ExactSelf(Emitter()) - 1, ExactSelf(CentredEmitter()),
      TankExactNumerical(1, n + 1) / ExactSelf(CentredEmitter()) - 1,
      TankExactNumerical(2, n + 1) / ExactSelf(CentredEmitter()) - 1);
}

TEST_F(TankExact, ConvergesAtSecondOrder) {
  // Observed order between h = 1 cm and 5 mm (the 2 cm grid is pre-asymptotic for the
  // pairs 2 cm from a wall).
  constexpr double kMinOrder = 1.8;
  for (size_t r = 0; r < Receivers().size(); ++r) {
    EXPECT_GE(std::log2(std::abs(Error(1, r) / Error(2, r))), kMinOrder) << Receivers()[r].name;
  }
}

TEST_F(TankExact, PairsWithoutCancellationAreWithinOnePercentAtOneCentimetre) {
  // Side-by-side pairs (kappa < 3): R is not a small difference of large couplings.
  constexpr double kTol1cm = 1e-2, kTol5mm = 5e-3;
  for (size_t r = 0; r < Receivers().size(); ++r) {
    const Case& c = Receivers()[r];
    if (Cancellation(Emitter(), c.receiver) >= 3) continue;
    EXPECT_LT(std::abs(Error(1, r)), kTol1cm) << c.name;
    EXPECT_LT(std::abs(Error(2, r)), kTol5mm) << c.name;
  }
}

TEST_F(TankExact, RichardsonExtrapolationRemovesTheSecondOrderError) {
  // If the error is c h^2 + O(h^4), (4 R_5mm - R_1cm) / 3 is exact to O(h^4): every pair,
  // including the collinear ones with strong cancellation (kappa up to 360), within 0.25%.
  constexpr double kTol = 2.5e-3;
  for (size_t r = 0; r < Receivers().size(); ++r) {
    const double rich = (4 * TankExactNumerical(2, r) - TankExactNumerical(1, r)) / 3;
    EXPECT_LT(std::abs(rich / Exact(Emitter(), Receivers()[r].receiver) - 1), kTol)
        << Receivers()[r].name;
  }
}

TEST(TankExactCalibrated, EveryPairIsWithinPointOnePercentAtOneCentimetre) {
  // FieldSpec::calibration = kHomogeneousTank through FieldSolver::SolveTransfer: in this
  // water-only tank the correction R_exact,hom - R_num,hom (Ewald sum minus the grid's mode
  // sum, neither a linear solve) leaves only rounding, so every pair, including the collinear
  // ones that are 5-7% off uncalibrated, must meet the 0.1% at h = 1 cm. This checks
  // the wiring and the stencils handed over; the calibration's accuracy with an obstacle is
  // measured in tank_calibration_test.cc.
  constexpr double kTol = 1e-3;  // the target at h = 1 cm
  const std::vector<double> cal = Numerical(0.01, TransferCalibration::kHomogeneousTank);
  const auto cases = Receivers();
  for (size_t r = 0; r < cases.size(); ++r) {
    EXPECT_LT(std::abs(cal[r] / Exact(Emitter(), cases[r].receiver) - 1), kTol) << cases[r].name;
  }
  // Self-resistances become those of small spheres in the tank: exact up to ExactSelf's
  // regular-part estimate (< 1e-6), against 2-5e-5 uncalibrated.
  constexpr double kSelfTol = 5e-6;
  EXPECT_NEAR(cal[cases.size()] / ExactSelf(Emitter()), 1.0, kSelfTol);
  EXPECT_NEAR(cal[cases.size() + 1] / ExactSelf(CentredEmitter()), 1.0, kSelfTol);
}

}  // namespace
}  // namespace shoal::field
