// The homogeneous-tank calibration R_cal = R_num + (R_exact,hom - R_num,hom)
// (field/tank_calibration.h) and its two ingredients, each against an independent reference:
// - BoxGreen (Ewald over the image lattice) against the cosine series with the exact 1D line
//   Green's function (tests/field/internal/neumann_box_green.h);
// - LatticeBoxGreen (mode sum with the closed-form 1D discrete Green's function) against a
//   direct CHOLMOD solve of the same grid (FieldSolver, uniform water);
// - the calibrated R of the tank_exact_test pairs at h = 1 cm (a consistency check: for the
//   homogeneous tank R_num = R_num,hom, so R_cal is the Ewald value);
// - with an insulating sphere between emitter and receivers, the calibrated R at h = 1 cm
//   against the Richardson extrapolation of uncalibrated solves at 5 mm and 2.5 mm.

#include "field/tank_calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "field/box_green.h"
#include "field/field_solver.h"
#include "field/lattice_box_green.h"
#include "field/solver_strategy.h"
#include "tests/field/internal/field_test_util.h"
#include "tests/field/internal/neumann_box_green.h"

namespace shoal::field {
namespace {

using testing::Pair;
constexpr double kPi = std::numbers::pi;

// The tank of tank_exact_test.cc (0.32 x 0.16 x 0.12 m, fresh water) and its pairs.
const Eigen::Vector3d kTank(0.32, 0.16, 0.12);
constexpr double kSigma = 0.05;  // [S/m]

ElectrodePair Emitter() { return Pair("E", {0.04, 0.08, 0.06}, {0.12, 0.08, 0.06}); }
std::vector<ElectrodePair> Receivers() {
  return {
      Pair("collinear 8 cm", {0.20, 0.08, 0.06}, {0.28, 0.08, 0.06}),
      Pair("collinear 14 cm", {0.26, 0.08, 0.06}, {0.30, 0.08, 0.06}),
      Pair("side by side 6 cm", {0.04, 0.14, 0.06}, {0.12, 0.14, 0.06}),
      Pair("side by side 6 cm -y", {0.04, 0.02, 0.06}, {0.12, 0.02, 0.06}),
      Pair("crossed", {0.10, 0.02, 0.06}, {0.10, 0.12, 0.06}),
      Pair("oblique", {0.18, 0.04, 0.02}, {0.24, 0.02, 0.10}),
  };
}

// Off-corner points, some within h / 2 of a wall (clamped stencils) or on a wall.
std::vector<Eigen::Vector3d> OddPoints() {
  return {{0.0131, 0.1557, 0.0042}, {0.3171, 0.0023, 0.1180}, {0.1613, 0.0791, 0.0588},
          {0.2277, 0.1199, 0.0},    {0.0555, 0.0333, 0.1011}, {0.2999, 0.1402, 0.0205}};
}

// The calibration corrects the plain scheme (TransferMethod::kGrid); every solver here uses it.
FieldSpec GridSpec(const Eigen::Vector3d& size, double h, double sigma, bool two_d = false) {
  FieldSpec spec = testing::TankSpec(size, h, sigma, two_d);
  spec.method = TransferMethod::kGrid;
  return spec;
}

CalibrationPair ToCalibration(const FieldSolver& s, const ElectrodePair& p) {
  return {{p.plus.p_W, s.Stencil(p.plus).terms}, {p.minus.p_W, s.Stencil(p.minus).terms}};
}
std::vector<CalibrationPair> ToCalibration(const FieldSolver& s,
                                           const std::vector<ElectrodePair>& pairs) {
  std::vector<CalibrationPair> out;
  for (const ElectrodePair& p : pairs) out.push_back(ToCalibration(s, p));
  return out;
}

// Cancellation factor of a pair (see tank_exact_test.cc): sum of |G| of the four couplings
// over |R|.
double Cancellation(const ElectrodePair& e, const ElectrodePair& r, double exact) {
  double sum = 0;
  for (const auto* a : {&r.plus.p_W, &r.minus.p_W}) {
    for (const auto* b : {&e.plus.p_W, &e.minus.p_W})
      sum += 1 / (4 * kPi * kSigma * (*a - *b).norm());
  }
  return sum / std::abs(exact);
}

// ---------------------------------------------------------------------------------------
// (a) BoxGreen against the cosine-series reference.

TEST(BoxGreen, MatchesTheCosineSeriesIn3D) {
  // Both are exact to ~1e-12 relative; 1e-8 of the free-space value 1 / (4 pi sigma r) leaves
  // room for rounding in the reference's long sums near walls.
  constexpr double kTol = 1e-8;
  const BoxGreen green(kTank, kSigma);
  std::vector<Eigen::Vector3d> pts = OddPoints();
  for (const ElectrodePair& p : Receivers()) {
    pts.push_back(p.plus.p_W);
    pts.push_back(p.minus.p_W);
  }
  int compared = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      const double r = (pts[i] - pts[j]).norm();
      if ((pts[i] - pts[j]).cwiseAbs().maxCoeff() < 1e-3) continue;  // the reference needs a gap
      const double ref = testing::NeumannBoxGreen(kTank, kSigma, pts[i], pts[j]);
      EXPECT_NEAR(green.Green(pts[i], pts[j]), ref, kTol / (4 * kPi * kSigma * r)) << i << " " << j;
      ++compared;
    }
  }
  EXPECT_GT(compared, 100);
}

