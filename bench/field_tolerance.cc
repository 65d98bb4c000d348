// The tolerance study of the iterative field solvers: which PCG relative residual
// ||b - A x|| / ||b|| gives transfer resistances R (receiver pair x emitter pair) within 1e-6
// relative of a direct solve? Run for hypre's PFMG-PCG (PfmgOptions::relative_tolerance) and
// then for shoal's own multigrid-PCG (MultigridOptions::relative_tolerance).
//
//   build-x/bench/field_tolerance            # prints the Markdown tables of
//                                            # docs/solver-tolerance.md (PFMG, then multigrid)
//
// Problems: uniform water (0.05 S/m, 1 cm cells) with the central insulating block of
// bench/field_synthetic.h; 4 emitter and 16 receiver pairs of point electrodes 10 cells apart
// spread over the tank (near and far pairs: |R| spans four orders of magnitude). Reference:
// CHOLMOD (supernodal Cholesky, relative residual ~1e-15). Each tolerance is measured twice:
// a cold solve (zero initial guess), and a warm one after the block moved one cell along x
// (the step of a simulation: Update, then Solve from the previous field, which was solved at
// the same tolerance). The electrodes stay clear of both block positions.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "bench/field_synthetic.h"
#include "common/error.h"
#include "field/cholmod_solver.h"
#include "field/multigrid_solver.h"
#include "field/pfmg_solver.h"

