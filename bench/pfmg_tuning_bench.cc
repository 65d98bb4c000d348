// PFMG settings side by side on the field update of bench/field_bench.cc (obstacle 12x8x8
// moving one cell back and forth, 4 emitters, warm start): the study behind the PfmgOptions
// defaults (docs/solver-tolerance.md). Prints the fastest of `reps` update+solve times, PCG
// iterations per RHS, and the worst relative error of R (16 receivers + the 4 emitters as
// receivers) against CHOLMOD.
//   build-x/bench/pfmg_tuning_bench [3d|2d] [reps]          # process CPU time
//   WALL=1 build-x/bench/pfmg_tuning_bench 3d 8             # wall time (threads)
//   CFG='wj 2 threads' ...                                  # one configuration only
//   ADJOINT=1 build-x/bench/pfmg_tuning_bench 3d 6          # adjoint-corrected R vs tolerance
// Not a Google Benchmark: one process compares many solver configurations on one problem.
#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench/field_synthetic.h"
#include "field/cholmod_solver.h"
#include "field/pfmg_solver.h"
using namespace shoal;
struct Now {  // [s] process CPU time (all threads), or wall time with WALL=1
  double t;
  Now() {
    timespec ts;
    clock_gettime(std::getenv("WALL") ? CLOCK_MONOTONIC : CLOCK_PROCESS_CPUTIME_ID, &ts);
    t = ts.tv_sec + 1e-9 * ts.tv_nsec;
  }
};
double operator-(const Now& a, const Now& b) { return a.t - b.t; }
using namespace shoal::bench;

