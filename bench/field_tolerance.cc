// The PFMG tolerance study: which PCG relative residual ||b - A x|| / ||b|| gives transfer
// resistances R (receiver pair x emitter pair) within 1e-6 relative of a direct solve?
//
//   build-x/bench/field_tolerance            # prints the Markdown table of
//                                            # docs/solver-tolerance.md
//
// Problems: uniform water (0.05 S/m, 1 cm cells) with the central insulating block of
// bench/field_synthetic.h; 4 emitter and 16 receiver pairs of point electrodes 10 cells apart
// spread over the tank (near and far pairs: |R| spans four orders of magnitude). Reference:
// CHOLMOD (supernodal Cholesky, relative residual ~1e-15). Each tolerance is measured twice:
// a cold PFMG solve (zero initial guess), and a warm one after the block moved one cell along
// x (the step of a simulation: Update, then Solve from the previous field, which was solved at
// the same tolerance). The electrodes stay clear of both block positions.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "bench/field_synthetic.h"
#include "field/cholmod_solver.h"
#include "field/pfmg_solver.h"

namespace {

using shoal::bench::CellPair;

struct Problem {
  const char* name;
  int nx, ny, nz;
};

constexpr double kTarget = 1e-6;  // required relative accuracy of every R entry

}  // namespace

int main() {
  const Problem problems[] = {{"3D 100x50x30 (1 cm tank)", 100, 50, 30},
                              {"3D 64x32x24", 64, 32, 24},
                              {"2D 256x256", 256, 256, 1}};
  const double tolerances[] = {1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12};
  // Worst relative R error per tolerance over the problems of each dimension (0: 2D, 1: 3D).
  std::vector<double> worst_over_problems[2] = {std::vector<double>(std::size(tolerances), 0.0),
                                                std::vector<double>(std::size(tolerances), 0.0)};

  std::printf(
      "| problem | PCG tol | iterations / RHS cold | max rel. error of R cold |"
      " max error / largest R cold | iterations / RHS warm | max rel. error of R warm |\n"
      "|---|---|---|---|---|---|---|\n");
  for (const Problem& p : problems) {
    const shoal::bench::CellBlock block = shoal::bench::CentralBlock(p.nx, p.ny, p.nz);
    const shoal::field::FaceSystem s = shoal::bench::TankWithBlock(p.nx, p.ny, p.nz, block);
    const shoal::field::FaceSystem moved =
        shoal::bench::TankWithBlock(p.nx, p.ny, p.nz, block.ShiftedX(1));
    shoal::bench::CellBlock swept = block;
    swept.hi[0] += 1;
    const shoal::field::FaceSystem clear = shoal::bench::TankWithBlock(p.nx, p.ny, p.nz, swept);
    const std::vector<CellPair> emitters = shoal::bench::SpreadPairs(clear, 4, 10, 0);
    const std::vector<CellPair> receivers = shoal::bench::SpreadPairs(clear, 16, 10, 1);
    const Eigen::MatrixXd b = shoal::bench::EmitterCurrents(s, emitters);
    const std::vector<int> changed = shoal::bench::DiffCells(s, moved);

    auto reference = [&](const shoal::field::FaceSystem& system) {
      shoal::field::CholmodOptions direct_options;
      direct_options.update_policy = shoal::field::CholmodUpdatePolicy::kRefactor;
      shoal::field::CholmodSolver direct(direct_options);
      direct.Setup(system);
      Eigen::MatrixXd phi_ref;
      direct.Solve(b, &phi_ref);
      return Eigen::MatrixXd(shoal::bench::TransferFrom(phi_ref, receivers));
    };
    const Eigen::MatrixXd r_ref = reference(s);
    const Eigen::MatrixXd r_ref_moved = reference(moved);
    auto worst_relative = [](const Eigen::MatrixXd& r, const Eigen::MatrixXd& ref) {
      double worst = 0;
      for (Eigen::Index i = 0; i < r.size(); ++i)
        worst = std::max(worst, std::abs(r(i) - ref(i)) / std::abs(ref(i)));
      return worst;
    };

    for (size_t t = 0; t < std::size(tolerances); ++t) {
      shoal::field::PfmgOptions options;
      options.relative_tolerance = tolerances[t];
      shoal::field::PfmgSolver pfmg(options);
      pfmg.Setup(s);
      Eigen::MatrixXd phi;
      pfmg.Solve(b, &phi);
      const Eigen::MatrixXd r = shoal::bench::TransferFrom(phi, receivers);
      double worst = 0, worst_scaled = 0;
      for (Eigen::Index e = 0; e < r.cols(); ++e) {
        const double column_max = r_ref.col(e).cwiseAbs().maxCoeff();
        for (Eigen::Index q = 0; q < r.rows(); ++q) {
          const double err = std::abs(r(q, e) - r_ref(q, e));
          worst = std::max(worst, err / std::abs(r_ref(q, e)));
          worst_scaled = std::max(worst_scaled, err / column_max);
        }
      }
      const double cold_iterations = static_cast<double>(pfmg.stats().iterations) / b.cols();
      // Warm: the block moves one cell, the solver updates and starts from this field.
      pfmg.Update(moved, changed);
      const long before = pfmg.stats().iterations;
      pfmg.Solve(b, &phi);
      const double warm_iterations =
          static_cast<double>(pfmg.stats().iterations - before) / b.cols();
      const double warm = worst_relative(shoal::bench::TransferFrom(phi, receivers), r_ref_moved);
      double& dim_worst = worst_over_problems[p.nz > 1 ? 1 : 0][t];
      dim_worst = std::max({dim_worst, worst, warm});
      std::printf("| %s | %.0e | %.1f | %.2e | %.2e | %.1f | %.2e |\n", p.name, tolerances[t],
                  cold_iterations, worst, worst_scaled, warm_iterations, warm);
    }
    std::printf("| %s | (range of R) | | smallest R: %.3g ohm | largest R: %.3g ohm | | |\n",
                p.name, r_ref.cwiseAbs().minCoeff(), r_ref.cwiseAbs().maxCoeff());
  }
  for (int dim = 1; dim >= 0; --dim) {
    double loosest = 0;
    for (size_t t = 0; t < std::size(tolerances); ++t) {
      bool all_finer_ok = true;
      for (size_t u = t; u < std::size(tolerances); ++u)
        all_finer_ok &= worst_over_problems[dim][u] <= kTarget;
      if (all_finer_ok) {
        loosest = tolerances[t];
        break;
      }
    }
    std::printf(
        "\nLoosest tolerance with every R entry within %.0e relative, cold and warm, on"
        " every %s problem: %.0e\n",
        kTarget, dim == 1 ? "3D" : "2D", loosest);
  }
  return 0;
}
