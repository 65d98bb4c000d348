#pragma once
/// PFMG-preconditioned conjugate gradients (hypre's Struct interface) for the field problem.
///
/// The FaceSystem maps onto hypre's structured grid one to one: a 7-point stencil in 3D, a
/// 5-point stencil when nz = 1. Inactive cells stay in the grid as identity rows with a zero
/// right-hand side, so a body moving through the grid only changes matrix entries and never
/// the grid. Faces with an inactive cell on either side are treated as closed (conductance 0),
/// so the active part of the operator is exactly the FaceSystem's A.
///
/// Right-hand sides are solved side by side on PfmgOptions::num_threads threads, each with
/// its own complete hypre system (grid, matrix copy, PFMG hierarchy, vectors); results are
/// bitwise identical for any thread count (docs/solver-tolerance.md, "Threads").
///
/// hypre runs on MPI: the first PfmgSolver calls MPI_Init_thread(MPI_THREAD_MULTIPLE) if
/// nobody has (single rank, MPI_COMM_SELF; no mpirun needed) and MPI_Finalize at exit. If MPI
/// was started by someone else without MPI_THREAD_MULTIPLE, one thread is used. hypre types
/// stay in the .cc.

#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "field/face_system.h"
#include "field/linear_solver.h"

namespace shoal::field {

/// Smoother of the PFMG V-cycle (values are hypre's relax_type codes). Only symmetric
/// smoothers are offered: CG needs a symmetric preconditioner.
enum class PfmgRelaxation {
  kJacobi = 0,          ///< plain Jacobi (PCG does not converge on the 1 cm tank)
  kWeightedJacobi = 1,  ///< weighted Jacobi (hypre's default)
  /// Red/black Gauss-Seidel, red-black before and black-red after the coarse correction.
  /// hypre pairs it with non-Galerkin coarse operators, with the same breakdown (below).
  kRedBlackGaussSeidel = 2,
};

/// Coarse-level operators of PFMG (values are hypre's rap_type codes).
enum class PfmgCoarseOperator {
  kGalerkin = 0,     ///< R A P: 19-point (3D) / 9-point (2D) coarse stencils
  /// Averaged 7-point (3D) / 5-point (2D) coarse stencils: cheaper (3D tank: setup 5 instead
  /// of 17 ms, 30% less per iteration, same iterations) but 2x the iterations in 2D, and PCG
  /// breaks down on some grids (16^3 with an insulating block; reported as NumericalError).
  kNonGalerkin = 1,
};

/// Automatic PCG tolerances (PfmgOptions::relative_tolerance = 0), from the tolerance study
/// (docs/solver-tolerance.md): every transfer resistance within 1e-6 relative of a direct
/// solve, cold and warm-started after a one-cell move. 2D: the loosest that passes (warm
/// starts need a decade more than cold ones). 3D: one decade below the loosest (1e-9 passes
/// with a 4x margin only).
inline constexpr double kPfmgTolerance3D = 1e-10;
inline constexpr double kPfmgTolerance2D = 1e-11;

/// Upper limit of PfmgOptions::num_threads.
inline constexpr int kMaxPfmgThreads = 64;

/// Settings of PfmgSolver. Defaults come from the tolerance study in docs/solver-tolerance.md.
struct PfmgOptions {
  /// Stop when ||b - A x||_2 / ||b||_2 <= relative_tolerance (per right-hand side).
  /// 0 (the default) = automatic: kPfmgTolerance3D on 3D grids, kPfmgTolerance2D on 2D
  /// sheets. Range 0 or (0, 1).
  double relative_tolerance = 0;
  /// PCG iteration limit per right-hand side; more means NumericalError. Range >= 1.
  int max_iterations = 200;
  /// PFMG smoother sweeps before and after each coarse correction. Range 1..10.
  int relax_sweeps = 1;
  /// PFMG smoother.
  PfmgRelaxation relaxation = PfmgRelaxation::kWeightedJacobi;
  /// Weight of (weighted) Jacobi; 0 = hypre's choice per level (from the grid spacing).
  /// Range [0, 1]; ignored by red/black Gauss-Seidel.
  double jacobi_weight = 0;
  /// PFMG coarse-level operators.
  PfmgCoarseOperator coarse_operator = PfmgCoarseOperator::kGalerkin;
  /// hypre's SetSkipRelax: skip smoothing on levels where an isotropic problem does not
  /// need it (hypre's default is on).
  bool skip_relax = true;
  /// Threads solving right-hand sides side by side, each with its own complete hypre system
  /// (matrix copy, hierarchy, vectors): memory grows with the count. Results are bitwise
  /// identical for any count. 0 = automatic: min(2, hardware threads). Falls back to 1 if MPI
  /// was started without MPI_THREAD_MULTIPLE (e.g. by shoal batch under mpirun). Default 1:
  /// on the 2-core reference machine two lanes did not pay (docs/solver-tolerance.md,
  /// "Threads"). Range 0..kMaxPfmgThreads.
  int num_threads = 1;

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
  /// Solves the columns of `b` (num_cells x n), column c on lane c mod num_lanes() (lanes run
  /// in parallel, each through its columns in order), each PCG warm-started from the matching
  /// column of `*x` (zeroed if `*x` has the wrong shape). In the first Solve after an Update,
  /// cells that turned from insulator to water start from the mean of their neighbours'
  /// guesses instead of the 0 V they had. Inactive cells return 0 V. Throws NumericalError
  /// (iterations, residual, what to change) for the first column, in column order, that does
  /// not converge within max_iterations, breaks down (true residual above 10x the tolerance)
  /// or is not finite; the columns that converged are written to `*x` even then.
  void Solve(const Eigen::MatrixXd& b, Eigen::MatrixXd* x) override;
  const SolverStats& stats() const override { return stats_; }

