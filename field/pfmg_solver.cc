#include "field/pfmg_solver.h"

#include <HYPRE_krylov.h>
#include <HYPRE_struct_ls.h>
#include <HYPRE_struct_mv.h>
#include <HYPRE_utilities.h>
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <sstream>
#include <thread>

#include "common/error.h"
#include "field/internal/face_system_check.h"
#include "field/internal/newly_active_guess.h"

namespace shoal::field {
namespace {

static_assert(sizeof(HYPRE_Int) == sizeof(int), "hypre must be built with 32-bit integers");
static_assert(sizeof(HYPRE_Real) == sizeof(double), "hypre must be built with double reals");

using Clock = std::chrono::steady_clock;
double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// hypre returns its one global, sticky error flag from every call. A convergence failure
/// (HYPRE_ERROR_CONV) of any lane's PCG shows up in every later call on every thread until
/// cleared, so that bit is ignored here (Solve judges convergence from each PCG's own
/// state); any other bit is a bug in how we drive hypre (bad sizes, call order).
void CheckHypre(HYPRE_Int flag, const char* call) {
  SHOAL_CHECK((flag & ~HYPRE_ERROR_CONV) == 0) << call << " returned hypre error flag " << flag;
}

/// Initialises MPI (single rank) and hypre once per process. MPI is finalised at exit only
/// if we started it. Returns true if MPI allows calls from several threads at once
/// (MPI_THREAD_MULTIPLE): hypre's inner products call MPI_Allreduce (on MPI_COMM_SELF), so
/// solver lanes may run on their own threads only then.
bool EnsureRuntime() {
  static const bool thread_multiple = [] {
    int mpi_up = 0;
    MPI_Initialized(&mpi_up);
    int provided = MPI_THREAD_SINGLE;
    if (!mpi_up) {
      SHOAL_CHECK(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_MULTIPLE, &provided) ==
                  MPI_SUCCESS)
          << "MPI_Init_thread failed";
      std::atexit([] {
        int finalized = 0;
        MPI_Finalized(&finalized);
        if (!finalized) MPI_Finalize();
      });
    } else {
      MPI_Query_thread(&provided);  // someone else (shoal batch under mpirun) started MPI
    }
    CheckHypre(HYPRE_Init(), "HYPRE_Init");
    return provided >= MPI_THREAD_MULTIPLE;
  }();
  return thread_multiple;
}

/// Runs fn(0), ..., fn(count - 1), each on its own thread except fn(0) on the caller's.
/// `fn` must not throw.
template <typename Fn>
void RunLanes(int count, const Fn& fn) {
  std::vector<std::thread> threads;
  threads.reserve(static_cast<size_t>(std::max(0, count - 1)));
  for (int l = 1; l < count; ++l) threads.emplace_back([&fn, l] { fn(l); });
  fn(0);
  for (std::thread& t : threads) t.join();
}

/// The true relative residual ||b - A x|| / ||b|| of a converged PCG may exceed the recurrence
/// residual by rounding (~ machine epsilon times the condition number); 10x tolerance allows
/// that and still flags a breakdown, whose true residual is O(1). The floor keeps tolerances
/// near machine precision (1e-14) from failing on rounding alone.
constexpr double kTrueResidualSlack = 10;
constexpr double kTrueResidualFloor = 1e-12;

// Stencil entry order: centre, then -x, +x, -y, +y, -z, +z (the last two only in 3D).
constexpr int kOffsets[7][3] = {{0, 0, 0},  {-1, 0, 0}, {1, 0, 0}, {0, -1, 0},
                                {0, 1, 0},  {0, 0, -1}, {0, 0, 1}};

}  // namespace