TEST(BoxGreen, MatchesTheCosineSeriesInFlatAndLongBoxes) {
  // Aspect ratios up to 25: alpha balances the image and mode counts by volume only, so thin
  // axes get many images; the cutoffs must still hold. Same tolerance as above.
  constexpr double kTol = 1e-8;
  for (const Eigen::Vector3d& size :
       {Eigen::Vector3d(1.0, 0.6, 0.04), Eigen::Vector3d(0.05, 1.25, 0.08)}) {
    const BoxGreen green(size, 2.0);
    const std::vector<Eigen::Vector3d> unit = {
        {0.1, 0.2, 0.3}, {0.9, 0.7, 0.5}, {0.5, 0.5, 0.02}, {0.02, 0.98, 0.97}, {0.45, 0.3, 0.6}};
    for (size_t i = 0; i < unit.size(); ++i) {
      for (size_t j = 0; j < i; ++j) {
        const Eigen::Vector3d a = unit[i].cwiseProduct(size), b = unit[j].cwiseProduct(size);
        const double ref = testing::NeumannBoxGreen(size, 2.0, a, b);
        EXPECT_NEAR(green.Green(a, b), ref, kTol / (4 * kPi * 2.0 * (a - b).norm()))
            << size.transpose() << ": " << i << " " << j;
      }
    }
  }
}

TEST(BoxGreen, TransfersWithStrongCancellationMatchTheCosineSeries) {
  // kappa up to 360: the Green's functions must agree to ~1e-11 for 1e-8 here.
  constexpr double kTol = 1e-8;
  const BoxGreen green(kTank, kSigma);
  const ElectrodePair e = Emitter();
  for (const ElectrodePair& r : Receivers()) {
    const double ref = testing::NeumannBoxTransfer(kTank, kSigma, e.plus.p_W, e.minus.p_W,
                                                   r.plus.p_W, r.minus.p_W);
    EXPECT_NEAR(green.Transfer(e.plus.p_W, e.minus.p_W, r.plus.p_W, r.minus.p_W) / ref, 1.0, kTol)
        << r.name;
  }
}

TEST(BoxGreen, MatchesTheCosineSeriesIn2D) {
  constexpr double kTol = 1e-8;  // of 1 / (2 pi sigma d), the 2D log's scale
  constexpr double kDepth = 0.05;
  const Eigen::Vector2d sheet(0.32, 0.16);
  const BoxGreen green(Eigen::Vector3d(0.32, 0.16, kDepth), kSigma, kDepth);
  const std::vector<Eigen::Vector3d> pts = {
      {0.0131, 0.1557, 0.0}, {0.3171, 0.0023, 0.0}, {0.1613, 0.0791, 0.0}, {0.2277, 0.16, 0.0},
      {0.0, 0.0333, 0.0},    {0.2999, 0.1402, 0.0}, {0.04, 0.08, 0.0},     {0.12, 0.08, 0.0}};
  for (size_t i = 0; i < pts.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      const double ref = testing::NeumannSheetGreen(sheet, kSigma, kDepth, pts[i], pts[j]);
      EXPECT_NEAR(green.Green(pts[i], pts[j]), ref, kTol / (2 * kPi * kSigma * kDepth))
          << i << " " << j;
    }
  }
}

