#pragma once
/// Geometric multigrid-preconditioned conjugate gradients on the structured field grid
/// (shoal's own; no external solver).
///
/// The hierarchy is cell-centred aggregation: each coarse cell is a 2 x 2 x 2 block of fine
/// cells (2 x 2 in 2D; odd axes end in a half block), interpolation P is piecewise constant,
/// restriction is P^T, and the coarse operator is (1 / coarse_scale) P^T A P. P^T A P of a
/// 7-point (5-point) finite-volume operator is again one: a coarse face conductance is the sum
/// of the fine face conductances it covers, so insulating faces stay closed on every level,
/// the coarse operators stay symmetric positive definite, and they cost one array per axis.
/// Dividing by coarse_scale in [1, 2) is the over-correction that piecewise-constant
/// aggregation needs (Braess 1995; on a uniform grid the rediscretised operator is P^T A P / 2),
/// and below 2 keeps the cycle a symmetric positive definite preconditioner (each coarse
/// correction is then contractive in the energy norm). Coarsening stops at
/// kMultigridCoarsestCells cells, solved by a dense Cholesky factor.
///
/// Smoother: red/black Gauss-Seidel, red then black before the coarse correction and black
/// then red after (a symmetric cycle), all sweeps of a half-cycle fused into one wavefront
/// pass over memory. Below the finest level the cycle is a W-cycle by default. The cycle runs in single precision (it is memory bound; PCG's residuals and
/// updates stay in double). Right-hand sides are solved kMultigridLanes at a time in lock
/// step: every kernel loads a cell's conductances once for all of them and works on them as
/// one SIMD vector, which is what makes the cycle cheaper than hypre's PFMG here
/// (docs/multigrid.md).
/// Each column's arithmetic is independent of the others, so its result is bitwise the same
/// whichever columns it is solved with. Single-threaded.
///
/// Inactive cells stay in the grid with no faces and 0 V, as in PfmgSolver: a moving body
/// only changes conductances.

#include <memory>
#include <vector>

#include "field/face_system.h"
#include "field/linear_solver.h"

namespace shoal::field {

/// Automatic PCG tolerance (MultigridOptions::relative_tolerance = 0), from the tolerance
/// study (bench/field_tolerance, docs/multigrid.md): the loosest tolerance that keeps every
/// transfer resistance within 1e-6 relative of a direct solve, cold and warm-started after a
/// one-cell move, is 1e-9 in 3D and 1e-8 in 2D. One decade below that kept every R within
/// 1.9e-8 (3D) and 4.4e-9 (2D) of CHOLMOD in the study, and within 1.6e-8 in the solver's
/// tests: a margin of about 50x on the 1e-6 asked.
inline constexpr double kMultigridTolerance = 1e-10;
/// Coarsening stops when a level has at most this many cells (solved by a dense factor).
inline constexpr long kMultigridCoarsestCells = 128;
/// Right-hand sides per lock-step group (the SIMD width of the PCG kernels, in doubles).
inline constexpr int kMultigridLanes = 4;

/// Settings of MultigridSolver; defaults from the study in docs/multigrid.md
/// (bench/multigrid_tuning_bench).
struct MultigridOptions {
  /// Stop when ||b - A x||_2 / ||b||_2 <= relative_tolerance (per right-hand side).
  /// 0 (the default) = kMultigridTolerance. Range 0 or (0, 1).
  double relative_tolerance = 0;
  /// PCG iteration limit per right-hand side; more means NumericalError. Range >= 1.
  int max_iterations = 200;
  /// Red/black Gauss-Seidel sweeps before and after each coarse correction. Range 1..10.
  int smoothing_sweeps = 2;
  /// Over-correction: coarse operators are (1 / coarse_scale) P^T A P. Range [1, 2).
  double coarse_scale = 1.8;
  /// W-cycle below the finest level (each coarse level visited twice per visit of its parent);
  /// false = V-cycle.
  bool w_cycle = true;

  /// Throws shoal::InputError naming the field, its value and the allowed range.
  void Validate() const;
};

/// Multigrid-PCG implementing LinearSolver. Not copyable; one instance per grid.
class MultigridSolver final : public LinearSolver {
 public:
  /// Throws InputError if `options` are invalid.
  explicit MultigridSolver(const MultigridOptions& options = {});
  ~MultigridSolver() override;
  MultigridSolver(const MultigridSolver&) = delete;
  MultigridSolver& operator=(const MultigridSolver&) = delete;

  /// Builds the hierarchy. Throws InputError if the system's arrays do not match its
  /// dimensions or its ground is unusable; NumericalError if some active cell has no open
  /// path to the ground cell (water sealed off: A is singular) or the coarsest operator is
  /// not positive definite.
  void Setup(const FaceSystem& system) override;
  /// Rebuilds the hierarchy in place for the new conductances (O(cells), ~2.5 ms at 150k
  /// cells; `changed_cells` is only checked to lie in the grid). Cells may switch between
  /// active and inactive. A different grid size runs Setup. Throws as Setup does.
  void Update(const FaceSystem& system, const std::vector<int>& changed_cells) override;
  /// Solves the columns of `b` (num_cells x n), kMultigridLanes at a time, each warm-started
  /// from the matching column of `*x` (zeroed if `*x` has the wrong shape). In the first Solve
  /// after an Update, cells that turned from insulator to water start from the mean of their
  /// neighbours' guesses. Inactive cells return 0 V. Throws NumericalError (iterations,
  /// residual, what to change) for the first column, in column order, that does not converge
  /// within max_iterations, breaks down or is not finite; the columns that converged are
  /// written to `*x`. A column converges when its true residual is within 10x the tolerance
  /// or at double precision's rounding floor (very high conductor contrast). A zero column
  /// gives 0 V. Throws NumericalError if the last Setup or Update failed.
  void Solve(const Eigen::MatrixXd& b, Eigen::MatrixXd* x) override;
  const SolverStats& stats() const override { return stats_; }

  /// PCG iterations of the last right-hand side solved.
  int last_iterations() const { return last_iterations_; }
  const MultigridOptions& options() const { return options_; }
  /// The PCG tolerance in use (options().relative_tolerance or kMultigridTolerance).
  double tolerance() const;
  /// Levels of the hierarchy since the last Setup/Update (1 = the fine grid is the coarsest).
  int num_levels() const;

  /// Estimated bytes of the hierarchy and the Krylov vectors for a grid of `num_cells` cells.
  static double EstimateMemoryBytes(long num_cells, bool three_d);

 private:
  struct Hierarchy;  // levels, coarsest factor and work vectors, defined in the .cc

  MultigridOptions options_;
  SolverStats stats_;
  int last_iterations_ = 0;
  std::unique_ptr<Hierarchy> hierarchy_;
  bool ready_ = false;               // the last Setup/Update succeeded
  std::vector<uint8_t> active_;      // active mask of the last Setup/Update
  std::vector<int> newly_active_;    // cells that turned active in the last Update
};

}  // namespace shoal::field