void PfmgOptions::Validate() const {
  if (!(relative_tolerance == 0 || (relative_tolerance > 0 && relative_tolerance < 1))) {
    std::ostringstream m;
    m << "pfmg.relative_tolerance = " << relative_tolerance
      << "; must be in (0, 1), or 0 for automatic";
    throw InputError(m.str());
  }
  if (max_iterations < 1) {
    std::ostringstream m;
    m << "pfmg.max_iterations = " << max_iterations << "; must be >= 1";
    throw InputError(m.str());
  }
  if (relax_sweeps < 1 || relax_sweeps > 10) {
    std::ostringstream m;
    m << "pfmg.relax_sweeps = " << relax_sweeps << "; must be in 1..10";
    throw InputError(m.str());
  }
  const int relax = static_cast<int>(relaxation);
  if (relax < 0 || relax > 2) {
    std::ostringstream m;
    m << "pfmg.relaxation = " << relax
      << "; must be 0 (Jacobi), 1 (weighted Jacobi) or 2 (red/black Gauss-Seidel)";
    throw InputError(m.str());
  }
  if (!(jacobi_weight >= 0 && jacobi_weight <= 1)) {
    std::ostringstream m;
    m << "pfmg.jacobi_weight = " << jacobi_weight << "; must be in [0, 1] (0 = hypre's choice)";
    throw InputError(m.str());
  }
  const int rap = static_cast<int>(coarse_operator);
  if (rap < 0 || rap > 1) {
    std::ostringstream m;
    m << "pfmg.coarse_operator = " << rap << "; must be 0 (Galerkin) or 1 (non-Galerkin)";
    throw InputError(m.str());
  }
  if (num_threads < 0 || num_threads > kMaxPfmgThreads) {
    std::ostringstream m;
    m << "pfmg.num_threads = " << num_threads << "; must be in 0.." << kMaxPfmgThreads
      << " (0 = automatic)";
    throw InputError(m.str());
  }
}

/// One complete hypre system: grid, matrix (a copy of the operator), vectors and solvers.
/// Lanes share no hypre object, so they may solve on different threads; all lanes hold
/// bitwise the same matrix and hence build bitwise the same PFMG hierarchy.
struct PfmgSolver::Lane {
  HYPRE_StructGrid grid = nullptr;
  HYPRE_StructStencil stencil = nullptr;
  HYPRE_StructMatrix a = nullptr;
  HYPRE_StructVector b = nullptr, x = nullptr, r = nullptr;
  HYPRE_StructSolver pcg = nullptr, pfmg = nullptr;
  std::vector<double> values;         // one vector's values, staging for hypre
  std::vector<uint8_t> fill_pending;  // scratch of FillNewlyActiveGuess, one per cell

  void DestroySolvers() {
    if (pcg) HYPRE_StructPCGDestroy(pcg);
    if (pfmg) HYPRE_StructPFMGDestroy(pfmg);
    pcg = pfmg = nullptr;
  }
  ~Lane() {
    DestroySolvers();
    if (r) HYPRE_StructVectorDestroy(r);
    if (x) HYPRE_StructVectorDestroy(x);
    if (b) HYPRE_StructVectorDestroy(b);
    if (a) HYPRE_StructMatrixDestroy(a);
    if (stencil) HYPRE_StructStencilDestroy(stencil);
    if (grid) HYPRE_StructGridDestroy(grid);
  }
};

struct PfmgSolver::Hypre {
  int ndim = 3;
  int lower[3] = {0, 0, 0}, upper[3] = {0, 0, 0};  // the whole grid's box
  std::vector<std::unique_ptr<Lane>> lanes;
};

PfmgSolver::PfmgSolver(const PfmgOptions& options) : options_(options) {
  options_.Validate();
  stats_.name = "pfmg-pcg";
}

PfmgSolver::~PfmgSolver() = default;

int PfmgSolver::num_lanes() const { return hypre_ ? static_cast<int>(hypre_->lanes.size()) : 0; }