TEST(BoxGreen, RegularPartMatchesTheSeriesLimit) {
  // Reference: R(eps) = G(x + eps u, x - eps u) - S(2 eps) is R0 + c eps^2 + O(eps^4) (the
  // first order cancels by symmetry); (4 R(eps/2) - R(eps)) / 3 at eps = 1 mm leaves
  // O((eps / wall distance)^4) ~ 1e-6 relative at 2.5 cm from a wall.
  constexpr double kTol = 1e-5;
  const BoxGreen green3(kTank, kSigma);
  const Eigen::Vector3d u(1, 0, 0);
  for (const Eigen::Vector3d& x :
       {Eigen::Vector3d(0.04, 0.08, 0.06), Eigen::Vector3d(0.2, 0.025, 0.09)}) {
    auto r_eps = [&](double eps) {
      return testing::NeumannBoxGreen(kTank, kSigma, x + eps * u, x - eps * u) -
             1 / (4 * kPi * kSigma * 2 * eps);
    };
    const double ref = (4 * r_eps(5e-4) - r_eps(1e-3)) / 3;
    EXPECT_NEAR(green3.RegularPart(x) / ref, 1.0, kTol) << x.transpose();
  }
  constexpr double kDepth = 0.05;
  const BoxGreen green2(Eigen::Vector3d(0.32, 0.16, kDepth), kSigma, kDepth);
  const Eigen::Vector3d x(0.07, 0.03, 0.0);
  auto r_eps = [&](double eps) {
    return testing::NeumannSheetGreen({0.32, 0.16}, kSigma, kDepth, x + eps * u, x - eps * u) +
           std::log(2 * eps) / (2 * kPi * kSigma * kDepth);
  };
  const double ref = (4 * r_eps(5e-4) - r_eps(1e-3)) / 3;
  EXPECT_NEAR(green2.RegularPart(x) / ref, 1.0, kTol);
}

TEST(BoxGreen, RefusesPointsOutsideTheTankAndCoincidingPoints) {
  const BoxGreen green(kTank, kSigma);
  EXPECT_THROW(green.Green({0.33, 0.08, 0.06}, {0.1, 0.1, 0.1}), InputError);
  EXPECT_THROW(green.Green({0.1, 0.1, 0.1}, {0.1, 0.1, 0.1}), InputError);
  EXPECT_THROW(green.RegularPart({0.1, 0.0, 0.1}), InputError);  // on a wall
  EXPECT_THROW(BoxGreen(kTank, -1.0), InputError);
}

// ---------------------------------------------------------------------------------------
// (b) LatticeBoxGreen against a direct solve of the same grid.

// Differences between the mode sum and CHOLMOD's R for every pair of `pairs` as emitter and
// receiver on the uniform tank `spec`: the largest relative one, and the largest one relative
// to sqrt(R_ee R_rr), the Cauchy-Schwarz bound of |R_re| (G is positive semi-definite), which
// is the scale of a backward-stable solve's rounding error when R_re is a small difference.
struct Agreement {
  double relative = 0, normalised = 0;
};
Agreement LatticeVsDirect(const FieldSpec& spec, const std::vector<ElectrodePair>& pairs) {
  FieldSolver solver(spec);
  solver.Update({});
  const TransferResult t = solver.SolveTransfer(pairs, pairs);
  const LatticeBoxGreen lattice(spec.grid, spec.water_conductivity);
  std::vector<LatticeBoxGreen::Modes> plus, minus;
  for (const ElectrodePair& p : pairs) {
    plus.push_back(lattice.Transform(solver.Stencil(p.plus).terms));
    minus.push_back(lattice.Transform(solver.Stencil(p.minus).terms));
  }
  Agreement worst;
  for (size_t e = 0; e < pairs.size(); ++e) {
    for (size_t r = 0; r < pairs.size(); ++r) {
      // (e, e) is the pair's grid self-resistance.
      const double direct = r == e ? t.self_R_grid(e) : t.R(r, e);
      const double modes = lattice.Transfer(plus[e], minus[e], plus[r], minus[r]);
      const double bound = std::sqrt(t.self_R_grid(e) * t.self_R_grid(r));
      worst.relative = std::max(worst.relative, std::abs(modes / direct - 1));
      worst.normalised = std::max(worst.normalised, std::abs(modes - direct) / bound);
    }
  }
  return worst;
}

