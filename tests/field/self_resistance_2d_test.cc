// The 2D sub-grid self-resistance correction (field_solver.h) against a line electrode of
// radius a in a Neumann sheet, summed exactly (tests/field/internal/neumann_box_green.h).

#include <gtest/gtest.h>

#include <cstdio>

#include "field/field_solver.h"
#include "tests/field/internal/field_test_util.h"
#include "tests/field/internal/neumann_box_green.h"

namespace shoal::field {
namespace {

const Eigen::Vector2d kSheet(0.32, 0.16);
constexpr double kDepth = 0.05, kSigma = 0.05;

// Exact: a line source's potential on its own surface is G at distance a (its regular part
// varies by O(a^2) there), so R = sum_e G(e + a, e) - 2 G(E+, E-).
double ExactSelf(const ElectrodePair& p) {
  double r = 0;
  for (const Electrode* e : {&p.plus, &p.minus}) {
    r += testing::NeumannSheetGreen(kSheet, kSigma, kDepth,
                                    e->p_W + Eigen::Vector3d(e->radius, 0, 0), e->p_W);
  }
  return r - 2 * testing::NeumannSheetGreen(kSheet, kSigma, kDepth, p.plus.p_W, p.minus.p_W);
}

TEST(NeumannSheetGreen, ExpansionsAlongBothAxesAgree) {
  const Eigen::Vector3d x(0.05, 0.07, 0), s(0.21, 0.12, 0);
  constexpr double kSeriesTol = 1e-10;
  EXPECT_NEAR(testing::NeumannSheetGreen(kSheet, kSigma, kDepth, x, s, 0) /
                  testing::NeumannSheetGreen(kSheet, kSigma, kDepth, x, s, 1),
              1.0, kSeriesTol);
}

TEST(SubgridSelfCorrection, SheetSelfResistanceMatchesLineElectrodes) {
  FieldSolver solver(testing::TankSpec({0.32, 0.16, kDepth}, 0.01, kSigma, true));
  solver.Update({});
  // At cell centres, at cell corners and at a general position (bilinear weights).
  const std::vector<ElectrodePair> pairs = {
      testing::Pair("centre", {0.105, 0.045, 0.02}, {0.205, 0.115, 0.02}, 1e-3),
      testing::Pair("corner", {0.10, 0.05, 0.02}, {0.20, 0.11, 0.02}, 2e-3),
      testing::Pair("general", {0.1033, 0.0471, 0.02}, {0.2172, 0.1089, 0.02}, 5e-4)};
  const TransferResult t = solver.SolveTransfer(pairs, {});
  // The ln(h/a) singularity is replaced exactly; what is left is the O(h^2) error of the
  // mutual and wall terms, small against the self terms (~ln(L/a)): 0.5%.
  constexpr double kSelfTol = 5e-3;
  for (size_t i = 0; i < pairs.size(); ++i) {
    const double exact = ExactSelf(pairs[i]);
    EXPECT_NEAR(t.self_R[i] / exact, 1.0, kSelfTol) << pairs[i].name;
    std::printf("%-8s exact %.6g ohm, corrected %.3e, uncorrected grid %.3e\n",
                pairs[i].name.c_str(), exact, t.self_R[i] / exact - 1,
                t.self_R_grid[i] / exact - 1);
  }
}

TEST(SubgridSelfCorrection, ContactResistanceAddsPerElectrode) {
  FieldSolver solver(testing::TankSpec({0.32, 0.16, kDepth}, 0.01, kSigma, true));
  solver.Update({});
  ElectrodePair p = testing::Pair("p", {0.105, 0.045, 0.02}, {0.205, 0.115, 0.02});
  const double base = solver.SolveTransfer({p}, {}).self_R[0];
  p.plus.contact_resistance = 120;
  p.minus.contact_resistance = 30;
  EXPECT_NEAR(solver.SolveTransfer({p}, {}).self_R[0] - base, 150, 1e-9);
}

}  // namespace
}  // namespace shoal::field
