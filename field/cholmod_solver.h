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
/// CHOLMOD prints nothing; every CHOLMOD status becomes a NumericalError saying what failed.
/// Before the numeric factorisation the factor size from the symbolic analysis is compared
/// with `memory_limit_bytes`; a larger factor is refused with the estimate. CHOLMOD types
/// stay in the .cc file.

#include <memory>
#include <string>

#include "field/linear_solver.h"

namespace shoal::field {

enum class CholmodOrdering {
  kAuto,   ///< METIS in 3D, AMD in 2D (measured best on this machine kind)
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
  int max_consecutive_updowns = 64;
  /// Residual ||b - A x|| / ||b|| above which an up/downdated factor is rebuilt. (0, 1).
  double updown_residual_limit = 1e-9;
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