std::vector<ElectrodePair> LatticeTestPairs() {
  std::vector<ElectrodePair> pairs = Receivers();
  pairs.push_back(Emitter());
  const auto odd = OddPoints();
  for (size_t i = 0; i + 1 < odd.size(); i += 2) pairs.push_back(Pair("odd", odd[i], odd[i + 1]));
  return pairs;
}

// A direct solve is exact up to rounding amplified by the condition number and the pairs'
// cancellation: measured <= 1e-11 relative in 3D, the target being 1e-10. In 2D the grounded
// sheet is worse conditioned (the potentials carry a large offset) and R of nearly
// orthogonal pairs is ~1e-4 of the bound sqrt(R_ee R_rr): measured 6e-9 relative but 2.2e-13
// of the bound; the normalised tolerance allows ~45x that.
constexpr double kDirectTol = 1e-10;
constexpr double kDirectNormalisedTol = 1e-11;

TEST(LatticeBoxGreen, MatchesADirectSolveIn3D) {
  for (double h : {0.02, 0.01}) {
    const Agreement a = LatticeVsDirect(GridSpec(kTank, h, kSigma), LatticeTestPairs());
    std::printf(
        "lattice mode sum vs CHOLMOD, 3D h = %g m: max difference %.2e relative, %.2e of"
        " sqrt(R_ee R_rr)\n",
        h, a.relative, a.normalised);
    EXPECT_LT(a.relative, kDirectTol) << h;
  }
}

TEST(LatticeBoxGreen, MatchesADirectSolveWithAnotherLineAxis) {
  // y is the longest axis here, and the tank is off the origin (world-centred).
  const Eigen::Vector3d size(0.12, 0.32, 0.16);
  FieldSpec spec;
  spec.grid = MakeTankGrid(-0.5 * size, size, 0.02, false);
  spec.water_conductivity = 0.3;
  spec.method = TransferMethod::kGrid;
  std::vector<ElectrodePair> pairs;
  for (const ElectrodePair& p : LatticeTestPairs()) {
    const Eigen::Vector3d a(p.plus.p_W.z(), p.plus.p_W.x(), p.plus.p_W.y());
    const Eigen::Vector3d b(p.minus.p_W.z(), p.minus.p_W.x(), p.minus.p_W.y());
    pairs.push_back(Pair(p.name, a - 0.5 * size, b - 0.5 * size));
  }
  EXPECT_EQ(LatticeBoxGreen(spec.grid, 0.3).line_axis(), 1);
  EXPECT_LT(LatticeVsDirect(spec, pairs).relative, kDirectTol);
}

TEST(LatticeBoxGreen, MatchesADirectSolveIn2D) {
  const FieldSpec spec = GridSpec({0.32, 0.16, 0.05}, 0.005, kSigma, /*two_d=*/true);
  std::vector<ElectrodePair> pairs;
  for (ElectrodePair p : LatticeTestPairs()) {  // into the sheet: z at mid-depth
    p.plus.p_W.z() = p.minus.p_W.z() = 0.025;
    pairs.push_back(p);
  }
  const Agreement a = LatticeVsDirect(spec, pairs);
  std::printf(
      "lattice mode sum vs CHOLMOD, 2D h = 5 mm: max difference %.2e relative, %.2e of"
      " sqrt(R_ee R_rr)\n",
      a.relative, a.normalised);
  EXPECT_LT(a.normalised, kDirectNormalisedTol);
}