  /// PCG iterations of the last right-hand side solved.
  int last_iterations() const { return last_iterations_; }
  const PfmgOptions& options() const { return options_; }
  /// The PCG tolerance in use since the last Setup (options().relative_tolerance, or the
  /// automatic one for the grid's dimension); 0 before Setup.
  double tolerance() const { return tolerance_; }

  /// Estimated bytes of matrix, PFMG hierarchy and Krylov vectors for a grid of `num_cells`
  /// cells (`three_d` selects the 7-point operator). Used by SolverStats and solver_strategy.
  /// `lanes` hypre systems (one per thread) are counted.
  static double EstimateMemoryBytes(long num_cells, bool three_d, int lanes = 1);
  /// Solver lanes (threads) in use since the last Setup; 0 before Setup.
  int num_lanes() const;

 private:
  struct Hypre;  // hypre handles, defined in the .cc
  struct Lane;   // one complete hypre system (one per thread), defined in the .cc
  /// Outcome of one column's solve on a lane (filled on the lane's thread).
  struct ColumnResult {
    bool ok = false;
    int iterations = 0;
    double relative_residual = 0;
    std::string error;             // NumericalError message if !ok and no exception
    std::exception_ptr exception;  // anything thrown on the lane's thread
  };

  void WriteRows(const FaceSystem& system, const int lower[3], const int upper[3]);
  void BuildPreconditioner();
  void BuildLanePreconditioner(Lane& lane) const;
  ColumnResult SolveColumn(Lane& lane, const Eigen::MatrixXd& b, Eigen::MatrixXd* x,
                           Eigen::Index col) const;

  PfmgOptions options_;
  SolverStats stats_;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  int ground_cell_ = -1;
  double tolerance_ = 0;  // PCG relative residual tolerance, resolved in Setup
  int last_iterations_ = 0;
  std::unique_ptr<Hypre> hypre_;
  // Workspace (allocated in Setup, reused): stencil values of a box, one vector's values.
  std::vector<double> box_values_;
  std::vector<uint8_t> active_;  // copy of the active mask of the last Setup/Update
  std::vector<int> newly_active_;  // cells that turned active in the last Update
};

}  // namespace shoal::field