/// y = A x for the active part of the FaceSystem operator (faces to inactive cells closed).
Eigen::VectorXd ApplyA(const field::FaceSystem& s, const Eigen::VectorXd& x) {
  Eigen::VectorXd y = Eigen::VectorXd::Zero(x.size());
  auto couple = [&](int c, int d, double g) {
    if (!s.active[c] || !s.active[d] || g == 0) return;
    y(c) += g * (x(c) - x(d));
    y(d) += g * (x(d) - x(c));
  };
  for (int k = 0; k < s.nz; ++k)
    for (int j = 0; j < s.ny; ++j)
      for (int i = 0; i < s.nx; ++i) {
        const int c = s.CellIndex(i, j, k);
        if (i > 0) couple(c, s.CellIndex(i - 1, j, k), s.gx[s.XFace(i, j, k)]);
        if (j > 0) couple(c, s.CellIndex(i, j - 1, k), s.gy[s.YFace(i, j, k)]);
        if (k > 0) couple(c, s.CellIndex(i, j, k - 1), s.gz[s.ZFace(i, j, k)]);
      }
  y(s.ground_cell) += s.ground_conductance * x(s.ground_cell);
  return y;
}

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IONBF, 0);
  const bool three_d = argc < 2 || std::strcmp(argv[1], "3d") == 0;
  const int reps = argc > 2 ? std::atoi(argv[2]) : 6;
  const int nx = three_d ? 100 : 256, ny = three_d ? 50 : 256, nz = three_d ? 30 : 1;
  CellBlock blk;
  blk.lo[0] = nx / 2 - 6;
  blk.hi[0] = blk.lo[0] + 11;
  blk.lo[1] = ny / 2 - 4;
  blk.hi[1] = blk.lo[1] + 7;
  blk.lo[2] = nz > 1 ? nz / 2 - 4 : 0;
  blk.hi[2] = nz > 1 ? blk.lo[2] + 7 : 0;
  field::FaceSystem at[2] = {TankWithBlock(nx, ny, nz, blk),
                             TankWithBlock(nx, ny, nz, blk.ShiftedX(1))};
  const std::vector<int> changed = DiffCells(at[0], at[1]);
  CellBlock swept = blk;
  swept.hi[0] += 1;
  const field::FaceSystem sw = TankWithBlock(nx, ny, nz, swept);
  std::vector<CellPair> em = SpreadPairs(sw, 8, 10, 0);
  em.resize(4);
  std::vector<CellPair> rec = SpreadPairs(sw, 16, 10, 1);
  rec.insert(rec.end(), em.begin(), em.end());
  const Eigen::MatrixXd b = EmitterCurrents(at[0], em);
  Eigen::MatrixXd rref[2];
  for (int s = 0; s < 2; ++s) {
    field::CholmodSolver d;
    d.Setup(at[s]);
    Eigen::MatrixXd phi;
    d.Solve(b, &phi);
    rref[s] = TransferFrom(phi, rec);
  }
  if (std::getenv("ADJOINT")) {
    // Receivers = emitters; corrected R(r,s) = b_r^T x_s + x_r^T (b_s - A x_s).
    Eigen::MatrixXd eref[2];
    for (int sd = 0; sd < 2; ++sd) {
      field::CholmodSolver d;
      d.Setup(at[sd]);
      Eigen::MatrixXd phi;
      d.Solve(b, &phi);
      eref[sd] = b.transpose() * phi;
    }
    for (double tol : {1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 1e-6, 1e-7}) {
      field::PfmgOptions o;
      o.relative_tolerance = tol;
      if (std::getenv("NONGAL")) o.coarse_operator = field::PfmgCoarseOperator::kNonGalerkin;
      field::PfmgSolver s(o);
      s.Setup(at[0]);
      Eigen::MatrixXd x;
      s.Solve(b, &x);
      const long it0 = s.stats().iterations;
      double worst_plain = 0, worst_corr = 0, t = 0;
      int side = 0;
      for (int r = 0; r < reps; ++r) {
        side ^= 1;
        auto t0 = Now();
        s.Update(at[side], changed);
        s.Solve(b, &x);
        t += Now() - t0;
        Eigen::MatrixXd res(b.rows(), b.cols());
        for (int c = 0; c < b.cols(); ++c) res.col(c) = b.col(c) - ApplyA(at[side], x.col(c));
        for (int c = 0; c < b.size(); ++c)
          if (!at[side].active[c % b.rows()]) res(c) = 0;
        const Eigen::MatrixXd plain = b.transpose() * x;
        const Eigen::MatrixXd corr = plain + x.transpose() * res;
        for (int i = 0; i < plain.size(); ++i) {
          worst_plain =
              std::max(worst_plain, std::abs(plain(i) - eref[side](i)) / std::abs(eref[side](i)));
          worst_corr =
              std::max(worst_corr, std::abs(corr(i) - eref[side](i)) / std::abs(eref[side](i)));
        }
      }
      std::printf(
          "tol %.0e  %6.1f ms  it/rhs %5.2f  plain %.2e  corrected %.2e  (|R| %.3g..%.3g)\n", tol,
          1e3 * t / reps, double(s.stats().iterations - it0) / (4.0 * reps), worst_plain,
          worst_corr, eref[0].cwiseAbs().minCoeff(), eref[0].cwiseAbs().maxCoeff());
    }
    return 0;
  }
  struct Cfg {
    const char* name;
    field::PfmgOptions o;
  };
  std::vector<Cfg> cfgs;
  auto add = [&](const char* n, auto f) {
    field::PfmgOptions o;
    f(o);
    cfgs.push_back({n, o});
  };
  using R = field::PfmgRelaxation;
  using C = field::PfmgCoarseOperator;
  const char* only = std::getenv("CFG");
  // Settings, one thread each (compare CPU times); then the default with 1 and 2 threads.
  add("wj (default)", [](auto& o) { o.num_threads = 1; });
  add("wj noskip", [](auto& o) {
    o.num_threads = 1;
    o.skip_relax = false;
  });
  add("wj 2 sweeps", [](auto& o) {
    o.num_threads = 1;
    o.relax_sweeps = 2;
  });
  add("wj weight 0.8", [](auto& o) {
    o.num_threads = 1;
    o.jacobi_weight = 0.8;
  });
  add("wj nonGalerkin", [](auto& o) {
    o.num_threads = 1;
    o.coarse_operator = C::kNonGalerkin;
  });
  add("rbgs", [](auto& o) {
    o.num_threads = 1;
    o.relaxation = R::kRedBlackGaussSeidel;
  });
  add("rbgs 2 sweeps", [](auto& o) {
    o.num_threads = 1;
    o.relaxation = R::kRedBlackGaussSeidel;
    o.relax_sweeps = 2;
  });
  add("default 1 thread", [](auto& o) { o.num_threads = 1; });
  add("default 2 threads", [](auto& o) { o.num_threads = 2; });
  for (const Cfg& c : cfgs) {
    if (only && std::string(only) != c.name) continue;
    try {
      field::PfmgSolver s(c.o);
      s.Setup(at[0]);
      Eigen::MatrixXd x;
      s.Solve(b, &x);
      const long it0 = s.stats().iterations;
      double worst = 0, t_upd = 0, t_sol = 0;
      int side = 0;
      for (int r = 0; r < reps; ++r) {
        side ^= 1;
        auto t0 = Now();
        s.Update(at[side], changed);
        auto t1 = Now();
        s.Solve(b, &x);
        auto t2 = Now();
        if (r == 0 || (t2 - t0) < t_upd + t_sol) {
          t_upd = (t1 - t0);
          t_sol = (t2 - t1);
        }  // min
        const Eigen::MatrixXd rr = TransferFrom(x, rec);
        for (int i = 0; i < rr.size(); ++i)
          worst = std::max(worst, std::abs(rr(i) - rref[side](i)) / std::abs(rref[side](i)));
      }
      const Eigen::MatrixXd x_last = x;
      std::printf("lanes %d ", s.num_lanes());
      std::printf(
          "%-22s update %6.1f ms  solve %6.1f ms  total %6.1f ms  it/rhs %5.2f  maxrelR %.2e\n",
          c.name, 1e3 * t_upd, 1e3 * t_sol, 1e3 * (t_upd + t_sol),
          double(s.stats().iterations - it0) / (4.0 * reps), worst);
    } catch (const std::exception& e) {
      std::printf("%-22s FAILED: %.80s\n", c.name, e.what());
    }
  }
}
