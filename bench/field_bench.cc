// Field solver benchmarks: assembly, CHOLMOD analysis/factorisation/refactorisation/updown,
// solves with 1, 4 and 8 right-hand sides, PFMG setup and solves, multigrid-PCG
// (field::MultigridSolver) setup and solves, and the field update that a simulation step does
// (one obstacle moves by one cell, 4 emitters re-solved in full, or only their transfer
// resistances R read by sparse forward solves: the *_readings paths). The warm-started
// iterative paths (pfmg_warm, multigrid_warm) also report R_rel_err_vs_cholmod: R of the last
// state against a CHOLMOD solve of it (grids with cholmod_ok only).
//
//   build-x/bench/field_bench                                 # quick set (small grids)
//   SHOAL_BENCH_BIG=1 build-x/bench/field_bench               # + 1024^2, 64^3, 128^3
//   build-x/bench/field_bench --benchmark_filter='update/'    # field updates only
//
// bash bench/report_field.sh <build dir> runs the report set and prints the Markdown tables.

#include <benchmark/benchmark.h>

#include <malloc.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "bench/field_synthetic.h"
#include "field/cholmod_solver.h"
#include "field/conductivity_map.h"
#include "field/grid.h"
#include "field/multigrid_solver.h"
#include "field/pfmg_solver.h"
#include "field/shape.h"
#include "field/solver_strategy.h"