TEST(LatticeBoxGreen, DirectExponentialsMatchTheTable) {
  // Grids too large for the exponential table evaluate exp(-t d) per coupling: same sums in a
  // different order, so equal to rounding.
  constexpr double kTol = 1e-13;
  const Grid grid = MakeTankGrid(Eigen::Vector3d::Zero(), kTank, 0.01, false);
  const LatticeBoxGreen table(grid, kSigma), direct(grid, kSigma, /*max_table_entries=*/0);
  const StencilTerms a = {{grid.CellIndex(3, 4, 5), 0.25}, {grid.CellIndex(3, 5, 5), 0.75}};
  const StencilTerms b = {{grid.CellIndex(30, 2, 11), 0.5}, {grid.CellIndex(31, 2, 11), 0.5}};
  for (const auto& [x, y] : {std::pair(a, b), std::pair(a, a), std::pair(b, b)}) {
    const double t = table.Coupling(table.Transform(x), table.Transform(y));
    const double d = direct.Coupling(direct.Transform(x), direct.Transform(y));
    EXPECT_NEAR(d / t, 1.0, kTol);
  }
}

// ---------------------------------------------------------------------------------------
// (c) The tank_exact pairs, calibrated, at h = 1 cm.

TEST(TankCalibration, HomogeneousTankPairsAreExactAtOneCentimetre) {
  // Consistency check, not a measure of accuracy: with water only, R_num = R_num,hom to
  // rounding, so R_cal is the Ewald value and this compares Ewald with the cosine series
  // (plus CHOLMOD's rounding times kappa). Expected ~1e-10; the target is 1e-3.
  constexpr double kTol = 1e-8;
  FieldSolver solver(GridSpec(kTank, 0.01, kSigma));
  solver.Update({});
  const std::vector<ElectrodePair> rx = Receivers();
  const TransferResult t = solver.SolveTransfer({Emitter()}, rx);
  const TankCalibration cal(solver.model().grid, kSigma);
  const Eigen::MatrixXd corr =
      cal.Correction({ToCalibration(solver, Emitter())}, ToCalibration(solver, rx));
  std::printf("%-22s %12s %7s %11s %11s\n", "pair (h = 1 cm)", "R exact", "kappa", "err plain",
              "err calib.");
  for (size_t r = 0; r < rx.size(); ++r) {
    const ElectrodePair e = Emitter();
    const double exact = testing::NeumannBoxTransfer(kTank, kSigma, e.plus.p_W, e.minus.p_W,
                                                     rx[r].plus.p_W, rx[r].minus.p_W);
    const double plain = t.R(r, 0), calibrated = plain + corr(r, 0);
    std::printf("%-22s %12.6g %7.1f %11.2e %11.2e\n", rx[r].name.c_str(), exact,
                Cancellation(e, rx[r], exact), plain / exact - 1, calibrated / exact - 1);
    EXPECT_NEAR(calibrated / exact, 1.0, kTol) << rx[r].name;
  }
}

