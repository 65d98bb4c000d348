#pragma once
/// Which linear solver a field problem gets: direct CHOLMOD, shoal's multigrid-PCG, or hypre
/// PFMG-PCG, chosen from the grid size and how much of the grid changes per field update, or
/// forced by the user.
///
/// The automatic rule (measured on this machine kind; see docs/solver-tolerance.md and the
/// field section of docs/performance.md):
///   1. 2D: CHOLMOD. Its factor grows like N log N (1024^2: 0.6 GB est.); cells that change per
///      update are handled by rank-k up/downdates when the change is small (at most
///      CholmodOptions::max_updown_rank rank-1 terms), otherwise by refactorisation. Only a
///      2D factor above the memory budget goes to multigrid.
///   2. 3D, estimated CHOLMOD factor above the memory budget: multigrid-PCG.
///   3. 3D, static geometry (no changed cells per update): CHOLMOD, factorised once.
///   4. 3D, changing geometry: whichever of the two has the smaller estimated time per field
///      update (CHOLMOD: refactorisation + solves; multigrid: rebuild + warm-started PCG
///      solves, 4 right-hand sides at a time). With the measured rates multigrid wins from
///      about 8^3 cells up.
/// The automatic rule never picks PFMG: multigrid-PCG was 3-4x faster on every grid measured
/// (docs/performance.md). PFMG stays available on request: it is hypre's, and hypre's MPI is
/// the path to grids larger than one machine.
/// The factor size and flops come from a geometric nested-dissection model calibrated against
/// CHOLMOD's own symbolic analysis (METIS in 3D, AMD in 2D) on 14 grids from 128^2 to 128^3
/// (nnz(L) within -20/+16 %, flops within -27/+30 %); the rates are measured on this machine
/// (2 cores, OpenBLAS).

#include <string>
#include <string_view>

#include "common/error.h"
#include "field/cholmod_solver.h"
#include "field/linear_solver.h"
#include "field/multigrid_solver.h"
#include "field/pfmg_solver.h"

namespace shoal::field {

enum class SolverKind {
  kAuto,     ///< choose by the rule above
  kCholmod,  ///< direct sparse Cholesky (field/cholmod_solver.h)
  kPfmg,     ///< hypre PFMG-preconditioned CG (field/pfmg_solver.h)
  kMultigrid,  ///< shoal's multigrid-preconditioned CG (field/multigrid_solver.h)
};

/// "auto", "cholmod", "pfmg", "multigrid".
std::string ToString(SolverKind kind);
/// Inverse of ToString. Throws InputError prefixed by `where` listing the allowed names.
SolverKind ParseSolverKind(std::string_view name, const SourceLocation& where = {});

struct SolverStrategyOptions {
  SolverKind kind = SolverKind::kAuto;
  /// Largest CHOLMOD factor the automatic choice accepts [bytes]. Range > 0.
  double factor_memory_budget_bytes = 1e9;
  /// Cells whose faces change per field update (surfaces swept by moving bodies); 0 = the
  /// geometry never changes (one factorisation, then only solves). Range >= 0.
  long changed_cells_per_update = 100;
  /// Right-hand sides (emitting dipoles) solved per field update. Range >= 1.
  int rhs_per_update = 4;
  CholmodOptions cholmod;  ///< used when CHOLMOD is chosen (update_policy may be set)
  PfmgOptions pfmg;        ///< used when PFMG is chosen
  MultigridOptions multigrid;  ///< used when multigrid is chosen

  /// Throws InputError naming the field, its value and the allowed range.
  void Validate() const;
};

/// Cost estimates behind a choice, for summaries and benchmarks.
struct SolverEstimates {
  double cholmod_factor_nonzeros = 0;  ///< nnz(L)
  double cholmod_factor_bytes = 0;     ///< supernodal factor storage [bytes]
  double cholmod_factor_flops = 0;     ///< numeric factorisation flops
  double cholmod_update_seconds = 0;   ///< refactorisation + rhs_per_update solves [s]
  double pfmg_bytes = 0;               ///< matrix + hierarchy + vectors [bytes]
  double pfmg_update_seconds = 0;      ///< setup + rhs_per_update solves [s]
  double multigrid_bytes = 0;          ///< hierarchy + vectors [bytes]
  double multigrid_update_seconds = 0;  ///< rebuild + rhs_per_update solves [s]
};

/// What was chosen and why.
struct SolverChoice {
  SolverKind kind = SolverKind::kCholmod;  ///< never kAuto
  /// For CHOLMOD: true if small changes go through up/downdates (2D, small change).
  bool use_updown = false;
  SolverEstimates estimates;
  /// One line for the run summary, e.g. "3D 100x50x30 = 150000 cells: multigrid-PCG (est.
  /// 66 ms per update vs CHOLMOD refactorisation est. 4.6 s)".
  std::string reason;
};

/// Estimated nnz(L) and factorisation flops of CHOLMOD on the nx x ny x nz 7-point (5-point
/// if nz = 1) grid operator with METIS (3D) or AMD (2D) ordering.
SolverEstimates EstimateSolverCosts(int nx, int ny, int nz, int rhs_per_update);

/// Applies the rule of this file (or the forced kind) to an nx x ny x nz grid. Throws
/// InputError for invalid options or grid dimensions < 1.
SolverChoice ChooseSolver(const SolverStrategyOptions& options, int nx, int ny, int nz);

/// Makes the chosen solver for `system` (not yet set up); `choice.kind` must not be kAuto.
std::unique_ptr<LinearSolver> MakeLinearSolver(const SolverChoice& choice,
                                               const SolverStrategyOptions& options);

/// Shorthand: ChooseSolver for the system's grid, then MakeLinearSolver.
std::unique_ptr<LinearSolver> MakeLinearSolver(const SolverStrategyOptions& options,
                                               const FaceSystem& system);

/// The FieldSpec::solver_factory hook: each call chooses for the system's grid and makes the
/// solver. Options are validated now (InputError).
LinearSolverFactory MakeSolverFactory(const SolverStrategyOptions& options);

}  // namespace shoal::field