double PfmgSolver::EstimateMemoryBytes(long num_cells, bool three_d, int lanes) {
  // Fine matrix: 7 (5) doubles per cell. PFMG semi-coarsens one axis per level, so the coarse
  // levels together hold about as many cells as the fine grid; their Galerkin operators have
  // up to 19 (9) entries, interpolation and restriction 2 each, and each level keeps ~4
  // vectors. PCG adds 4 vectors and PfmgSolver 3 hypre vectors plus 2 staging arrays.
  // Each solver lane (one per thread) holds all of this; the box staging buffer is shared.
  const double stencil = three_d ? 7 : 5;
  const double coarse_stencil = three_d ? 19 : 9;
  const double doubles_per_cell = stencil + coarse_stencil + 4 + 2 * 4 + 4 + 3 + 1;
  return 8.0 * doubles_per_cell * static_cast<double>(num_cells) * std::max(1, lanes) +
         8.0 * (stencil + 1) * static_cast<double>(num_cells);  // staging buffers
}

void PfmgSolver::Setup(const FaceSystem& system) {
  const auto start = Clock::now();
  const bool thread_multiple = EnsureRuntime();
  internal::CheckFaceSystem(system);
  const long n = system.num_cells();
  const bool three_d = system.nz > 1;

  nx_ = system.nx;
  ny_ = system.ny;
  nz_ = system.nz;
  hypre_ = std::make_unique<Hypre>();
  Hypre& h = *hypre_;
  h.ndim = three_d ? 3 : 2;
  h.upper[0] = nx_ - 1;
  h.upper[1] = ny_ - 1;
  h.upper[2] = nz_ - 1;
  tolerance_ = options_.relative_tolerance > 0 ? options_.relative_tolerance
               : three_d                       ? kPfmgTolerance3D
                                               : kPfmgTolerance2D;

  // Lanes: one per thread, only if MPI allows concurrent calls (see EnsureRuntime).
  int lanes = options_.num_threads;
  if (lanes == 0) {
    lanes = std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1, 2);
  }
  if (!thread_multiple) lanes = 1;

  const int entries = 2 * h.ndim + 1;
  for (int l = 0; l < lanes; ++l) {
    h.lanes.push_back(std::make_unique<Lane>());
    Lane& lane = *h.lanes.back();
    // Grid: one box covering every cell, on this rank alone.
    CheckHypre(HYPRE_StructGridCreate(MPI_COMM_SELF, h.ndim, &lane.grid), "StructGridCreate");
    CheckHypre(HYPRE_StructGridSetExtents(lane.grid, h.lower, h.upper), "StructGridSetExtents");
    CheckHypre(HYPRE_StructGridAssemble(lane.grid), "StructGridAssemble");
    CheckHypre(HYPRE_StructStencilCreate(h.ndim, entries, &lane.stencil), "StructStencilCreate");
    for (int e = 0; e < entries; ++e) {
      int offset[3] = {kOffsets[e][0], kOffsets[e][1], kOffsets[e][2]};
      CheckHypre(HYPRE_StructStencilSetElement(lane.stencil, e, offset),
                 "StructStencilSetElement");
    }
    CheckHypre(HYPRE_StructMatrixCreate(MPI_COMM_SELF, lane.grid, lane.stencil, &lane.a),
               "StructMatrixCreate");
    CheckHypre(HYPRE_StructMatrixInitialize(lane.a), "StructMatrixInitialize");
    for (HYPRE_StructVector* v : {&lane.b, &lane.x, &lane.r}) {
      CheckHypre(HYPRE_StructVectorCreate(MPI_COMM_SELF, lane.grid, v), "StructVectorCreate");
      CheckHypre(HYPRE_StructVectorInitialize(*v), "StructVectorInitialize");
      CheckHypre(HYPRE_StructVectorAssemble(*v), "StructVectorAssemble");
    }
    lane.values.assign(static_cast<size_t>(n), 0.0);
  }

  box_values_.assign(static_cast<size_t>(n) * entries, 0.0);
  active_ = system.active;
  newly_active_.clear();
  ground_cell_ = system.ground_cell;
  WriteRows(system, h.lower, h.upper);
  for (auto& lane : h.lanes) {
    CheckHypre(HYPRE_StructMatrixAssemble(lane->a), "StructMatrixAssemble");
  }
  BuildPreconditioner();

  stats_.setups += 1;
  stats_.memory_bytes = EstimateMemoryBytes(n, three_d, lanes);
  stats_.setup_seconds += SecondsSince(start);
}