TEST(TankCalibration, CalibratedSelfResistanceIsThatOfSmallSpheres) {
  // self_R (with FieldSolver's sub-grid correction) + Correction(E, E) must be the
  // point-electrode self-resistance of the homogeneous tank: per electrode 1 / (4 pi sigma a)
  // plus the regular part, minus 2 G(E+, E-). Reference: the cosine series, its regular part
  // by the eps-Richardson limit of BoxGreen.RegularPartMatchesTheSeriesLimit (1e-6 of a
  // regular part that is ~1% of the total). Without the calibration: 2e-3 (tank_exact_test).
  constexpr double kTol = 1e-7;
  const Eigen::Vector3d u(1, 0, 0);
  auto regular = [&](const Eigen::Vector3d& x) {
    auto r_eps = [&](double eps) {
      return testing::NeumannBoxGreen(kTank, kSigma, x + eps * u, x - eps * u) -
             1 / (4 * kPi * kSigma * 2 * eps);
    };
    return (4 * r_eps(5e-4) - r_eps(1e-3)) / 3;
  };
  const std::vector<ElectrodePair> pairs = {
      Emitter(), Pair("C", {0.105, 0.045, 0.045}, {0.205, 0.115, 0.075}, 5e-4),
      Pair("odd", {0.0555, 0.0333, 0.1011}, {0.1613, 0.0791, 0.0588}, 2e-3)};
  FieldSolver solver(GridSpec(kTank, 0.01, kSigma));
  solver.Update({});
  const TransferResult t = solver.SolveTransfer(pairs, pairs);
  const TankCalibration cal(solver.model().grid, kSigma);
  const std::vector<CalibrationPair> cp = ToCalibration(solver, pairs);
  const Eigen::MatrixXd corr = cal.Correction(cp, cp);
  const Eigen::VectorXd self_corr = cal.SelfCorrection(cp);
  for (size_t e = 0; e < pairs.size(); ++e) {
    EXPECT_NEAR(self_corr[e], corr(e, e), 1e-12 * std::abs(corr(e, e)));  // same sums
    const ElectrodePair& p = pairs[e];
    double exact = -2 * testing::NeumannBoxGreen(kTank, kSigma, p.plus.p_W, p.minus.p_W);
    for (const Electrode* el : {&p.plus, &p.minus}) {
      exact += 1 / (4 * kPi * kSigma * el->radius) + regular(el->p_W);
    }
    const double calibrated = t.self_R(e) + self_corr[e];
    std::printf("self %-5s exact %.8g: error plain %.2e, calibrated %.2e\n", p.name.c_str(), exact,
                t.self_R(e) / exact - 1, calibrated / exact - 1);
    EXPECT_NEAR(calibrated / exact, 1.0, kTol) << p.name;
  }
}

TEST(TankCalibration, SheetPairsAndSelfResistancesAreExactIn2D) {
  // The 2D sheet (depth 5 cm): as above a consistency check of the calibrated transfer
  // resistances against the cosine series, and of the self-resistances (sub-grid correction +
  // Correction(E, E), which goes through the regular parts and the 5-point lattice's D2)
  // against line electrodes of radius a: -ln(a) / (2 pi sigma d) + regular part per
  // electrode, minus 2 G(E+, E-). Regular part by the eps-Richardson limit (1e-6 of it).
  constexpr double kTol = 1e-8, kSelfTol = 1e-7;
  constexpr double kDepth = 0.05;
  const Eigen::Vector2d sheet(0.32, 0.16);
  FieldSolver solver(GridSpec({0.32, 0.16, kDepth}, 0.01, kSigma, /*two_d=*/true));
  solver.Update({});
  std::vector<ElectrodePair> pairs;
  for (ElectrodePair p : Receivers()) {
    p.plus.p_W.z() = p.minus.p_W.z() = 0.5 * kDepth;
    pairs.push_back(p);
  }
  pairs.push_back(Pair("E", {0.04, 0.08, 0.025}, {0.12, 0.08, 0.025}));
  pairs.push_back(Pair("odd", {0.0555, 0.0333, 0.025}, {0.1613, 0.0791, 0.025}, 2e-3));
  const TransferResult t = solver.SolveTransfer(pairs, pairs);
  const TankCalibration cal(solver.model().grid, kSigma);
  const std::vector<CalibrationPair> cp = ToCalibration(solver, pairs);
  const Eigen::MatrixXd corr = cal.Correction(cp, cp);
  auto green = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return testing::NeumannSheetGreen(sheet, kSigma, kDepth, a, b);
  };
  const Eigen::Vector3d u(1, 0, 0);
  auto regular = [&](const Eigen::Vector3d& x) {
    auto r_eps = [&](double eps) {
      return green(x + eps * u, x - eps * u) + std::log(2 * eps) / (2 * kPi * kSigma * kDepth);
    };
    return (4 * r_eps(5e-4) - r_eps(1e-3)) / 3;
  };
  const size_t e = pairs.size() - 2;  // the emitter E
  for (size_t r = 0; r + 2 < pairs.size(); ++r) {
    const ElectrodePair &E = pairs[e], &Rx = pairs[r];
    const double exact = green(Rx.plus.p_W, E.plus.p_W) - green(Rx.plus.p_W, E.minus.p_W) -
                         green(Rx.minus.p_W, E.plus.p_W) + green(Rx.minus.p_W, E.minus.p_W);
    EXPECT_NEAR((t.R(r, e) + corr(r, e)) / exact, 1.0, kTol) << Rx.name;
  }
  for (size_t k = pairs.size() - 2; k < pairs.size(); ++k) {
    const ElectrodePair& p = pairs[k];
    double exact = -2 * green(p.plus.p_W, p.minus.p_W);
    for (const Electrode* el : {&p.plus, &p.minus}) {
      exact += -std::log(el->radius) / (2 * kPi * kSigma * kDepth) + regular(el->p_W);
    }
    const double calibrated = t.self_R(k) + cal.SelfCorrection({cp[k]})[0];
    std::printf("2D self %-4s exact %.8g: error plain %.2e, calibrated %.2e\n", p.name.c_str(),
                exact, t.self_R(k) / exact - 1, calibrated / exact - 1);
    EXPECT_NEAR(calibrated / exact, 1.0, kSelfTol) << p.name;
  }
}

