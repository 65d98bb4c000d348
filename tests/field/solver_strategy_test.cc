#include "field/solver_strategy.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"

namespace shoal::field {
namespace {

using ::testing::HasSubstr;

TEST(SolverKind, ToStringAndParseRoundTrip) {
  for (SolverKind k :
       {SolverKind::kAuto, SolverKind::kCholmod, SolverKind::kPfmg, SolverKind::kMultigrid}) {
    EXPECT_EQ(ParseSolverKind(ToString(k)), k);
  }
  EXPECT_EQ(ToString(SolverKind::kPfmg), "pfmg");
  EXPECT_EQ(ToString(SolverKind::kMultigrid), "multigrid");
}

TEST(SolverKind, ParseRejectsUnknownNameWithLocationAndAllowedNames) {
  try {
    ParseSolverKind("amg", SourceLocation{"scenes/a.toml", 12, 10});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("scenes/a.toml:12:10: "));
    EXPECT_THAT(e.what(), HasSubstr("'amg'"));
    EXPECT_THAT(e.what(), HasSubstr("auto, cholmod, pfmg, multigrid"));
  }
}

TEST(SolverKind, ParseIsCaseSensitive) {
  EXPECT_THROW(ParseSolverKind("PFMG"), InputError);
}

// CHOLMOD's symbolic analysis (METIS) reported nnz(L) = 5.272e6 and 3.72e9 flops for the
// 32^3 7-point operator, 4.156e7 / 6.39e10 for 100x50x30, 1.971e6 / 2.626e8 for 256^2 (AMD);
// measured once on this machine with cholmod_l_analyze (docs/solver-tolerance.md). The model
// was fitted to 14 such grids; it must stay within its stated band on these.
TEST(EstimateSolverCosts, FactorSizeWithinCalibrationBandOfCholmodAnalysis) {
  struct Case {
    int nx, ny, nz;
    double nnz, flops;
  };
  constexpr double kBand = 0.40;  // stated accuracy -27/+30 % (flops), with margin
  for (const Case& c : {Case{32, 32, 32, 5.272e6, 3.72e9}, Case{100, 50, 30, 4.156e7, 6.39e10},
                        Case{256, 256, 1, 1.971e6, 2.626e8}}) {
    const SolverEstimates e = EstimateSolverCosts(c.nx, c.ny, c.nz, 4);
    EXPECT_LT(std::abs(std::log(e.cholmod_factor_nonzeros / c.nnz)), std::log(1 + kBand))
        << c.nx << "x" << c.ny << "x" << c.nz << ": est " << e.cholmod_factor_nonzeros;
    EXPECT_LT(std::abs(std::log(e.cholmod_factor_flops / c.flops)), std::log(1 + kBand))
        << c.nx << "x" << c.ny << "x" << c.nz << ": est " << e.cholmod_factor_flops;
  }
}

TEST(EstimateSolverCosts, FactorGrowsFasterIn3DThan2D) {
  // Nested dissection: nnz(L) ~ N log N in 2D, ~ N^(4/3) in 3D. Doubling each axis multiplies
  // N by 4 (2D) or 8 (3D): nnz(L) by ~4.5 (2D) and by 2^4 = 16 (3D).
  const double r2 = EstimateSolverCosts(512, 512, 1, 1).cholmod_factor_nonzeros /
                    EstimateSolverCosts(256, 256, 1, 1).cholmod_factor_nonzeros;
  const double r3 = EstimateSolverCosts(64, 64, 64, 1).cholmod_factor_nonzeros /
                    EstimateSolverCosts(32, 32, 32, 1).cholmod_factor_nonzeros;
  EXPECT_GT(r2, 4.0);
  EXPECT_LT(r2, 5.5);
  EXPECT_GT(r3, 13.0);
  EXPECT_LT(r3, 19.0);
}

TEST(ChooseSolver, TwoDimensionalGridGetsCholmod) {
  const SolverChoice c = ChooseSolver({}, 256, 256, 1);
  EXPECT_EQ(c.kind, SolverKind::kCholmod);
  EXPECT_THAT(c.reason, HasSubstr("2D 256x256 = 65536 cells: CHOLMOD"));
}

TEST(ChooseSolver, SmallTwoDimensionalChangeUsesUpdowns) {
  SolverStrategyOptions o;
  o.changed_cells_per_update = 20;  // 60 rank-1 terms <= max_updown_rank 400
  EXPECT_TRUE(ChooseSolver(o, 256, 256, 1).use_updown);
  o.changed_cells_per_update = 1000;
  EXPECT_FALSE(ChooseSolver(o, 256, 256, 1).use_updown);
}

TEST(ChooseSolver, LargeThreeDimensionalGridGetsMultigridBecauseOfFactorMemory) {
  // 128^3: CHOLMOD reports nnz(L) = 2.17e9, i.e. > 17 GB of factor.
  const SolverChoice c = ChooseSolver({}, 128, 128, 128);
  EXPECT_EQ(c.kind, SolverKind::kMultigrid);
  EXPECT_THAT(c.reason,
              HasSubstr("3D 128x128x128 = 2097152 cells: multigrid-PCG (CHOLMOD factor est."));
  EXPECT_THAT(c.reason, HasSubstr("> 1.0 GB budget"));
}

TEST(ChooseSolver, ChangingTankGeometryGetsMultigridOnTimeEstimate) {
  // 100x50x30 fits in the 1 GB budget (factor ~0.5 GB) but a refactorisation costs seconds.
  const SolverChoice c = ChooseSolver({}, 100, 50, 30);
  EXPECT_EQ(c.kind, SolverKind::kMultigrid);
  EXPECT_THAT(c.reason, HasSubstr("per update vs CHOLMOD refactorisation"));
  EXPECT_LT(c.estimates.cholmod_factor_bytes, 1e9);
}

TEST(ChooseSolver, StaticThreeDimensionalGeometryWithinBudgetGetsCholmod) {
  SolverStrategyOptions o;
  o.changed_cells_per_update = 0;
  const SolverChoice c = ChooseSolver(o, 100, 50, 30);
  EXPECT_EQ(c.kind, SolverKind::kCholmod);
  EXPECT_THAT(c.reason, HasSubstr("static geometry"));
}

TEST(ChooseSolver, TinyThreeDimensionalGridGetsCholmod) {
  // 6^3: the factor is tiny and refactorises in ~50 us, less than a multigrid rebuild + solves.
  EXPECT_EQ(ChooseSolver({}, 6, 6, 6).kind, SolverKind::kCholmod);
}

TEST(ChooseSolver, ManualOverrideWinsOverRule) {
  SolverStrategyOptions o;
  o.kind = SolverKind::kPfmg;
  EXPECT_EQ(ChooseSolver(o, 64, 64, 1).kind, SolverKind::kPfmg);
  o.kind = SolverKind::kMultigrid;
  EXPECT_EQ(ChooseSolver(o, 64, 64, 1).kind, SolverKind::kMultigrid);
  o.kind = SolverKind::kCholmod;
  const SolverChoice c = ChooseSolver(o, 128, 128, 128);
  EXPECT_EQ(c.kind, SolverKind::kCholmod);
  EXPECT_THAT(c.reason, HasSubstr("requested"));
}

TEST(ChooseSolver, InvalidOptionsThrowInputErrorNamingTheField) {
  SolverStrategyOptions o;
  o.rhs_per_update = 0;
  try {
    ChooseSolver(o, 10, 10, 10);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("solver.rhs_per_update = 0"));
  }
  EXPECT_THROW(ChooseSolver({}, 0, 10, 10), InputError);
}

TEST(MakeSolverFactory, MakesTheChosenSolverKind) {
  const LinearSolverFactory factory = MakeSolverFactory({});
  FaceSystem big3d;
  big3d.nx = big3d.ny = big3d.nz = 128;
  FaceSystem sheet;
  sheet.nx = sheet.ny = 64;
  sheet.nz = 1;
  EXPECT_NE(dynamic_cast<MultigridSolver*>(factory(big3d).get()), nullptr);
  EXPECT_NE(dynamic_cast<CholmodSolver*>(factory(sheet).get()), nullptr);
  SolverStrategyOptions pfmg;
  pfmg.kind = SolverKind::kPfmg;
  EXPECT_NE(dynamic_cast<PfmgSolver*>(MakeSolverFactory(pfmg)(sheet).get()), nullptr);
}

}  // namespace
}  // namespace shoal::field