void PfmgSolver::WriteRows(const FaceSystem& s, const int lower[3], const int upper[3]) {
  Hypre& h = *hypre_;
  const int entries = 2 * h.ndim + 1;
  const bool three_d = h.ndim == 3;
  // The conductance of the face between cell c and its neighbour across `e`, or 0 if the
  // neighbour is off the grid or either side is inactive.
  auto face = [&](int i, int j, int k, int e) -> double {
    const int ni = i + kOffsets[e][0], nj = j + kOffsets[e][1], nk = k + kOffsets[e][2];
    if (ni < 0 || ni >= nx_ || nj < 0 || nj >= ny_ || nk < 0 || nk >= nz_) return 0.0;
    if (!s.active[s.CellIndex(ni, nj, nk)]) return 0.0;
    switch (e) {
      case 1: return s.gx[s.XFace(i, j, k)];
      case 2: return s.gx[s.XFace(i + 1, j, k)];
      case 3: return s.gy[s.YFace(i, j, k)];
      case 4: return s.gy[s.YFace(i, j + 1, k)];
      case 5: return s.gz[s.ZFace(i, j, k)];
      default: return s.gz[s.ZFace(i, j, k + 1)];
    }
  };
  size_t p = 0;
  for (int k = lower[2]; k <= (three_d ? upper[2] : 0); ++k) {
    for (int j = lower[1]; j <= upper[1]; ++j) {
      for (int i = lower[0]; i <= upper[0]; ++i) {
        const int c = s.CellIndex(i, j, k);
        double* row = &box_values_[p];
        p += entries;
        if (!s.active[c]) {  // identity row: x_c = b_c = 0
          row[0] = 1.0;
          std::fill(row + 1, row + entries, 0.0);
          continue;
        }
        double diagonal = c == s.ground_cell ? s.ground_conductance : 0.0;
        for (int e = 1; e < entries; ++e) {
          const double g = face(i, j, k, e);
          row[e] = -g;
          diagonal += g;
        }
        row[0] = diagonal;
      }
    }
  }
  int stencil_indices[7] = {0, 1, 2, 3, 4, 5, 6};
  int lo[3] = {lower[0], lower[1], lower[2]}, hi[3] = {upper[0], upper[1], upper[2]};
  for (auto& lane : h.lanes) {
    CheckHypre(HYPRE_StructMatrixSetBoxValues(lane->a, lo, hi, entries, stencil_indices,
                                              box_values_.data()),
               "StructMatrixSetBoxValues");
  }
}

void PfmgSolver::BuildPreconditioner() {
  // hypre's PFMG keeps its hierarchy until destroyed; a new matrix needs a new one. Each lane
  // builds its own from its own (identical) matrix, the lanes in parallel.
  RunLanes(num_lanes(), [this](int l) { BuildLanePreconditioner(*hypre_->lanes[l]); });
}