// ---------------------------------------------------------------------------------------
// (d) An insulating sphere between the emitter and the receivers: calibrated R at h = 1 cm
// against the Richardson extrapolation of plain solves at 5 mm and 2.5 mm.

const Eigen::Vector3d kSphereCentre(0.16, 0.08, 0.06);
constexpr double kSphereRadius = 0.02;  // 2 cm from E- and from the nearest receiver electrode

struct Level {
  Eigen::VectorXd plain, calibrated;  // per receiver [ohm]
};

Level SolveWithSphere(double h, bool pfmg) {
  FieldSpec spec = GridSpec(kTank, h, kSigma);
  if (pfmg) {
    SolverStrategyOptions o;
    o.kind = SolverKind::kPfmg;
    o.pfmg.relative_tolerance = 1e-12;  // R to ~1e-8, far below the errors studied
    spec.solver_factory = MakeSolverFactory(o);
  }
  FieldSolver solver(spec);
  solver.Update({testing::Sphere("ball", kSphereCentre, kSphereRadius, 0.0)});
  const std::vector<ElectrodePair> rx = Receivers();
  const TransferResult t = solver.SolveTransfer({Emitter()}, rx);
  const TankCalibration cal(spec.grid, kSigma);
  const Eigen::MatrixXd corr =
      cal.Correction({ToCalibration(solver, Emitter())}, ToCalibration(solver, rx));
  return {t.R.col(0), t.R.col(0) + corr.col(0)};
}

class SphereCalibration : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    levels_ = {SolveWithSphere(0.01, false), SolveWithSphere(0.005, false),
               SolveWithSphere(0.0025, true)};
    reference_ = (4 * levels_[2].plain - levels_[1].plain) / 3;
    // A second extrapolation, from the calibrated solves (a different O(h^2) error term).
    reference_cal_ = (4 * levels_[2].calibrated - levels_[1].calibrated) / 3;
    const std::vector<ElectrodePair> rx = Receivers();
    const ElectrodePair e = Emitter();
    homogeneous_.resize(rx.size());
    for (size_t r = 0; r < rx.size(); ++r) {
      homogeneous_[r] = testing::NeumannBoxTransfer(kTank, kSigma, e.plus.p_W, e.minus.p_W,
                                                    rx[r].plus.p_W, rx[r].minus.p_W);
    }
    std::printf(
        "insulating sphere r = 2 cm at (0.16, 0.08, 0.06). ref = (4 R_2.5mm - R_5mm) / 3 of plain"
        " solves; 'sphere' = ref / R_hom - 1; errors relative to ref; 'cal/pert' = calibrated"
        " 1 cm error over the sphere's perturbation ref - R_hom; 'ref2' = the extrapolation of"
        " calibrated solves\n");
    std::printf("%-21s %10s %7s %9s %9s %9s %9s %9s %9s %9s %9s\n", "pair", "R ref", "sphere",
                "plain 1cm", "cal 1cm", "cal/pert", "plain 5mm", "cal 5mm", "plain2.5", "cal 2.5",
                "ref2");
    for (size_t r = 0; r < rx.size(); ++r) {
      const double ref = reference_[r];
      std::printf("%-21s %10.6g %7.3f %9.2e %9.2e %9.2e %9.2e %9.2e %9.2e %9.2e %9.2e\n",
                  rx[r].name.c_str(), ref, ref / homogeneous_[r] - 1, levels_[0].plain[r] / ref - 1,
                  levels_[0].calibrated[r] / ref - 1,
                  (levels_[0].calibrated[r] - ref) / (ref - homogeneous_[r]),
                  levels_[1].plain[r] / ref - 1, levels_[1].calibrated[r] / ref - 1,
                  levels_[2].plain[r] / ref - 1, levels_[2].calibrated[r] / ref - 1,
                  reference_cal_[r] / ref - 1);
    }
  }
  static double Perturbation(int r) { return reference_[r] / homogeneous_[r] - 1; }
  static std::vector<Level> levels_;  // h = 1 cm, 5 mm, 2.5 mm
  static Eigen::VectorXd reference_, reference_cal_;
  static std::vector<double> homogeneous_;  // exact R without the sphere [ohm]
};
std::vector<Level> SphereCalibration::levels_;
Eigen::VectorXd SphereCalibration::reference_, SphereCalibration::reference_cal_;
std::vector<double> SphereCalibration::homogeneous_;

