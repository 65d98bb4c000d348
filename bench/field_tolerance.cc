// The PFMG tolerance study: which PCG relative residual ||b - A x|| / ||b|| gives transfer
// resistances R (receiver pair x emitter pair) within 1e-6 relative of a direct solve?
//
//   build-x/bench/field_tolerance            # prints the Markdown table of
//                                            # docs/solver-tolerance.md
//
// Problems: uniform water (0.05 S/m, 1 cm cells) with the central insulating block of
// bench/field_synthetic.h; 4 emitter and 16 receiver pairs of point electrodes 10 cells apart
// spread over the tank (near and far pairs: |R| spans four orders of magnitude). Reference:
// CHOLMOD (supernodal Cholesky, relative residual ~1e-15). Each tolerance is a cold PFMG
// solve (zero initial guess), the worst case for a given tolerance.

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
  std::vector<double> worst_over_problems(std::size(tolerances), 0.0);

  std::printf("| problem | PCG tol | iterations / RHS | max rel. error of R | max error / largest R"
              " of the emitter |\n|---|---|---|---|---|\n");
  for (const Problem& p : problems) {
    const shoal::field::FaceSystem s = shoal::bench::TankWithBlock(
        p.nx, p.ny, p.nz, shoal::bench::CentralBlock(p.nx, p.ny, p.nz));
    const std::vector<CellPair> emitters = shoal::bench::SpreadPairs(s, 4, 10, 0);
    const std::vector<CellPair> receivers = shoal::bench::SpreadPairs(s, 16, 10, 1);
    const Eigen::MatrixXd b = shoal::bench::EmitterCurrents(s, emitters);

    shoal::field::CholmodOptions direct_options;
    direct_options.update_policy = shoal::field::CholmodUpdatePolicy::kRefactor;
    shoal::field::CholmodSolver direct(direct_options);
    direct.Setup(s);
    Eigen::MatrixXd phi_ref;
    direct.Solve(b, &phi_ref);
    const Eigen::MatrixXd r_ref = shoal::bench::TransferFrom(phi_ref, receivers);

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
      worst_over_problems[t] = std::max(worst_over_problems[t], worst);
      std::printf("| %s | %.0e | %.1f | %.2e | %.2e |\n", p.name, tolerances[t],
                  static_cast<double>(pfmg.stats().iterations) / b.cols(), worst, worst_scaled);
    }
    std::printf("| %s | (range of R) | | smallest R: %.3g ohm | largest R: %.3g ohm |\n", p.name,
                r_ref.cwiseAbs().minCoeff(), r_ref.cwiseAbs().maxCoeff());
  }
  double loosest = 0;
  for (size_t t = 0; t < std::size(tolerances); ++t) {
    bool all_finer_ok = true;
    for (size_t u = t; u < std::size(tolerances); ++u) all_finer_ok &= worst_over_problems[u] <= kTarget;
    if (all_finer_ok) {
      loosest = tolerances[t];
      break;
    }
  }
  std::printf("\nLoosest tolerance with every R entry within %.0e relative on every problem: %.0e\n",
              kTarget, loosest);
  return 0;
}
