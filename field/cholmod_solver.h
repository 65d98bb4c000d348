#pragma once
/// Sparse Cholesky (SuiteSparse CHOLMOD, 64-bit cholmod_l_*) implementing LinearSolver.
///
/// The matrix covers every cell of the grid with the full 7-point (5-point in 2D) pattern,
/// zero conductances kept as explicit zeros and inactive cells as identity rows, so the
/// sparsity pattern depends on the grid only: one symbolic analysis per grid, then numeric
/// refactorisations, or in 2D rank-k updates/downdates (cholmod_updown on a simplicial LDL'
/// factor) when few faces changed. After an up/downdate the residual of every solve is
/// checked; if it exceeds `updown_residual_limit` the solver refactorises and solves again.
///
/// SolveBilinear never forms a full potential. With A = P' L D L' P (simplicial LDL', the 2D
/// up/downdate path; D = I for the supernodal LL' factor of a refactorisation),
///   readings[r]' A^{-1} sources[s] = y_r' D^{-1} y_s,   y = L^{-1} P w,
/// and a forward solve with a sparse w only touches the columns of L reachable from w's rows
/// (its elimination-tree paths to the root: a few hundred to a few thousand columns of a 2D
/// factor instead of all of them). Identical vectors are solved once, and up to 8 vectors
/// share one pass over the union of their reaches (workspace: 64 bytes per cell, allocated
/// by the first SolveBilinear). Accuracy on this path:
/// the forward solve is backward stable like a full solve, and |y_r' D^{-1} y_s| <=
/// sqrt(R_rr R_ss) (Cauchy-Schwarz), so rounding adds at most ~(reach) eps sqrt(R_rr R_ss)
/// to a reading; what can drift is the up/downdated factor itself. That drift is bounded by
/// `max_consecutive_updowns` and checked: after every `bilinear_check_interval` up/downdates
/// without a verified full solve, SolveBilinear first does one full solve of its first source
/// and applies Solve's residual check (refactorising on drift) before its sparse solves.
///
/// CHOLMOD prints nothing; every CHOLMOD status becomes a NumericalError saying what failed.
/// Before the numeric factorisation the factor size from the symbolic analysis is compared
/// with `memory_limit_bytes`; a larger factor is refused with the estimate. CHOLMOD types
/// stay in the .cc file.

#include <memory>
#include <string>
#include <vector>

#include "field/linear_solver.h"

namespace shoal::field {

enum class CholmodOrdering {
  kAuto,   ///< METIS in 3D and for the 2D up/downdate factor, AMD for 2D refactorisations
           ///< (measured best on this machine kind, bench/field_bench)
  kAmd,    ///< approximate minimum degree
  kMetis,  ///< METIS nested dissection
};
std::string ToString(CholmodOrdering ordering);

enum class CholmodUpdatePolicy {
  kAuto,      ///< up/downdate in 2D when at most `max_updown_rank` faces changed; else refactor
  kRefactor,  ///< always a numeric refactorisation
};

struct CholmodOptions {
  CholmodOrdering ordering = CholmodOrdering::kAuto;
  CholmodUpdatePolicy update_policy = CholmodUpdatePolicy::kAuto;
  /// Largest number of rank-1 terms (changed faces + diagonal changes) done as an
  /// up/downdate; more means a refactorisation. Range >= 0.
  int max_updown_rank = 400;
  /// Refactorise after this many consecutive up/downdates (bounds rounding drift). >= 1.
  /// Each up/downdate is backward stable (its factor is exact for A + E, |E| ~ eps |A| per
  /// step), so the drift grows ~ linearly in m eps: after 256 of them readings and solves
  /// still agree with a dense solve to 1e-12 (tests/field/cholmod_solver_test.cc), far under
  /// updown_residual_limit, which the residual checks enforce anyway. A 2D simplicial
  /// refactorisation costs tens of up/downdates, so a rarer one pays (bench/field_bench).
  int max_consecutive_updowns = 256;
  /// Residual ||b - A x|| / ||b|| above which an up/downdated factor is rebuilt. (0, 1).
  double updown_residual_limit = 1e-9;
  /// SolveBilinear verifies an up/downdated factor by one full solve and its residual after
  /// this many up/downdates without such a check (see the class comment). >= 1.
  int bilinear_check_interval = 32;
  /// Largest factor allowed [bytes]; 0 = half of the physical memory.
  double memory_limit_bytes = 0;
  /// Run CHOLMOD's BLAS on one thread so results are bitwise identical for any OpenMP
  /// thread count (STYLE.md). false lets OpenBLAS use all OpenMP threads: faster factors
  /// of large 3D grids, results equal to rounding (~1e-16 relative) only.
  bool deterministic = true;

  /// Throws InputError naming the field, its value and the allowed range.
  void Validate() const;
};

class CholmodSolver final : public LinearSolver {
 public:
  /// Throws InputError if `options` are invalid.
  explicit CholmodSolver(const CholmodOptions& options = {});
  ~CholmodSolver() override;
  CholmodSolver(const CholmodSolver&) = delete;
  CholmodSolver& operator=(const CholmodSolver&) = delete;

  /// Symbolic analysis + numeric factorisation. Throws NumericalError if the system is not
  /// positive definite (e.g. a component without ground), the factor would exceed the memory
  /// limit, or CHOLMOD fails (out of memory, problem too large, ...).
  void Setup(const FaceSystem& system) override;
  /// Same grid: refactorises or up/downdates (see the class comment). A different grid
  /// re-runs Setup. `changed_cells` is only a hint; the solver diffs the conductances itself.
  void Update(const FaceSystem& system, const std::vector<int>& changed_cells) override;
  /// Direct solve of all columns; X is resized. Fills stats().final_relative_residual.
  void Solve(const Eigen::MatrixXd& b, Eigen::MatrixXd* x) override;
  /// out(r, s) = readings[r]' A^{-1} sources[s] by sparse forward solves with the factor
  /// (class comment); `fields` is not used. Counts stats().sparse_solves, and stats().solves
  /// for an accuracy check's full solve. Throws InputError for a cell outside the grid.
  Eigen::MatrixXd SolveBilinear(int num_cells,
                                const std::vector<SparseCells>& sources,
                                const std::vector<SparseCells>& readings,
                                Eigen::MatrixXd* fields) override;
  const SolverStats& stats() const override;

  /// Number of updates done as up/downdates (the rest of stats().updates refactorised).
  int updown_count() const;
  /// Nonzeros of the factor L (from the symbolic analysis; 0 before Setup).
  double factor_nonzeros() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A factory that always makes a CholmodSolver with `options`.
LinearSolverFactory MakeCholmodFactory(const CholmodOptions& options = {});

}  // namespace shoal::field
