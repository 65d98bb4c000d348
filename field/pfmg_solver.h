#pragma once
/// PFMG-preconditioned conjugate gradients (hypre's Struct interface) for the field problem.
///
/// The FaceSystem maps onto hypre's structured grid one to one: a 7-point stencil in 3D, a
/// 5-point stencil when nz = 1. Inactive cells stay in the grid as identity rows with a zero
/// right-hand side, so a body moving through the grid only changes matrix entries and never
/// the grid. Faces with an inactive cell on either side are treated as closed (conductance 0),
/// so the active part of the operator is exactly the FaceSystem's A.
///
/// hypre runs on MPI: the first PfmgSolver calls MPI_Init if nobody has (single rank,
/// MPI_COMM_SELF; no mpirun needed) and MPI_Finalize at exit. hypre types stay in the .cc.

#include <memory>
#include <string>
#include <vector>

#include "field/face_system.h"
#include "field/linear_solver.h"

namespace shoal::field {

/// Settings of PfmgSolver. Defaults come from the tolerance study in docs/solver-tolerance.md.
struct PfmgOptions {
  /// Stop when ||b - A x||_2 / ||b||_2 <= relative_tolerance (per right-hand side).
  /// Default 1e-10: the loosest tolerance that keeps every receiver-pair transfer resistance
  /// within 1e-6 relative of a direct solve (docs/solver-tolerance.md). Range (0, 1).
  double relative_tolerance = 1e-10;
  /// PCG iteration limit per right-hand side; more means NumericalError. Range >= 1.
  int max_iterations = 200;
  /// PFMG smoother sweeps before and after each coarse correction. Range 1..10.
  int relax_sweeps = 1;

  /// Throws shoal::InputError naming the field, its value and the allowed range.
  void Validate() const;
};

/// hypre Struct PFMG-PCG implementing LinearSolver. Not copyable; one instance per grid.
class PfmgSolver final : public LinearSolver {
 public:
  /// Throws InputError if `options` are invalid.
  explicit PfmgSolver(const PfmgOptions& options = {});
  ~PfmgSolver() override;
  PfmgSolver(const PfmgSolver&) = delete;
  PfmgSolver& operator=(const PfmgSolver&) = delete;

  /// Builds the hypre grid, stencil and matrix from `system` and runs the PFMG setup.
  /// Throws InputError if the system's arrays do not match its dimensions.
  void Setup(const FaceSystem& system) override;
  /// Writes the changed matrix entries in place and re-runs the PFMG setup. The rows touched
  /// are the cells in `changed_cells` and their face neighbours (plus the old and new ground
  /// cell); an empty list means "unknown", and every row is rewritten. Cells may switch
  /// between active and inactive. A different grid size runs Setup instead.
  void Update(const FaceSystem& system, const std::vector<int>& changed_cells) override;
  /// Solves the columns of `b` (num_cells x n) one after another, each PCG warm-started from
  /// the matching column of `*x` (zeroed if `*x` has the wrong shape). In the first Solve
  /// after an Update, cells that turned from insulator to water start from the mean of their
  /// neighbours' guesses instead of the 0 V they had. Inactive cells return 0 V. Throws NumericalError (iterations, residual, what to change) if a column does not
  /// converge within max_iterations or the result is not finite.
  void Solve(const Eigen::MatrixXd& b, Eigen::MatrixXd* x) override;
  const SolverStats& stats() const override { return stats_; }

  /// PCG iterations of the last right-hand side solved.
  int last_iterations() const { return last_iterations_; }
  const PfmgOptions& options() const { return options_; }

  /// Estimated bytes of matrix, PFMG hierarchy and Krylov vectors for a grid of `num_cells`
  /// cells (`three_d` selects the 7-point operator). Used by SolverStats and solver_strategy.
  static double EstimateMemoryBytes(long num_cells, bool three_d);

 private:
  struct Hypre;  // hypre handles, defined in the .cc

  void WriteRows(const FaceSystem& system, const int lower[3], const int upper[3]);
  void BuildPreconditioner();
  void FillNewlyActiveGuess();

  PfmgOptions options_;
  SolverStats stats_;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  int ground_cell_ = -1;
  int last_iterations_ = 0;
  std::unique_ptr<Hypre> hypre_;
  // Workspace (allocated in Setup, reused): stencil values of a box, one vector's values.
  std::vector<double> box_values_;
  std::vector<double> vector_values_;
  std::vector<uint8_t> active_;  // copy of the active mask of the last Setup/Update
  std::vector<int> newly_active_;      // cells that turned active in the last Update
  std::vector<uint8_t> fill_pending_;  // scratch of FillNewlyActiveGuess, one per cell
};

}  // namespace shoal::field
