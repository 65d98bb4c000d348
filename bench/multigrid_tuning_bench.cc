// MultigridOptions side by side on the field update of bench/field_bench.cc (obstacle 12x8x8
// moving one cell back and forth, 4 emitters, warm start): the study behind the
// MultigridOptions defaults (docs/solver-tolerance.md, "Multigrid"). For each configuration it
// prints the mean update + solve time over `reps` steps (process CPU time), PCG iterations
// per right-hand side, and the worst relative error of R (8 receiver pairs x 4 emitters)
// against CHOLMOD on the same two positions.
//   build-x/bench/multigrid_tuning_bench [3d|2d] [reps]
// Not a Google Benchmark: one process compares many solver configurations on one problem.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "bench/field_synthetic.h"
#include "field/cholmod_solver.h"
#include "field/multigrid_solver.h"

namespace {

using shoal::bench::CellPair;
namespace field = shoal::field;

double CpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/// R(r, e) = phi_e(plus_r) - phi_e(minus_r) for the 8 pairs x 4 emitter fields.
Eigen::MatrixXd Transfer(const Eigen::MatrixXd& x, const std::vector<CellPair>& pairs) {
  Eigen::MatrixXd r(static_cast<Eigen::Index>(pairs.size()), x.cols());
  for (size_t p = 0; p < pairs.size(); ++p)
    for (Eigen::Index e = 0; e < x.cols(); ++e)
      r(static_cast<Eigen::Index>(p), e) = x(pairs[p].plus, e) - x(pairs[p].minus, e);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const bool two_d = argc > 1 && std::strcmp(argv[1], "2d") == 0;
  const int reps = argc > 2 ? std::max(2, std::atoi(argv[2])) : 8;
  const int nx = two_d ? 256 : 100, ny = two_d ? 256 : 50, nz = two_d ? 1 : 30;
  shoal::bench::CellBlock block;  // as bench/field_bench.cc's Obstacle()
  block.lo[0] = nx / 2 - 6;
  block.hi[0] = block.lo[0] + 11;
  block.lo[1] = ny / 2 - 4;
  block.hi[1] = block.lo[1] + 7;
  block.lo[2] = two_d ? 0 : nz / 2 - 4;
  block.hi[2] = two_d ? 0 : block.lo[2] + 7;
  const field::FaceSystem at[2] = {shoal::bench::TankWithBlock(nx, ny, nz, block),
                                   shoal::bench::TankWithBlock(nx, ny, nz, block.ShiftedX(1))};
  const std::vector<int> changed = shoal::bench::DiffCells(at[0], at[1]);
  shoal::bench::CellBlock swept = block;
  swept.hi[0] += 1;
  const std::vector<CellPair> pairs =
      shoal::bench::SpreadPairs(shoal::bench::TankWithBlock(nx, ny, nz, swept), 8, 10, 0);
  const Eigen::MatrixXd b = shoal::bench::EmitterCurrents(
      at[0], std::vector<CellPair>(pairs.begin(), pairs.begin() + 4));

  Eigen::MatrixXd reference[2];
  {
    field::CholmodSolver cholmod;
    cholmod.Setup(at[0]);
    for (int side = 0; side < 2; ++side) {
      cholmod.Update(at[side], {});
      Eigen::MatrixXd x;
      cholmod.Solve(b, &x);
      reference[side] = Transfer(x, pairs);
    }
  }

  struct Config {
    double scale;
    int sweeps;
    bool w_cycle;
  };
  std::vector<Config> configs;
  for (double scale : {1.5, 1.7, 1.8, 1.9})
    for (int sweeps : {1, 2, 3})
      for (bool w : {false, true}) configs.push_back({scale, sweeps, w});

  std::printf("%s %dx%dx%d, %zu changed cells, %d steps per configuration\n\n",
              two_d ? "2D" : "3D", nx, ny, nz, changed.size(), reps);
  std::printf("| coarse_scale | sweeps | cycle | ms per update (CPU) | it/RHS warm | it/RHS cold |"
              " max rel. R error |\n|---|---|---|---|---|---|---|\n");
  for (const Config& c : configs) {
    field::MultigridOptions o;
    o.coarse_scale = c.scale;
    o.smoothing_sweeps = c.sweeps;
    o.w_cycle = c.w_cycle;
    field::MultigridSolver solver(o);
    solver.Setup(at[0]);
    Eigen::MatrixXd x;
    solver.Solve(b, &x);
    const double cold_iterations = static_cast<double>(solver.stats().iterations) / 4;
    const long it0 = solver.stats().iterations;
    double worst = 0;
    const double t0 = CpuSeconds();
    for (int step = 1; step <= reps; ++step) {
      const int side = step % 2;
      solver.Update(at[side], changed);
      solver.Solve(b, &x);
      const Eigen::MatrixXd r = Transfer(x, pairs);
      worst = std::max(worst, ((r - reference[side]).array() / reference[side].array())
                                  .abs()
                                  .maxCoeff());
    }
    const double seconds = CpuSeconds() - t0;
    std::printf("| %.2f | %d | %s | %.1f | %.2f | %.2f | %.1e |\n", c.scale, c.sweeps,
                c.w_cycle ? "W" : "V", 1e3 * seconds / reps,
                static_cast<double>(solver.stats().iterations - it0) / (4.0 * reps),
                cold_iterations, worst);
  }
  return 0;
}