void PfmgSolver::BuildLanePreconditioner(Lane& lane) const {
  lane.DestroySolvers();
  CheckHypre(HYPRE_StructPFMGCreate(MPI_COMM_SELF, &lane.pfmg), "StructPFMGCreate");
  CheckHypre(HYPRE_StructPFMGSetMaxIter(lane.pfmg, 1), "StructPFMGSetMaxIter");
  CheckHypre(HYPRE_StructPFMGSetTol(lane.pfmg, 0.0), "StructPFMGSetTol");
  CheckHypre(HYPRE_StructPFMGSetZeroGuess(lane.pfmg), "StructPFMGSetZeroGuess");
  CheckHypre(HYPRE_StructPFMGSetNumPreRelax(lane.pfmg, options_.relax_sweeps),
             "PFMGSetNumPreRelax");
  CheckHypre(HYPRE_StructPFMGSetNumPostRelax(lane.pfmg, options_.relax_sweeps),
             "PFMGSetNumPostRelax");
  CheckHypre(HYPRE_StructPFMGSetRelaxType(lane.pfmg, static_cast<int>(options_.relaxation)),
             "PFMGSetRelaxType");
  if (options_.jacobi_weight > 0) {
    CheckHypre(HYPRE_StructPFMGSetJacobiWeight(lane.pfmg, options_.jacobi_weight),
               "PFMGSetJacobiWeight");
  }
  CheckHypre(HYPRE_StructPFMGSetRAPType(lane.pfmg, static_cast<int>(options_.coarse_operator)),
             "PFMGSetRAPType");
  CheckHypre(HYPRE_StructPFMGSetSkipRelax(lane.pfmg, options_.skip_relax ? 1 : 0),
             "PFMGSetSkipRelax");

  CheckHypre(HYPRE_StructPCGCreate(MPI_COMM_SELF, &lane.pcg), "StructPCGCreate");
  CheckHypre(HYPRE_StructPCGSetTol(lane.pcg, tolerance_), "StructPCGSetTol");
  CheckHypre(HYPRE_StructPCGSetMaxIter(lane.pcg, options_.max_iterations),
             "StructPCGSetMaxIter");
  CheckHypre(HYPRE_StructPCGSetTwoNorm(lane.pcg, 1), "StructPCGSetTwoNorm");  // ||r|| / ||b||
  CheckHypre(HYPRE_StructPCGSetRelChange(lane.pcg, 0), "StructPCGSetRelChange");
  CheckHypre(HYPRE_StructPCGSetPrecond(lane.pcg, HYPRE_StructPFMGSolve, HYPRE_StructPFMGSetup,
                                       lane.pfmg),
             "StructPCGSetPrecond");
  CheckHypre(HYPRE_StructPCGSetup(lane.pcg, lane.a, lane.b, lane.x), "StructPCGSetup");
}

void PfmgSolver::Update(const FaceSystem& system, const std::vector<int>& changed_cells) {
  if (!hypre_ || system.nx != nx_ || system.ny != ny_ || system.nz != nz_) {
    Setup(system);
    return;
  }
  const auto start = Clock::now();
  internal::CheckFaceSystem(system);
  const long n = system.num_cells();
  Hypre& h = *hypre_;
  for (int c : changed_cells) {
    if (c < 0 || c >= n) {
      std::ostringstream m;
      m << "FaceSystem update: changed cell " << c << " outside 0.." << n - 1;
      throw InputError(m.str());
    }
  }
  // Rows touched: one box around the changed cells grown by one cell (their face neighbours),
  // and the old and new ground cells in boxes of their own (far from the change, they would
  // make one common box large).
  auto write_box = [&](const int* box_lo, const int* box_hi) {
    int l[3], u[3];
    for (int d = 0; d < 3; ++d) {
      l[d] = std::max(box_lo[d] - 1, 0);
      u[d] = std::min(box_hi[d] + 1, (d == 0 ? nx_ : d == 1 ? ny_ : nz_) - 1);
    }
    WriteRows(system, l, u);
  };
  if (changed_cells.empty()) {
    WriteRows(system, h.lower, h.upper);
  } else {
    int clo[3] = {nx_, ny_, nz_}, chi[3] = {-1, -1, -1};
    for (int c : changed_cells) {
      const int ijk[3] = {c % nx_, (c / nx_) % ny_, c / (nx_ * ny_)};
      for (int d = 0; d < 3; ++d) {
        clo[d] = std::min(clo[d], ijk[d]);
        chi[d] = std::max(chi[d], ijk[d]);
      }
    }
    write_box(clo, chi);
    for (int g : {ground_cell_, system.ground_cell}) {
      const int ijk[3] = {g % nx_, (g / nx_) % ny_, g / (nx_ * ny_)};
      write_box(ijk, ijk);
    }
  }
  for (auto& lane : h.lanes) {
    CheckHypre(HYPRE_StructMatrixAssemble(lane->a), "StructMatrixAssemble");
  }
  // Cells that became water carry no useful warm-start value (0 V from the insulator).
  newly_active_.clear();
  for (long c = 0; c < n; ++c)
    if (system.active[c] && !active_[c]) newly_active_.push_back(static_cast<int>(c));
  active_ = system.active;
  ground_cell_ = system.ground_cell;
  BuildPreconditioner();
  stats_.updates += 1;
  stats_.update_seconds += SecondsSince(start);
}

