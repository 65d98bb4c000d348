#include "field/grid.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace shoal::field {
namespace {

using ::testing::HasSubstr;

TEST(MakeTankGrid, CountsCellsAndPlacesCentres) {
  const Grid g =
      MakeTankGrid(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0.3, 0.2, 0.1), 0.05, false);
  EXPECT_EQ(g.nx, 6);
  EXPECT_EQ(g.ny, 4);
  EXPECT_EQ(g.nz, 2);
  EXPECT_TRUE((g.CellCentre_W(0, 0, 0) - Eigen::Vector3d(1.025, 2.025, 3.025)).norm() < 1e-12);
  EXPECT_EQ(g.CellIjk(g.CellIndex(5, 3, 1)), (std::array<int, 3>{5, 3, 1}));
}

TEST(MakeTankGrid, TwoDimensionalSheetKeepsTheDepth) {
  const Grid g = MakeTankGrid(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.4, 0.2, 0.07), 0.01, true);
  EXPECT_EQ(g.nz, 1);
  EXPECT_TRUE(g.is_2d());
  EXPECT_DOUBLE_EQ(g.sheet_depth, 0.07);
  EXPECT_DOUBLE_EQ(g.CellCentre_W(0, 0, 0).z(), 0.035);
}

TEST(MakeTankGrid, RejectsASizeThatIsNotAWholeNumberOfCells) {
  try {
    MakeTankGrid(Eigen::Vector3d::Zero(), Eigen::Vector3d(1.0, 0.5, 0.3), 0.007, false,
                 {"tank.toml", 4, 2});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("tank.toml:4:2:"));
    EXPECT_THAT(e.what(), HasSubstr("whole number"));
  }
}

TEST(MakeTankGrid, RejectsNonPositiveCellSize) {
  EXPECT_THROW(MakeTankGrid(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 1, 1), 0.0, false),
               InputError);
}

TEST(MakeTankGrid, RejectsMoreCellsThanAnIntCanIndex) {
  try {
    MakeTankGrid(Eigen::Vector3d::Zero(), Eigen::Vector3d(20, 20, 20), 0.01, false);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("8000000000 cells"));
  }
}

}  // namespace
}  // namespace shoal::field
