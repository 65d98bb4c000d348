#include "field/solver_strategy.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <map>
#include <memory>
#include <tuple>

namespace shoal::field {
namespace {

// ---- Calibration (this machine kind: 2 cores, OpenBLAS, CHOLMOD 5.12, hypre 2.26) ----------
// CHOLMOD's symbolic analysis over the nested-dissection model below: nnz(L) 0.59..0.85 and
// flops 0.56..0.99 on 14 grids (128^2..1024^2, 16^3..128^3, 100x50x30, 200x100x60, slabs);
// the geometric means are used.
constexpr double kNnzScale = 0.68;
constexpr double kFlopScale = 0.73;
// Supernodal storage per nonzero: 8-byte values, and CHOLMOD's xsize / nnz(L) = 1.3..1.9
// (relaxed supernode amalgamation pads with zeros).
constexpr double kFactorBytesPerNonzero = 8.0 * 1.5;
// Numeric factorisation rate: 5..16 GFLOP/s in 3D (32^3..100x50x30), 1.2..3 GFLOP/s in 2D.
constexpr double kFactorFlopRate3d = 12e9;
constexpr double kFactorFlopRate2d = 2.5e9;
// Triangular solves are memory bound: 4 flops per nonzero of L per right-hand side.
constexpr double kSolveFlopRate = 1.5e9;
// PFMG-PCG (tol 1e-10, ~17..20 iterations): 4.8e-7..7e-7 s per cell per right-hand side and
// 1.7e-7..4.8e-7 s per cell for the PFMG setup (100x50x30 and 64^3).
constexpr double kPfmgSolveSecondsPerCell = 6e-7;
constexpr double kPfmgSetupSecondsPerCell = 3e-7;
// Multigrid-PCG (tol 1e-10, 6..9 iterations warm): ~4e-7 s per cell per group of 4 right-hand
// sides solved in lock step, and ~3e-8 s per cell to rebuild the hierarchy (100x50x30).
constexpr double kMultigridSolveSecondsPerCellPerGroup = 4e-7;
constexpr double kMultigridSetupSecondsPerCell = 3e-8;

struct Fill {
  double nonzeros = 0;
  double flops = 0;
};

// Sum of m^2 for m = 1..k.
double SumSquares(double k) { return k * (k + 1) * (2 * k + 1) / 6; }

// Geometric nested dissection of an a x b x c box of cells (a >= b >= c) whose boundary touches
// `boundary` nodes of ancestor separators: cut the longest axis by a plane of b*c cells, whose
// columns in L are dense over the separator itself plus the boundary; recurse on both halves.
// Column j of a separator of s nodes has (s - j + boundary) nonzeros and costs their square in
// flops.
Fill NestedDissection(int a, int b, int c, long boundary, std::map<std::tuple<int, int, int, long>, Fill>* memo) {
  const auto key = std::make_tuple(a, b, c, boundary);
  if (auto it = memo->find(key); it != memo->end()) return it->second;
  const double n = double(a) * b * c;
  Fill f;
  if (n <= 8) {  // dense leaf
    f.nonzeros = n * (n + 1) / 2 + n * boundary;
    f.flops = SumSquares(n + boundary) - SumSquares(double(boundary));
  } else {
    const double s = double(b) * c;
    f.nonzeros = s * (s + 1) / 2 + s * boundary;
    f.flops = SumSquares(s + boundary) - SumSquares(double(boundary));
    const int low = (a - 1) / 2;
    const long child_boundary = boundary / 2 + static_cast<long>(s);
    for (int half : {low, a - 1 - low}) {
      if (half <= 0) continue;
      std::array<int, 3> d = {half, b, c};
      std::sort(d.begin(), d.end(), std::greater<int>());
      const Fill child = NestedDissection(d[0], d[1], d[2], child_boundary, memo);
      f.nonzeros += child.nonzeros;
      f.flops += child.flops;
    }
  }
  (*memo)[key] = f;
  return f;
}

std::string Bytes(double bytes) {
  if (bytes >= 1e9) return fmt::format("{:.1f} GB", bytes / 1e9);
  if (bytes >= 1e6) return fmt::format("{:.0f} MB", bytes / 1e6);
  return fmt::format("{:.0f} kB", bytes / 1e3);
}

std::string Seconds(double s) {
  return s >= 0.1 ? fmt::format("{:.2g} s", s) : fmt::format("{:.2g} ms", s * 1e3);
}

}  // namespace

std::string ToString(SolverKind kind) {
  switch (kind) {
    case SolverKind::kAuto: return "auto";
    case SolverKind::kCholmod: return "cholmod";
    case SolverKind::kPfmg: return "pfmg";
    case SolverKind::kMultigrid: return "multigrid";
  }
  return "?";
}

SolverKind ParseSolverKind(std::string_view name, const SourceLocation& where) {
  for (SolverKind k :
       {SolverKind::kAuto, SolverKind::kCholmod, SolverKind::kPfmg, SolverKind::kMultigrid}) {
    if (name == ToString(k)) return k;
  }
  throw InputError(
      where,
      fmt::format("solver '{}' is unknown; allowed: auto, cholmod, pfmg, multigrid", name));
}

void SolverStrategyOptions::Validate() const {
  if (!(factor_memory_budget_bytes > 0)) {
    throw InputError(fmt::format(
        "solver.factor_memory_budget_bytes = {}; must be > 0", factor_memory_budget_bytes));
  }
  if (changed_cells_per_update < 0) {
    throw InputError(fmt::format("solver.changed_cells_per_update = {}; must be >= 0",
                                 changed_cells_per_update));
  }
  if (rhs_per_update < 1) {
    throw InputError(fmt::format("solver.rhs_per_update = {}; must be >= 1", rhs_per_update));
  }
  cholmod.Validate();
  pfmg.Validate();
  multigrid.Validate();
}

SolverEstimates EstimateSolverCosts(int nx, int ny, int nz, int rhs_per_update) {
  std::array<int, 3> d = {nx, ny, nz};
  std::sort(d.begin(), d.end(), std::greater<int>());
  std::map<std::tuple<int, int, int, long>, Fill> memo;
  const Fill fill = NestedDissection(d[0], d[1], d[2], 0, &memo);
  const bool three_d = nz > 1;
  const double cells = double(nx) * ny * nz;
  SolverEstimates e;
  e.cholmod_factor_nonzeros = kNnzScale * fill.nonzeros;
  e.cholmod_factor_flops = kFlopScale * fill.flops;
  e.cholmod_factor_bytes = kFactorBytesPerNonzero * e.cholmod_factor_nonzeros;
  e.cholmod_update_seconds =
      e.cholmod_factor_flops / (three_d ? kFactorFlopRate3d : kFactorFlopRate2d) +
      rhs_per_update * 4 * e.cholmod_factor_nonzeros / kSolveFlopRate;
  e.pfmg_bytes = PfmgSolver::EstimateMemoryBytes(static_cast<long>(cells), three_d);
  e.pfmg_update_seconds =
      cells * (kPfmgSetupSecondsPerCell + rhs_per_update * kPfmgSolveSecondsPerCell);
  const int groups = (rhs_per_update + kMultigridLanes - 1) / kMultigridLanes;
  e.multigrid_bytes = MultigridSolver::EstimateMemoryBytes(static_cast<long>(cells), three_d);
  e.multigrid_update_seconds =
      cells * (kMultigridSetupSecondsPerCell + groups * kMultigridSolveSecondsPerCellPerGroup);
  return e;
}

SolverChoice ChooseSolver(const SolverStrategyOptions& options, int nx, int ny, int nz) {
  options.Validate();
  if (nx < 1 || ny < 1 || nz < 1) {
    throw InputError(fmt::format("field grid {}x{}x{}: every axis needs >= 1 cell", nx, ny, nz));
  }
  const bool three_d = nz > 1;
  const long cells = long{nx} * ny * nz;
  SolverChoice choice;
  choice.estimates = EstimateSolverCosts(nx, ny, nz, options.rhs_per_update);
  const SolverEstimates& e = choice.estimates;
  const std::string grid =
      three_d ? fmt::format("3D {}x{}x{} = {} cells", nx, ny, nz, cells)
              : fmt::format("2D {}x{} = {} cells", nx, ny, cells);
  const std::string factor = fmt::format("CHOLMOD factor est. {}", Bytes(e.cholmod_factor_bytes));
  // In 2D each changed cell changes about two faces and one diagonal: three rank-1 terms.
  const bool small_change = options.changed_cells_per_update > 0 &&
                            3 * options.changed_cells_per_update <= options.cholmod.max_updown_rank &&
                            options.cholmod.update_policy == CholmodUpdatePolicy::kAuto;

  auto cholmod = [&](const std::string& why) {
    choice.kind = SolverKind::kCholmod;
    choice.use_updown = !three_d && small_change;
    choice.reason = fmt::format("{}: CHOLMOD ({}{})", grid, why,
                                choice.use_updown ? "; small changes as up/downdates" : "");
  };
  auto pfmg = [&](const std::string& why) {
    choice.kind = SolverKind::kPfmg;
    choice.use_updown = false;
    choice.reason = fmt::format("{}: PFMG-PCG ({})", grid, why);
  };
  auto multigrid = [&](const std::string& why) {
    choice.kind = SolverKind::kMultigrid;
    choice.use_updown = false;
    choice.reason = fmt::format("{}: multigrid-PCG ({})", grid, why);
  };

  const std::string budget = Bytes(options.factor_memory_budget_bytes);
  if (options.kind == SolverKind::kCholmod) {
    cholmod(fmt::format("requested; {}", factor));
  } else if (options.kind == SolverKind::kPfmg) {
    pfmg(fmt::format("requested; hierarchy est. {}", Bytes(e.pfmg_bytes)));
  } else if (options.kind == SolverKind::kMultigrid) {
    multigrid(fmt::format("requested; hierarchy est. {}", Bytes(e.multigrid_bytes)));
  } else if (e.cholmod_factor_bytes > options.factor_memory_budget_bytes) {
    multigrid(fmt::format("{}, > {} budget", factor, budget));
  } else if (!three_d) {
    cholmod(fmt::format("2D; {}, within {} budget", factor, budget));
  } else if (options.changed_cells_per_update == 0) {
    cholmod(fmt::format("static geometry: factorised once; {}", factor));
  } else if (e.multigrid_update_seconds < e.cholmod_update_seconds) {
    multigrid(fmt::format("est. {} per update vs CHOLMOD refactorisation est. {}",
                          Seconds(e.multigrid_update_seconds), Seconds(e.cholmod_update_seconds)));
  } else {
    cholmod(fmt::format("est. {} per refactorisation vs multigrid-PCG est. {}; {}",
                        Seconds(e.cholmod_update_seconds), Seconds(e.multigrid_update_seconds),
                        factor));
  }
  return choice;
}

std::unique_ptr<LinearSolver> MakeLinearSolver(const SolverChoice& choice,
                                               const SolverStrategyOptions& options) {
  SHOAL_CHECK(choice.kind != SolverKind::kAuto) << "MakeLinearSolver needs a resolved choice";
  if (choice.kind == SolverKind::kPfmg) return std::make_unique<PfmgSolver>(options.pfmg);
  if (choice.kind == SolverKind::kMultigrid) {
    return std::make_unique<MultigridSolver>(options.multigrid);
  }
  // CholmodSolver decides per update between up/downdate and refactorisation from the actual
  // change (its update_policy); use_updown is the expectation the choice was made with.
  return std::make_unique<CholmodSolver>(options.cholmod);
}

std::unique_ptr<LinearSolver> MakeLinearSolver(const SolverStrategyOptions& options,
                                               const FaceSystem& system) {
  return MakeLinearSolver(ChooseSolver(options, system.nx, system.ny, system.nz), options);
}

LinearSolverFactory MakeSolverFactory(const SolverStrategyOptions& options) {
  options.Validate();
  return [options](const FaceSystem& system) { return MakeLinearSolver(options, system); };
}

}  // namespace shoal::field