PfmgSolver::ColumnResult PfmgSolver::SolveColumn(Lane& lane, const Eigen::MatrixXd& b,
                                                 Eigen::MatrixXd* x, Eigen::Index col) const {
  // Runs on a lane's thread: touches only `lane`, column `col` of *x, and const members.
  // Throws nothing; failures are reported in the result and thrown by Solve.
  ColumnResult result;
  try {
    const long n = long{nx_} * ny_ * nz_;
    std::vector<double>& values = lane.values;
    // Right-hand side and initial guess, with inactive cells pinned to 0.
    double b_norm2 = 0;
    for (long c = 0; c < n; ++c) {
      values[c] = active_[c] ? b(c, col) : 0.0;
      b_norm2 += values[c] * values[c];
    }
    if (!std::isfinite(b_norm2)) {
      result.error = "PfmgSolver: right-hand side is not finite";
      return result;
    }
    if (b_norm2 == 0) {  // A is SPD: the unique solution is 0
      x->col(col).setZero();
      result.ok = true;
      return result;
    }
    const Hypre& h = *hypre_;
    int lo[3] = {h.lower[0], h.lower[1], h.lower[2]};  // hypre takes non-const boxes
    int hi[3] = {h.upper[0], h.upper[1], h.upper[2]};
    CheckHypre(HYPRE_StructVectorSetBoxValues(lane.b, lo, hi, values.data()),
               "StructVectorSetBoxValues(b)");
    CheckHypre(HYPRE_StructVectorSetBoxValues(lane.r, lo, hi, values.data()),
               "StructVectorSetBoxValues(r)");
    for (long c = 0; c < n; ++c) {
      const double guess = (*x)(c, col);
      values[c] = active_[c] && std::isfinite(guess) ? guess : 0.0;
    }
    internal::FillNewlyActiveGuess(nx_, ny_, nz_, active_, newly_active_, values.data(),
                                   &lane.fill_pending);
    CheckHypre(HYPRE_StructVectorSetBoxValues(lane.x, lo, hi, values.data()),
               "StructVectorSetBoxValues(x)");

    // hypre's error flag is one global: with several lanes it mixes their outcomes, so the
    // returned flag is ignored and convergence judged from this PCG's own state, with
    // hypre's own criterion (stopped at max_iterations with the residual above tolerance).
    HYPRE_StructPCGSolve(lane.pcg, lane.a, lane.b, lane.x);
    HYPRE_Int iterations = 0;
    double pcg_residual = 0;
    CheckHypre(HYPRE_StructPCGGetNumIterations(lane.pcg, &iterations), "PCGGetNumIterations");
    CheckHypre(HYPRE_StructPCGGetFinalRelativeResidualNorm(lane.pcg, &pcg_residual),
               "PCGGetFinalRelativeResidualNorm");

    // The true residual r = b - A x, r preset to b (PCG's own estimate is a recurrence).
    CheckHypre(HYPRE_StructMatrixMatvec(-1.0, lane.a, lane.x, 1.0, lane.r), "StructMatrixMatvec");
    CheckHypre(HYPRE_StructVectorGetBoxValues(lane.r, lo, hi, values.data()),
               "StructVectorGetBoxValues(r)");
    double r_norm2 = 0;
    for (long c = 0; c < n; ++c) r_norm2 += values[c] * values[c];
    result.iterations = iterations;
    result.relative_residual = std::sqrt(r_norm2 / b_norm2);

    CheckHypre(HYPRE_StructVectorGetBoxValues(lane.x, lo, hi, values.data()),
               "StructVectorGetBoxValues(x)");
    bool finite = std::isfinite(result.relative_residual) && std::isfinite(pcg_residual);
    for (long c = 0; c < n && finite; ++c) finite = std::isfinite(values[c]);
    // Converged: hypre's own test passed (recurrence residual below tolerance) and the true
    // residual agrees within kTrueResidualSlack, which catches a PCG breakdown (hypre stops
    // early with x unchanged, e.g. a degenerate non-Galerkin hierarchy).
    const double true_limit =
        std::max(kTrueResidualSlack * tolerance_, kTrueResidualFloor);
    const bool converged = finite && pcg_residual < tolerance_ &&
                           result.relative_residual <= true_limit;
    if (!converged) {
      std::ostringstream m;
      m << "PFMG-PCG did not converge on right-hand side " << col << " of " << b.cols() << ": "
        << iterations << " iterations, relative residual " << result.relative_residual
        << " > tolerance " << tolerance_
        << "; raise pfmg.max_iterations, loosen pfmg.relative_tolerance, or use the direct "
           "solver (--solver cholmod)";
      result.error = m.str();
      return result;
    }
    for (long c = 0; c < n; ++c) (*x)(c, col) = active_[c] ? values[c] : 0.0;
    result.ok = true;
  } catch (...) {
    result.exception = std::current_exception();
  }
  return result;
}