// Uncertainty of the reference: the extrapolations of plain and of calibrated solves (whose
// h^2 error terms differ by the electrode error) agree to this; measured <= 3.3e-4.
constexpr double kReferenceTol = 1e-3;

TEST_F(SphereCalibration, TheTwoFineGridExtrapolationsAgree) {
  for (int r = 0; r < reference_.size(); ++r) {
    EXPECT_NEAR(reference_cal_[r] / reference_[r], 1.0, kReferenceTol) << Receivers()[r].name;
  }
}

TEST_F(SphereCalibration, CalibratedErrorIsTheGridErrorOfTheSpherePerturbation) {
  // With the electrode error removed, what is left at h = 1 cm is the grid's error in the
  // sphere's perturbation R - R_hom, at radius / h = 2 here: measured 0.8-6.4% of it
  // (sphere_test: < 0.6% at radius / h = 6; second order gives ~5% at radius / h = 2).
  // Without the calibration the error is up to 20% of R (oblique, kappa 146).
  constexpr double kPerturbationTol = 0.08;
  for (int r = 0; r < reference_.size(); ++r) {
    const double pert = std::abs(reference_[r] - homogeneous_[r]);
    EXPECT_LT(std::abs(levels_[0].calibrated[r] - reference_[r]),
              kPerturbationTol * pert + kReferenceTol * std::abs(reference_[r]))
        << Receivers()[r].name;
  }
}

TEST_F(SphereCalibration, PairsTheSphereBarelyPerturbsAreWithinATenthOfAPercent) {
  // Where the sphere changes R by < 1% (side by side), the calibrated 1 cm value meets the
  // issue's 0.1% target (measured 2.4e-4; plain: 0.9%).
  constexpr double kTol = 1e-3;
  int checked = 0;
  for (int r = 0; r < reference_.size(); ++r) {
    if (std::abs(Perturbation(r)) >= 0.01) continue;
    EXPECT_NEAR(levels_[0].calibrated[r] / reference_[r], 1.0, kTol) << Receivers()[r].name;
    ++checked;
  }
  EXPECT_EQ(checked, 2);
}

TEST_F(SphereCalibration, CalibratedErrorConvergesAtSecondOrder) {
  // Observed order between 5 mm and 2.5 mm for the pairs the sphere perturbs by > 10% (their
  // errors stand well above kReferenceTol); measured 1.87-2.0.
  constexpr double kMinOrder = 1.8;
  for (int r = 0; r < reference_.size(); ++r) {
    if (std::abs(Perturbation(r)) < 0.1) continue;
    const double e5 = levels_[1].calibrated[r] / reference_[r] - 1;
    const double e25 = levels_[2].calibrated[r] / reference_[r] - 1;
    EXPECT_GE(std::log2(std::abs(e5 / e25)), kMinOrder) << Receivers()[r].name;
  }
}

}  // namespace
}  // namespace shoal::field
