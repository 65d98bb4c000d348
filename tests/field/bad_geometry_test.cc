// Bad geometry gives a clear error, never a wrong number.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "field/cholmod_solver.h"
#include "field/field_solver.h"
#include "tests/field/internal/field_test_util.h"

namespace shoal::field {
namespace {

using ::testing::HasSubstr;
using testing::Pair;

FieldSpec Spec() { return testing::TankSpec({0.3, 0.16, 0.12}, 0.01, 0.05); }
const ElectrodePair kGood = Pair("G", {0.03, 0.03, 0.03}, {0.06, 0.03, 0.03});

TEST(BadGeometry, ElectrodeInsideAnInsulatorIsAnInputErrorNamingBoth) {
  FieldSolver solver(Spec());
  solver.Update({testing::Sphere("rock", {0.15, 0.08, 0.06}, 0.03, 0.0)});
  ElectrodePair bad = Pair("P", {0.15, 0.08, 0.06}, {0.25, 0.08, 0.06});
  bad.plus.where = {"scene.toml", 12, 5};
  try {
    solver.SolveTransfer({bad}, {kGood});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("scene.toml:12:5:"));
    EXPECT_THAT(e.what(), HasSubstr("'P+'"));
    EXPECT_THAT(e.what(), HasSubstr("inside the insulator 'rock'"));
  }
}

TEST(BadGeometry, ElectrodeOutsideTheWaterIsAnInputError) {
  FieldSolver solver(Spec());
  solver.Update({});
  try {
    solver.SolveTransfer({kGood}, {Pair("R", {0.1, 0.1, 0.13}, {0.1, 0.12, 0.05})});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'R+'"));
    EXPECT_THAT(e.what(), HasSubstr("outside the water"));
  }
}

// An insulating wall across the whole tank at x in [0.2, 0.22] seals off x > 0.22.
std::vector<Shape> Wall() {
  return {testing::Box("wall", {0.21, 0.08, 0.06}, {0.01, 0.2, 0.2}, 0.0)};
}

TEST(BadGeometry, ElectrodeInASealedPocketIsAnInputError) {
  FieldSolver solver(Spec());
  solver.Update(Wall());
  EXPECT_EQ(solver.map().sealed_pockets, 1);
  try {
    solver.SolveTransfer({kGood}, {Pair("S", {0.26, 0.08, 0.06}, {0.28, 0.08, 0.06})});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'S+'"));
    EXPECT_THAT(e.what(), HasSubstr("sealed off"));
  }
}

TEST(BadGeometry, PocketWithoutElectrodesIsDroppedAndTheRestSolves) {
  FieldSolver solver(Spec());
  solver.Update(Wall());
  const Grid& g = solver.model().grid;
  EXPECT_EQ(solver.map().cell_state[g.CellIndex(27, 8, 6)], CellState::kSealedPocket);
  EXPECT_EQ(solver.map().system.active[g.CellIndex(27, 8, 6)], 0);
  const TransferResult t =
      solver.SolveTransfer({kGood}, {Pair("R", {0.1, 0.1, 0.06}, {0.15, 0.1, 0.06})});
  EXPECT_TRUE(t.R.allFinite());
}

TEST(BadGeometry, GridTooLargeForMemoryIsRefusedWithTheEstimate) {
  FieldSpec spec;
  spec.grid = MakeTankGrid(Eigen::Vector3d::Zero(), {20, 10, 10}, 0.01, false);  // 2e9 cells
  spec.memory_limit_bytes = 64e9;
  try {
    FieldSolver solver(spec);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("2000000000 cells needs about"));
    EXPECT_THAT(e.what(), HasSubstr("GB"));
    EXPECT_THAT(e.what(), HasSubstr("limit of 64 GB"));
  }
}

TEST(BadGeometry, FactorTooLargeForTheLimitIsANumericalErrorWithTheEstimate) {
  FieldSpec spec = Spec();
  CholmodOptions options;
  options.memory_limit_bytes = 1e6;
  spec.solver_factory = MakeCholmodFactory(options);
  FieldSolver solver(spec);
  try {
    solver.Update({});
    FAIL();
  } catch (const NumericalError& e) {
    EXPECT_THAT(e.what(), HasSubstr("would need about"));
  }
}

TEST(BadGeometry, WaterConductivityOutOfRangeIsAnInputError) {
  FieldSpec spec = Spec();
  spec.water_conductivity = 10;
  spec.where = {"scene.toml", 3, 1};
  try {
    FieldSolver solver(spec);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("scene.toml:3:1:"));
    EXPECT_THAT(e.what(), HasSubstr("[0.005, 5]"));
  }
}

TEST(BadGeometry, CoincidentPairElectrodesAreAnInputError) {
  FieldSolver solver(Spec());
  solver.Update({});
  EXPECT_THROW(solver.SolveTransfer({Pair("Z", {0.1, 0.1, 0.1}, {0.1, 0.1, 0.1})}, {}), InputError);
}

TEST(BadGeometry, TankFilledByAnObstacleIsANumericalError) {
  FieldSolver solver(Spec());
  EXPECT_THROW(solver.Update({testing::Box("block", {0.15, 0.08, 0.06}, {1, 1, 1}, 0.0)}),
               NumericalError);
}

}  // namespace
}  // namespace shoal::field