void PfmgSolver::Solve(const Eigen::MatrixXd& b, Eigen::MatrixXd* x) {
  SHOAL_CHECK(hypre_ != nullptr) << "PfmgSolver::Solve before Setup";
  SHOAL_CHECK(x != nullptr);
  const auto start = Clock::now();
  const long n = long{nx_} * ny_ * nz_;
  if (b.rows() != n) {
    std::ostringstream m;
    m << "PfmgSolver::Solve: right-hand side has " << b.rows() << " rows; the grid has " << n
      << " cells";
    throw InputError(m.str());
  }
  if (x->rows() != n || x->cols() != b.cols()) x->setZero(n, b.cols());

  // Column c goes to lane c % lanes; every lane solves its columns in order. Each column's
  // operations do not depend on the lane (identical matrices and hierarchies) or on the
  // other columns, so the result is bitwise the same for any number of lanes.
  const int lanes = static_cast<int>(std::min<Eigen::Index>(num_lanes(), b.cols()));
  std::vector<ColumnResult> results(static_cast<size_t>(b.cols()));
  RunLanes(std::max(lanes, 1), [&](int l) {
    for (Eigen::Index col = l; col < b.cols(); col += lanes) {
      results[col] = SolveColumn(*hypre_->lanes[l], b, x, col);
    }
  });
  HYPRE_ClearAllErrors();  // convergence failures leave hypre's global flag set

  // Statistics and errors in column order, as if solved one after another.
  for (const ColumnResult& r : results) {
    if (r.exception) std::rethrow_exception(r.exception);
    if (!r.ok) {
      if (r.iterations > 0) {
        last_iterations_ = r.iterations;
        stats_.iterations += r.iterations;
        stats_.final_relative_residual = r.relative_residual;
      }
      throw NumericalError(r.error);
    }
    last_iterations_ = r.iterations;
    stats_.iterations += r.iterations;
    stats_.final_relative_residual = r.relative_residual;
    stats_.solves += 1;
  }
  newly_active_.clear();
  stats_.solve_seconds += SecondsSince(start);
}

}  // namespace shoal::field
