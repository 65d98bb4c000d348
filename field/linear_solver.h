#pragma once
/// The interface every linear solver of the field problem implements: CHOLMOD (direct,
/// field/cholmod_solver.h) and hypre PFMG-preconditioned CG (field/pfmg_solver.h).
///
/// Vectors are full-grid: one entry per cell of the FaceSystem, in its linear cell order.
/// Inactive cells (inside insulators) are not unknowns; solvers return 0 V there and ignore
/// their right-hand side entries.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "field/face_system.h"

namespace shoal::field {

/// What a solver did, for run summaries and benchmarks.
struct SolverStats {
  std::string name;            ///< "cholmod", "pfmg-pcg", ...
  int setups = 0;              ///< full setups (symbolic analysis / hierarchy build)
  int updates = 0;             ///< numeric refactorisations, up/downdates or re-setups
  int low_rank_updates = 0;    ///< of `updates`, those done as low-rank up/downdates
  int solves = 0;              ///< right-hand sides solved in full (Solve, or SolveBilinear's
                               ///< default path and accuracy checks)
  /// Sparse forward solves L y = P w of SolveBilinear on a direct factor, one per distinct
  /// source or reading vector (not counted in `solves`).
  int sparse_solves = 0;
  long iterations = 0;         ///< total iterations (iterative solvers), 0 for direct
  double final_relative_residual = 0;  ///< ||b - A x|| / ||b|| of the last RHS
  /// [s] wall time; solve_seconds covers Solve and SolveBilinear (all of its paths).
  double setup_seconds = 0, update_seconds = 0, solve_seconds = 0;
  double memory_bytes = 0;     ///< factor or hierarchy memory, estimated
};

/// A sparse full-grid vector: (cell index, weight) terms. A cell may appear more than once
/// (the weights add). Used for current injections [A] and for potential readings
/// (dimensionless weights: the reading is sum of weight * phi(cell) [V]).
using SparseCells = std::vector<std::pair<int, double>>;

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  /// First setup for this grid and conductivities (analysis + factorisation, or hierarchy).
  /// Throws NumericalError if the system is singular or not positive definite.
  virtual void Setup(const FaceSystem& system) = 0;
  /// The conductances changed (same grid dimensions; cells may switch active/inactive only if
  /// the solver supports it, otherwise it re-runs Setup). `changed_cells` lists the cells whose
  /// faces changed (a hint: solvers may do a low-rank update when it is short).
  virtual void Update(const FaceSystem& system, const std::vector<int>& changed_cells) = 0;
  /// Solves A X = B for all columns of B (num_cells x n_rhs). On entry X holds an initial
  /// guess for iterative solvers (warm start; resized and zeroed if its shape is wrong).
  /// Throws NumericalError if not converged or the result is not finite.
  virtual void Solve(const Eigen::MatrixXd& b, Eigen::MatrixXd* x) = 0;
  /// Bilinear readings of the inverse: out(r, s) = readings[r]^T A^{-1} sources[s]
  /// (readings.size() x sources.size()) on the grid of `num_cells` cells set up last. With
  /// sources in amperes and readings as potential weights, out is in ohms: the transfer
  /// resistance between two electrode pairs. Entries on inactive cells are ignored (0 V
  /// there), as in Solve. Any vectors are allowed; for pairs (zero-sum vectors) the result
  /// does not depend on the ground tie.
  ///
  /// `fields` (may be null) is the solvers' field storage: the default implementation (used
  /// by iterative solvers) solves the dense columns of the sources with Solve, warm-started
  /// from `*fields` as Solve is, and leaves the potentials there (num_cells x sources.size()).
  /// Direct solvers may compute out without any full potential (CholmodSolver: sparse forward
  /// solves with the factor); they leave `*fields` untouched.
  /// Throws InputError for a cell index outside [0, num_cells), NumericalError as Solve does.
  virtual Eigen::MatrixXd SolveBilinear(int num_cells,
                                        const std::vector<SparseCells>& sources,
                                        const std::vector<SparseCells>& readings,
                                        Eigen::MatrixXd* fields);
  virtual const SolverStats& stats() const = 0;
};

/// Makes the solver for a system (its dimensions and size decide which kind; the system is
/// not yet set up). FieldSolver uses one; field/solver_strategy.h provides the size-based
/// choice, MakeCholmodFactory (field/cholmod_solver.h) always CHOLMOD.
using LinearSolverFactory = std::function<std::unique_ptr<LinearSolver>(const FaceSystem&)>;

}  // namespace shoal::field