namespace shoal::bench {
namespace {

struct GridCase {
  const char* name;
  int nx, ny, nz;
  bool big;          // only with SHOAL_BENCH_BIG=1
  bool cholmod_ok;   // CHOLMOD factor fits comfortably (128^3: > 20 GB)
};

constexpr GridCase kCases[] = {
    {"2d_128x128", 128, 128, 1, false, true},
    {"2d_256x256", 256, 256, 1, false, true},
    {"2d_512x512", 512, 512, 1, false, true},
    {"2d_1024x1024", 1024, 1024, 1, true, true},
    {"3d_32x32x32", 32, 32, 32, false, true},
    {"3d_48x48x48", 48, 48, 48, false, true},
    {"3d_100x50x30", 100, 50, 30, false, true},  // the 1 m x 0.5 m x 0.3 m tank at 1 cm
    {"3d_64x64x64", 64, 64, 64, true, true},
    {"3d_128x128x128", 128, 128, 128, true, false},
};

/// The moving obstacle: a fixed-size insulating block (12 x 8 x 8 cells, an AUV-sized body at
/// 1 cm cells) near the middle of the tank.
CellBlock Obstacle(const GridCase& g) {
  CellBlock b;
  b.lo[0] = g.nx / 2 - 6;
  b.hi[0] = b.lo[0] + 11;
  b.lo[1] = g.ny / 2 - 4;
  b.hi[1] = b.lo[1] + 7;
  b.lo[2] = g.nz > 1 ? g.nz / 2 - 4 : 0;
  b.hi[2] = g.nz > 1 ? b.lo[2] + 7 : 0;
  return b;
}

/// Two positions of the obstacle one cell apart, the cells that differ, and 8 emitters
/// placed clear of both positions.
struct MovingProblem {
  field::FaceSystem at[2];
  std::vector<int> changed;
  std::vector<CellPair> emitters;
  Eigen::MatrixXd Currents(int n_rhs) const {
    return EmitterCurrents(at[0], std::vector<CellPair>(emitters.begin(),
                                                        emitters.begin() + n_rhs));
  }
};

MovingProblem MakeProblem(const GridCase& g) {
  MovingProblem p;
  const CellBlock b = Obstacle(g);
  p.at[0] = TankWithBlock(g.nx, g.ny, g.nz, b);
  p.at[1] = TankWithBlock(g.nx, g.ny, g.nz, b.ShiftedX(1));
  p.changed = DiffCells(p.at[0], p.at[1]);
  CellBlock swept = b;
  swept.hi[0] += 1;
  p.emitters = SpreadPairs(TankWithBlock(g.nx, g.ny, g.nz, swept), 8, 10, 0);
  return p;
}

/// The problem of the grid benchmarked last (benchmarks run grid by grid, so one entry).
const MovingProblem& Problem(const GridCase& g) {
  static std::string name;
  static MovingProblem problem;
  if (name != g.name) {
    problem = MakeProblem(g);
    name = g.name;
  }
  return problem;
}

field::CholmodOptions Cholmod(bool updown);

/// A supernodal CHOLMOD solver set up on the grid's first position, shared by the refactor and
/// solve benchmarks of one grid (a 64^3 factorisation takes ~20 s; do it once).
field::CholmodSolver& SharedCholmod(const GridCase& g) {
  static std::string name;
  static std::unique_ptr<field::CholmodSolver> solver;
  if (name != g.name) {
    solver.reset();  // free the previous grid's factor first
    solver = std::make_unique<field::CholmodSolver>(Cholmod(false));
    solver->Setup(Problem(g).at[0]);
    name = g.name;
  }
  return *solver;
}

/// Bytes currently allocated from the heap (glibc: small-block arena + mmapped blocks).
double HeapBytes() {
  const struct mallinfo2 m = mallinfo2();
  return static_cast<double>(m.uordblks) + static_cast<double>(m.hblkhd);
}

field::CholmodOptions Cholmod(bool updown) {
  field::CholmodOptions o;
  o.update_policy = updown ? field::CholmodUpdatePolicy::kAuto : field::CholmodUpdatePolicy::kRefactor;
  return o;
}

// ---- Assembly: field's rasteriser (smooth sub-cell faces) for a box obstacle ---------------
void BM_Assembly(benchmark::State& state, GridCase g) {
  const double h = 0.01;
  const Eigen::Vector3d size(g.nx * h, g.ny * h, g.nz * h);
  const field::Grid grid = field::MakeTankGrid(Eigen::Vector3d::Zero(), size, h, g.nz == 1);
  field::Shape box;
  box.name = "obstacle";
  box.kind = field::ShapeKind::kBox;
  box.p_W = 0.5 * size + Eigen::Vector3d(0.3 * h, 0.2 * h, 0.1 * h);  // off the cell lattice
  box.half_extents = Eigen::Vector3d(6 * h, 4 * h, 4 * h);
  field::RasterOptions raster;
  for (auto _ : state) {
    field::ConductivityMap map = field::RasteriseConductivity(grid, 0.05, {box}, raster);
    benchmark::DoNotOptimize(map.system.gx.data());
  }
  state.counters["cells"] = static_cast<double>(grid.num_cells());
}

// ---- CHOLMOD: symbolic analysis + numeric factorisation (Setup) -----------------------------
void BM_CholmodSetup(benchmark::State& state, GridCase g, bool updown) {
  const MovingProblem& p = Problem(g);
  double nnz = 0, bytes = 0, heap = 0;
  for (auto _ : state) {
    const double before = HeapBytes();
    field::CholmodSolver solver(Cholmod(updown));
    solver.Setup(p.at[0]);
    heap = HeapBytes() - before;
    nnz = solver.factor_nonzeros();
    bytes = solver.stats().memory_bytes;
  }
  state.counters["heap_bytes"] = heap;
  const field::SolverEstimates e = field::EstimateSolverCosts(g.nx, g.ny, g.nz, 4);
  state.counters["nnz_L"] = nnz;
  state.counters["nnz_L_est"] = e.cholmod_factor_nonzeros;
  state.counters["factor_bytes"] = bytes;
  state.counters["factor_bytes_est"] = e.cholmod_factor_bytes;
}

// ---- CHOLMOD: numeric refactorisation after the obstacle moved (no solve) ------------------
void BM_CholmodRefactor(benchmark::State& state, GridCase g) {
  const MovingProblem& p = Problem(g);
  field::CholmodSolver& solver = SharedCholmod(g);
  int side = 0;
  for (auto _ : state) {
    side ^= 1;
    solver.Update(p.at[side], p.changed);
  }
}

// ---- CHOLMOD: up/downdate of a simplicial LDL' factor after the one-cell move (2D) ---------
void BM_CholmodUpdown(benchmark::State& state, GridCase g) {
  const MovingProblem& p = Problem(g);
  field::CholmodSolver solver(Cholmod(true));
  solver.Setup(p.at[0]);
  int side = 0;
  for (auto _ : state) {
    side ^= 1;
    solver.Update(p.at[side], p.changed);
  }
  state.counters["updown_fraction"] =
      static_cast<double>(solver.updown_count()) / std::max(1, solver.stats().updates);
  state.counters["changed_cells"] = static_cast<double>(p.changed.size());
}

// ---- Solves with n right-hand sides ---------------------------------------------------------
void BM_CholmodSolve(benchmark::State& state, GridCase g, int n_rhs) {
  const MovingProblem& p = Problem(g);
  field::CholmodSolver& solver = SharedCholmod(g);
  const Eigen::MatrixXd b = p.Currents(n_rhs);
  Eigen::MatrixXd x;
  for (auto _ : state) solver.Solve(b, &x);
}

// ---- Iterative solvers, PFMG-PCG and multigrid-PCG (shoal's own): hierarchy build, and ------
// cold-started solves. `Solver` is field::PfmgSolver or field::MultigridSolver (default options).
template <typename Solver>
void BM_IterativeSetup(benchmark::State& state, GridCase g) {
  const MovingProblem& p = Problem(g);
  if constexpr (std::is_same_v<Solver, field::PfmgSolver>) {
    Solver warmup;  // MPI / hypre start-up, once
    warmup.Setup(p.at[0]);
  }
  double heap = 0;
  for (auto _ : state) {
    const double before = HeapBytes();
    Solver solver;
    solver.Setup(p.at[0]);
    heap = HeapBytes() - before;  // everything the set-up solver holds
  }
  state.counters["bytes_est"] = Solver::EstimateMemoryBytes(p.at[0].num_cells(), g.nz > 1);
  state.counters["heap_bytes"] = heap;
}

template <typename Solver>
void BM_IterativeSolve(benchmark::State& state, GridCase g, int n_rhs) {
  const MovingProblem& p = Problem(g);
  Solver solver;
  solver.Setup(p.at[0]);
  const Eigen::MatrixXd b = p.Currents(n_rhs);
  Eigen::MatrixXd x;
  long iterations = 0, solves = 0;
  for (auto _ : state) {
    x.setZero(b.rows(), b.cols());  // cold start
    const long before = solver.stats().iterations;
    solver.Solve(b, &x);
    iterations += solver.stats().iterations - before;
    solves += n_rhs;
  }
  state.counters["iterations_per_rhs"] = static_cast<double>(iterations) / std::max(1L, solves);
}

// ---- The field update of a simulation step: move, update the solver, solve 4 emitters -------
// *Readings paths compute only R (LinearSolver::SolveBilinear: CHOLMOD's sparse forward
// solves) with 4 emitter pairs as sources and readings = the 4 emitter pairs (their self-
// resistances) + 4 receiver pairs, what FieldSolver::SolveTransfer asks of a step; the others
// solve the 4 full potentials (what R was computed from before, and what field maps need).
enum class UpdatePath {
  kCholmodRefactor,
  kCholmodUpdown,
  kCholmodRefactorReadings,
  kCholmodUpdownReadings,
  kPfmgWarm,
  kPfmgCold,
  kMultigridWarm,
  kMultigridCold
};

bool IsIterative(UpdatePath path) {
  return path == UpdatePath::kPfmgWarm || path == UpdatePath::kPfmgCold ||
         path == UpdatePath::kMultigridWarm || path == UpdatePath::kMultigridCold;
}

bool IsReadings(UpdatePath path) {
  return path == UpdatePath::kCholmodRefactorReadings || path == UpdatePath::kCholmodUpdownReadings;
}

field::SparseCells PairCells(const CellPair& p) { return {{p.plus, 1.0}, {p.minus, -1.0}}; }

void BM_FieldUpdate(benchmark::State& state, GridCase g, UpdatePath path) {
  const MovingProblem& p = Problem(g);
  std::unique_ptr<field::LinearSolver> owned;
  field::LinearSolver* solver = nullptr;
  if (path == UpdatePath::kCholmodRefactor || path == UpdatePath::kCholmodRefactorReadings) {
    solver = &SharedCholmod(g);
  } else if (path == UpdatePath::kCholmodUpdown || path == UpdatePath::kCholmodUpdownReadings) {
    owned = std::make_unique<field::CholmodSolver>(Cholmod(true));
  } else if (path == UpdatePath::kMultigridWarm || path == UpdatePath::kMultigridCold) {
    owned = std::make_unique<field::MultigridSolver>();
  } else {
    owned = std::make_unique<field::PfmgSolver>();
  }
  if (owned) {
    owned->Setup(p.at[0]);
    solver = owned.get();
  }
  const Eigen::MatrixXd b = p.Currents(4);
  const int n = p.at[0].num_cells();
  std::vector<field::SparseCells> sources, readings;
  for (int e = 0; e < 4; ++e) sources.push_back(PairCells(p.emitters[e]));
  readings = sources;
  for (int r = 4; r < 8; ++r) readings.push_back(PairCells(p.emitters[r]));
  Eigen::MatrixXd x;
  solver->Solve(b, &x);
  const long iterations0 = solver->stats().iterations;
  const int solves0 = solver->stats().solves;
  const int sparse0 = solver->stats().sparse_solves;
  int side = 0;
  if (path == UpdatePath::kCholmodRefactor || path == UpdatePath::kCholmodRefactorReadings) {
    solver->Update(p.at[0], p.changed);  // the shared solver may hold either position
  }
  const double update0 = solver->stats().update_seconds, solve0 = solver->stats().solve_seconds;
  Eigen::MatrixXd R;
  for (auto _ : state) {
    side ^= 1;
    solver->Update(p.at[side], p.changed);
    if (IsReadings(path)) {
      R = solver->SolveBilinear(n, sources, readings, nullptr);
      benchmark::DoNotOptimize(R.data());
      continue;
    }
    if (path == UpdatePath::kPfmgCold || path == UpdatePath::kMultigridCold) x.setZero();
    solver->Solve(b, &x);  // warm paths: start from the previous step's field
  }
  const double solve_end = solver->stats().solve_seconds;
  if ((path == UpdatePath::kPfmgWarm || path == UpdatePath::kMultigridWarm) && g.cholmod_ok) {
    // Accuracy in R of the warm-started iterative solve: the 8 reading pairs x 4 emitters of
    // the last state against a CHOLMOD solve of that state (outside the timed loop). The
    // shared solver may hold either position, so it is refactorised on this one first.
    field::CholmodSolver& direct = SharedCholmod(g);
    direct.Update(p.at[side], p.changed);
    Eigen::MatrixXd x_direct;
    direct.Solve(b, &x_direct);
    const std::vector<CellPair> pairs(p.emitters.begin(), p.emitters.begin() + 8);
    const Eigen::MatrixXd r_iter = TransferFrom(x, pairs);
    const Eigen::MatrixXd r_direct = TransferFrom(x_direct, pairs);
    state.counters["R_rel_err_vs_cholmod"] =
        ((r_iter - r_direct).cwiseAbs().array() / r_direct.cwiseAbs().array()).maxCoeff();
  }
  if (IsReadings(path)) {
    // Accuracy in R: the readings against the full 4-RHS solve of the last state.
    solver->Solve(b, &x);
    std::vector<CellPair> all(p.emitters.begin(), p.emitters.begin() + 8);
    const Eigen::MatrixXd full = TransferFrom(x, all);
    state.counters["R_max_rel_diff"] =
        (R - full).cwiseAbs().maxCoeff() / full.cwiseAbs().maxCoeff();
    state.counters["sparse_solves_per_step"] =
        static_cast<double>(solver->stats().sparse_solves - sparse0) /
        std::max<double>(1, static_cast<double>(state.iterations()));
  }
  const double steps = std::max<double>(1, static_cast<double>(state.iterations()));
  state.counters["update_ms_per_step"] = 1e3 * (solver->stats().update_seconds - update0) / steps;
  state.counters["solve_ms_per_step"] = 1e3 * (solve_end - solve0) / steps;
  const int solves = solver->stats().solves - solves0;
  if (IsIterative(path)) {
    state.counters["iterations_per_rhs"] =
        static_cast<double>(solver->stats().iterations - iterations0) / std::max(1, solves);
  }
  if (path == UpdatePath::kCholmodUpdown || path == UpdatePath::kCholmodUpdownReadings) {
    auto* c = dynamic_cast<field::CholmodSolver*>(solver);
    state.counters["updown_fraction"] =
        static_cast<double>(c->updown_count()) / std::max(1, c->stats().updates);
  }
  state.counters["changed_cells"] = static_cast<double>(p.changed.size());
}

void RegisterAll() {
  const bool big = std::getenv("SHOAL_BENCH_BIG") != nullptr;
  for (const GridCase& g : kCases) {
    if (g.big && !big) continue;
    const std::string n = g.name;
    const bool two_d = g.nz == 1;
    // Up/downdate paths run whole refactorisation cycles (CholmodOptions'
    // max_consecutive_updowns up/downdates, then a refactorisation), so their times include
    // the periodic refactorisation and SolveBilinear's accuracy checks at their real rate.
    const int cycle = field::CholmodOptions{}.max_consecutive_updowns + 1;
    auto reg_cycles = [cycle](const std::string& name, auto fn, auto... args) {
      return benchmark::RegisterBenchmark(name.c_str(), fn, args...)
          ->Unit(benchmark::kMillisecond)
          ->MeasureProcessCPUTime()
          ->UseRealTime()
          ->Iterations(2 * cycle);
    };
    auto reg = [](const std::string& name, auto fn, auto... args) {
      return benchmark::RegisterBenchmark(name.c_str(), fn, args...)
          ->Unit(benchmark::kMillisecond)
          ->MeasureProcessCPUTime()  // CPU of all threads (OpenBLAS workers too)
          ->UseRealTime()
          ->MinTime(0.3);
    };
    reg("assembly/" + n, BM_Assembly, g);
    if (g.cholmod_ok) {
      reg("cholmod_setup/" + n, BM_CholmodSetup, g, false);
      reg("cholmod_refactor/" + n, BM_CholmodRefactor, g);
      if (two_d) {
        reg("cholmod_setup_simplicial/" + n, BM_CholmodSetup, g, true);
        reg("cholmod_updown/" + n, BM_CholmodUpdown, g);
      }
      for (int k : {1, 4, 8}) reg("cholmod_solve/" + n + "/rhs" + std::to_string(k), BM_CholmodSolve, g, k);
      reg("update/" + n + "/cholmod_refactor", BM_FieldUpdate, g, UpdatePath::kCholmodRefactor);
      reg("update/" + n + "/cholmod_refactor_readings", BM_FieldUpdate, g,
          UpdatePath::kCholmodRefactorReadings);
      if (two_d) {
        reg_cycles("update/" + n + "/cholmod_updown", BM_FieldUpdate, g,
                   UpdatePath::kCholmodUpdown);
        reg_cycles("update/" + n + "/cholmod_updown_readings", BM_FieldUpdate, g,
                   UpdatePath::kCholmodUpdownReadings);
      }
    }
    reg("pfmg_setup/" + n, BM_IterativeSetup<field::PfmgSolver>, g);
    for (int k : {1, 4, 8}) {
      reg("pfmg_solve/" + n + "/rhs" + std::to_string(k), BM_IterativeSolve<field::PfmgSolver>, g,
          k);
    }
    reg("update/" + n + "/pfmg_warm", BM_FieldUpdate, g, UpdatePath::kPfmgWarm);
    reg("update/" + n + "/pfmg_cold", BM_FieldUpdate, g, UpdatePath::kPfmgCold);
    reg("multigrid_setup/" + n, BM_IterativeSetup<field::MultigridSolver>, g);
    for (int k : {1, 4, 8}) {
      reg("multigrid_solve/" + n + "/rhs" + std::to_string(k),
          BM_IterativeSolve<field::MultigridSolver>, g, k);
    }
    reg("update/" + n + "/multigrid_warm", BM_FieldUpdate, g, UpdatePath::kMultigridWarm);
    reg("update/" + n + "/multigrid_cold", BM_FieldUpdate, g, UpdatePath::kMultigridCold);
  }
}

}  // namespace
}  // namespace shoal::bench

int main(int argc, char** argv) {
  // --strategy: print the automatic solver choice for every grid as a Markdown table.
  for (int a = 1; a < argc; ++a) {
    if (std::string(argv[a]) == "--strategy") {
      std::printf("| grid | choice |\n|---|---|\n");
      for (const shoal::bench::GridCase& g : shoal::bench::kCases) {
        const shoal::field::SolverChoice c = shoal::field::ChooseSolver({}, g.nx, g.ny, g.nz);
        std::printf("| %s | %s |\n", g.name, c.reason.c_str());
      }
      return 0;
    }
  }
  shoal::bench::RegisterAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