namespace {

using shoal::bench::CellPair;

struct Problem {
  const char* name;
  int nx, ny, nz;
};

constexpr double kTarget = 1e-6;  // required relative accuracy of every R entry
constexpr double kTolerances[] = {1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12};

/// One problem set up once for all solver studies: both block positions, the electrodes and
/// the CHOLMOD reference R of each position (16 receivers x 4 emitters) [ohm].
struct Case {
  const char* name;
  bool three_d;
  shoal::field::FaceSystem s, moved;
  std::vector<CellPair> receivers;
  Eigen::MatrixXd b;  // emitter currents, num_cells x 4 [A]
  std::vector<int> changed;
  Eigen::MatrixXd r_ref, r_ref_moved;
};

Case MakeCase(const Problem& p) {
  Case c;
  c.name = p.name;
  c.three_d = p.nz > 1;
  const shoal::bench::CellBlock block = shoal::bench::CentralBlock(p.nx, p.ny, p.nz);
  c.s = shoal::bench::TankWithBlock(p.nx, p.ny, p.nz, block);
  c.moved = shoal::bench::TankWithBlock(p.nx, p.ny, p.nz, block.ShiftedX(1));
  shoal::bench::CellBlock swept = block;
  swept.hi[0] += 1;
  const shoal::field::FaceSystem clear = shoal::bench::TankWithBlock(p.nx, p.ny, p.nz, swept);
  const std::vector<CellPair> emitters = shoal::bench::SpreadPairs(clear, 4, 10, 0);
  c.receivers = shoal::bench::SpreadPairs(clear, 16, 10, 1);
  c.b = shoal::bench::EmitterCurrents(c.s, emitters);
  c.changed = shoal::bench::DiffCells(c.s, c.moved);

  auto reference = [&](const shoal::field::FaceSystem& system) {
    shoal::field::CholmodOptions direct_options;
    direct_options.update_policy = shoal::field::CholmodUpdatePolicy::kRefactor;
    shoal::field::CholmodSolver direct(direct_options);
    direct.Setup(system);
    Eigen::MatrixXd phi_ref;
    direct.Solve(c.b, &phi_ref);
    return Eigen::MatrixXd(shoal::bench::TransferFrom(phi_ref, c.receivers));
  };
  c.r_ref = reference(c.s);
  c.r_ref_moved = reference(c.moved);
  return c;
}

double WorstRelative(const Eigen::MatrixXd& r, const Eigen::MatrixXd& ref) {
  double worst = 0;
  for (Eigen::Index i = 0; i < r.size(); ++i)
    worst = std::max(worst, std::abs(r(i) - ref(i)) / std::abs(ref(i)));
  return worst;
}

/// Prints the study's table for one iterative solver (`Solver` constructed from `Options`, whose
/// relative_tolerance is swept) and the loosest passing tolerance per dimension. A tolerance at
/// which the solver throws NumericalError (not converged within max_iterations) gets a row
/// saying so and does not count against looser tolerances: it says nothing about their R.
template <typename Solver, typename Options>
void RunStudy(const std::vector<Case>& cases) {
  // Worst relative R error per tolerance over the problems of each dimension (0: 2D, 1: 3D).
  std::vector<double> worst_over_problems[2] = {std::vector<double>(std::size(kTolerances), 0.0),
                                                std::vector<double>(std::size(kTolerances), 0.0)};
  // Tolerances at which a solve threw NumericalError, per dimension.
  std::vector<bool> failed[2] = {std::vector<bool>(std::size(kTolerances), false),
                                 std::vector<bool>(std::size(kTolerances), false)};

  std::printf(
      "| problem | PCG tol | iterations / RHS cold | max rel. error of R cold |"
      " max error / largest R cold | iterations / RHS warm | max rel. error of R warm |\n"
      "|---|---|---|---|---|---|---|\n");
  for (const Case& c : cases) {
    const Eigen::MatrixXd& b = c.b;
    const int dim = c.three_d ? 1 : 0;
    for (size_t t = 0; t < std::size(kTolerances); ++t) {
      Options options;
      options.relative_tolerance = kTolerances[t];
      Solver solver(options);
      solver.Setup(c.s);
      Eigen::MatrixXd phi;
      try {
        solver.Solve(b, &phi);
      } catch (const shoal::NumericalError& e) {
        failed[dim][t] = true;
        std::printf("| %s | %.0e | cold solve failed: %s | | | | |\n", c.name, kTolerances[t],
                    e.what());
        continue;
      }
      const Eigen::MatrixXd r = shoal::bench::TransferFrom(phi, c.receivers);
      double worst = 0, worst_scaled = 0;
      for (Eigen::Index e = 0; e < r.cols(); ++e) {
        const double column_max = c.r_ref.col(e).cwiseAbs().maxCoeff();
        for (Eigen::Index q = 0; q < r.rows(); ++q) {
          const double err = std::abs(r(q, e) - c.r_ref(q, e));
          worst = std::max(worst, err / std::abs(c.r_ref(q, e)));
          worst_scaled = std::max(worst_scaled, err / column_max);
        }
      }
      const double cold_iterations = static_cast<double>(solver.stats().iterations) / b.cols();
      // Warm: the block moves one cell, the solver updates and starts from this field.
      solver.Update(c.moved, c.changed);
      const long before = solver.stats().iterations;
      try {
        solver.Solve(b, &phi);
      } catch (const shoal::NumericalError& e) {
        failed[dim][t] = true;
        std::printf("| %s | %.0e | %.1f | %.2e | %.2e | warm solve failed: %s | |\n", c.name,
                    kTolerances[t], cold_iterations, worst, worst_scaled, e.what());
        continue;
      }
      const double warm_iterations =
          static_cast<double>(solver.stats().iterations - before) / b.cols();
      const double warm =
          WorstRelative(shoal::bench::TransferFrom(phi, c.receivers), c.r_ref_moved);
      double& dim_worst = worst_over_problems[dim][t];
      dim_worst = std::max({dim_worst, worst, warm});
      std::printf("| %s | %.0e | %.1f | %.2e | %.2e | %.1f | %.2e |\n", c.name, kTolerances[t],
                  cold_iterations, worst, worst_scaled, warm_iterations, warm);
    }
    std::printf("| %s | (range of R) | | smallest R: %.3g ohm | largest R: %.3g ohm | | |\n",
                c.name, c.r_ref.cwiseAbs().minCoeff(), c.r_ref.cwiseAbs().maxCoeff());
  }
  for (int dim = 1; dim >= 0; --dim) {
    double loosest = 0;
    for (size_t t = 0; t < std::size(kTolerances); ++t) {
      bool all_finer_ok = !failed[dim][t];
      for (size_t u = t; u < std::size(kTolerances); ++u)
        all_finer_ok &= failed[dim][u] || worst_over_problems[dim][u] <= kTarget;
      if (all_finer_ok) {
        loosest = kTolerances[t];
        break;
      }
    }
    std::printf(
        "\nLoosest tolerance with every R entry within %.0e relative, cold and warm, on"
        " every %s problem: %.0e\n",
        kTarget, dim == 1 ? "3D" : "2D", loosest);
  }
}

}  // namespace

int main() {
  const Problem problems[] = {{"3D 100x50x30 (1 cm tank)", 100, 50, 30},
                              {"3D 64x32x24", 64, 32, 24},
                              {"2D 256x256", 256, 256, 1}};
  std::vector<Case> cases;
  for (const Problem& p : problems) cases.push_back(MakeCase(p));

  RunStudy<shoal::field::PfmgSolver, shoal::field::PfmgOptions>(cases);
  std::printf(
      "\nMultigrid-PCG (shoal's own, field/multigrid_solver.h;"
      " MultigridOptions::relative_tolerance):\n\n");
  RunStudy<shoal::field::MultigridSolver, shoal::field::MultigridOptions>(cases);
  return 0;
}
