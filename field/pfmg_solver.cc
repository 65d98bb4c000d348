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
#include <sstream>

#include "common/error.h"

namespace shoal::field {
namespace {

static_assert(sizeof(HYPRE_Int) == sizeof(int), "hypre must be built with 32-bit integers");
static_assert(sizeof(HYPRE_Real) == sizeof(double), "hypre must be built with double reals");

using Clock = std::chrono::steady_clock;
double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// hypre returns an error flag from every call; a non-zero flag outside the Krylov solve is a
/// bug in how we drive it (bad sizes, call order), not a property of the input.
void CheckHypre(HYPRE_Int flag, const char* call) {
  SHOAL_CHECK(flag == 0) << call << " returned hypre error flag " << flag;
}

/// Initialises MPI (single rank) and hypre once per process. MPI is finalised at exit only
/// if we started it.
void EnsureRuntime() {
  static const bool initialised = [] {
    int mpi_up = 0;
    MPI_Initialized(&mpi_up);
    if (!mpi_up) {
      int provided = 0;
      SHOAL_CHECK(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) ==
                  MPI_SUCCESS)
          << "MPI_Init_thread failed";
      std::atexit([] {
        int finalized = 0;
        MPI_Finalized(&finalized);
        if (!finalized) MPI_Finalize();
      });
    }
    CheckHypre(HYPRE_Init(), "HYPRE_Init");
    return true;
  }();
  (void)initialised;
}

// Stencil entry order: centre, then -x, +x, -y, +y, -z, +z (the last two only in 3D).
constexpr int kOffsets[7][3] = {{0, 0, 0},  {-1, 0, 0}, {1, 0, 0}, {0, -1, 0},
                                {0, 1, 0},  {0, 0, -1}, {0, 0, 1}};

/// Throws InputError if the system's arrays do not match its grid or the ground is unusable.
void CheckSystem(const FaceSystem& s) {
  if (s.nx < 1 || s.ny < 1 || s.nz < 1) {
    std::ostringstream m;
    m << "field grid " << s.nx << "x" << s.ny << "x" << s.nz << ": every axis needs >= 1 cell";
    throw InputError(m.str());
  }
  const long n = long{s.nx} * s.ny * s.nz;
  const bool three_d = s.nz > 1;
  if (static_cast<long>(s.active.size()) != n ||
      static_cast<long>(s.gx.size()) != long{s.nx + 1} * s.ny * s.nz ||
      static_cast<long>(s.gy.size()) != long{s.nx} * (s.ny + 1) * s.nz ||
      static_cast<long>(s.gz.size()) != (three_d ? long{s.nx} * s.ny * (s.nz + 1) : 0L)) {
    throw InputError("FaceSystem: array sizes do not match the grid dimensions");
  }
  if (s.ground_cell < 0 || s.ground_cell >= n || !s.active[s.ground_cell] ||
      !(s.ground_conductance > 0)) {
    std::ostringstream m;
    m << "FaceSystem: ground cell " << s.ground_cell << " with g0 = " << s.ground_conductance
      << " S; must be an active cell with g0 > 0";
    throw InputError(m.str());
  }
}

}  // namespace

void PfmgOptions::Validate() const {
  if (!(relative_tolerance > 0 && relative_tolerance < 1)) {
    std::ostringstream m;
    m << "pfmg.relative_tolerance = " << relative_tolerance << "; must be in (0, 1)";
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
}

struct PfmgSolver::Hypre {
  int ndim = 3;
  HYPRE_StructGrid grid = nullptr;
  HYPRE_StructStencil stencil = nullptr;
  HYPRE_StructMatrix a = nullptr;
  HYPRE_StructVector b = nullptr, x = nullptr, r = nullptr;
  HYPRE_StructSolver pcg = nullptr, pfmg = nullptr;
  int lower[3] = {0, 0, 0}, upper[3] = {0, 0, 0};  // the whole grid's box

  void DestroySolvers() {
    if (pcg) HYPRE_StructPCGDestroy(pcg);
    if (pfmg) HYPRE_StructPFMGDestroy(pfmg);
    pcg = pfmg = nullptr;
  }
  ~Hypre() {
    DestroySolvers();
    if (r) HYPRE_StructVectorDestroy(r);
    if (x) HYPRE_StructVectorDestroy(x);
    if (b) HYPRE_StructVectorDestroy(b);
    if (a) HYPRE_StructMatrixDestroy(a);
    if (stencil) HYPRE_StructStencilDestroy(stencil);
    if (grid) HYPRE_StructGridDestroy(grid);
  }
};

PfmgSolver::PfmgSolver(const PfmgOptions& options) : options_(options) {
  options_.Validate();
  stats_.name = "pfmg-pcg";
}

PfmgSolver::~PfmgSolver() = default;

double PfmgSolver::EstimateMemoryBytes(long num_cells, bool three_d) {
  // Fine matrix: 7 (5) doubles per cell. PFMG semi-coarsens one axis per level, so the coarse
  // levels together hold about as many cells as the fine grid; their Galerkin operators have
  // up to 19 (9) entries, interpolation and restriction 2 each, and each level keeps ~4
  // vectors. PCG adds 4 vectors and PfmgSolver 3 hypre vectors plus 2 staging arrays.
  const double stencil = three_d ? 7 : 5;
  const double coarse_stencil = three_d ? 19 : 9;
  const double doubles_per_cell = stencil + coarse_stencil + 4 + 2 * 4 + 4 + 3 + 2;
  return 8.0 * doubles_per_cell * static_cast<double>(num_cells) +
         8.0 * stencil * static_cast<double>(num_cells);  // box staging buffer
}

void PfmgSolver::Setup(const FaceSystem& system) {
  const auto start = Clock::now();
  EnsureRuntime();
  CheckSystem(system);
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

  // Grid: one box covering every cell, on this rank alone.
  CheckHypre(HYPRE_StructGridCreate(MPI_COMM_SELF, h.ndim, &h.grid), "StructGridCreate");
  CheckHypre(HYPRE_StructGridSetExtents(h.grid, h.lower, h.upper), "StructGridSetExtents");
  CheckHypre(HYPRE_StructGridAssemble(h.grid), "StructGridAssemble");

  const int entries = 2 * h.ndim + 1;
  CheckHypre(HYPRE_StructStencilCreate(h.ndim, entries, &h.stencil), "StructStencilCreate");
  for (int e = 0; e < entries; ++e) {
    int offset[3] = {kOffsets[e][0], kOffsets[e][1], kOffsets[e][2]};
    CheckHypre(HYPRE_StructStencilSetElement(h.stencil, e, offset), "StructStencilSetElement");
  }

  CheckHypre(HYPRE_StructMatrixCreate(MPI_COMM_SELF, h.grid, h.stencil, &h.a),
             "StructMatrixCreate");
  CheckHypre(HYPRE_StructMatrixInitialize(h.a), "StructMatrixInitialize");
  for (HYPRE_StructVector* v : {&h.b, &h.x, &h.r}) {
    CheckHypre(HYPRE_StructVectorCreate(MPI_COMM_SELF, h.grid, v), "StructVectorCreate");
    CheckHypre(HYPRE_StructVectorInitialize(*v), "StructVectorInitialize");
    CheckHypre(HYPRE_StructVectorAssemble(*v), "StructVectorAssemble");
  }

  box_values_.assign(static_cast<size_t>(n) * entries, 0.0);
  vector_values_.assign(static_cast<size_t>(n), 0.0);
  active_ = system.active;
  newly_active_.clear();
  ground_cell_ = system.ground_cell;
  WriteRows(system, h.lower, h.upper);
  CheckHypre(HYPRE_StructMatrixAssemble(h.a), "StructMatrixAssemble");
  BuildPreconditioner();

  stats_.setups += 1;
  stats_.memory_bytes = EstimateMemoryBytes(n, three_d);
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
  CheckHypre(HYPRE_StructMatrixSetBoxValues(h.a, lo, hi, entries, stencil_indices,
                                            box_values_.data()),
             "StructMatrixSetBoxValues");
}

void PfmgSolver::BuildPreconditioner() {
  Hypre& h = *hypre_;
  // hypre's PFMG keeps its hierarchy until destroyed; a new matrix needs a new one.
  h.DestroySolvers();
  CheckHypre(HYPRE_StructPFMGCreate(MPI_COMM_SELF, &h.pfmg), "StructPFMGCreate");
  CheckHypre(HYPRE_StructPFMGSetMaxIter(h.pfmg, 1), "StructPFMGSetMaxIter");
  CheckHypre(HYPRE_StructPFMGSetTol(h.pfmg, 0.0), "StructPFMGSetTol");
  CheckHypre(HYPRE_StructPFMGSetZeroGuess(h.pfmg), "StructPFMGSetZeroGuess");
  CheckHypre(HYPRE_StructPFMGSetNumPreRelax(h.pfmg, options_.relax_sweeps), "PFMGSetNumPreRelax");
  CheckHypre(HYPRE_StructPFMGSetNumPostRelax(h.pfmg, options_.relax_sweeps),
             "PFMGSetNumPostRelax");

  CheckHypre(HYPRE_StructPCGCreate(MPI_COMM_SELF, &h.pcg), "StructPCGCreate");
  CheckHypre(HYPRE_StructPCGSetTol(h.pcg, options_.relative_tolerance), "StructPCGSetTol");
  CheckHypre(HYPRE_StructPCGSetMaxIter(h.pcg, options_.max_iterations), "StructPCGSetMaxIter");
  CheckHypre(HYPRE_StructPCGSetTwoNorm(h.pcg, 1), "StructPCGSetTwoNorm");  // ||r|| / ||b||
  CheckHypre(HYPRE_StructPCGSetRelChange(h.pcg, 0), "StructPCGSetRelChange");
  CheckHypre(HYPRE_StructPCGSetPrecond(h.pcg, HYPRE_StructPFMGSolve, HYPRE_StructPFMGSetup,
                                       h.pfmg),
             "StructPCGSetPrecond");
  CheckHypre(HYPRE_StructPCGSetup(h.pcg, h.a, h.b, h.x), "StructPCGSetup");
}

void PfmgSolver::Update(const FaceSystem& system, const std::vector<int>& changed_cells) {
  if (!hypre_ || system.nx != nx_ || system.ny != ny_ || system.nz != nz_) {
    Setup(system);
    return;
  }
  const auto start = Clock::now();
  CheckSystem(system);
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
  CheckHypre(HYPRE_StructMatrixAssemble(h.a), "StructMatrixAssemble");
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

void PfmgSolver::FillNewlyActiveGuess() {
  // Each newly active cell takes the mean guess of its face neighbours that already had a
  // value; a few sweeps reach cells deeper in a vacated region. Without this, a body moving
  // by one cell leaves a sheet of 0 V cells in the warm start and PCG gains nothing from it.
  if (newly_active_.empty()) return;
  fill_pending_.assign(active_.size(), 0);
  for (int c : newly_active_) fill_pending_[c] = 1;
  const int offsets[6] = {-1, 1, -nx_, nx_, -nx_ * ny_, nx_ * ny_};
  for (int sweep = 0; sweep < 4; ++sweep) {
    bool any_left = false;
    for (int c : newly_active_) {
      if (!fill_pending_[c]) continue;
      const int ijk[3] = {c % nx_, (c / nx_) % ny_, c / (nx_ * ny_)};
      const int size[3] = {nx_, ny_, nz_};
      double sum = 0;
      int count = 0;
      for (int e = 0; e < 6; ++e) {
        const int d = e / 2, step = e % 2 ? 1 : -1;
        if (ijk[d] + step < 0 || ijk[d] + step >= size[d]) continue;
        const int nb = c + offsets[e];
        if (!active_[nb] || fill_pending_[nb]) continue;
        sum += vector_values_[nb];
        ++count;
      }
      if (count > 0) {
        vector_values_[c] = sum / count;
        fill_pending_[c] = 0;
      } else {
        any_left = true;
      }
    }
    if (!any_left) break;
  }
}

void PfmgSolver::Solve(const Eigen::MatrixXd& b, Eigen::MatrixXd* x) {
  SHOAL_CHECK(hypre_ != nullptr) << "PfmgSolver::Solve before Setup";
  SHOAL_CHECK(x != nullptr);
  const auto start = Clock::now();
  Hypre& h = *hypre_;
  const long n = long{nx_} * ny_ * nz_;
  if (b.rows() != n) {
    std::ostringstream m;
    m << "PfmgSolver::Solve: right-hand side has " << b.rows() << " rows; the grid has " << n
      << " cells";
    throw InputError(m.str());
  }
  if (x->rows() != n || x->cols() != b.cols()) x->setZero(n, b.cols());

  for (Eigen::Index col = 0; col < b.cols(); ++col) {
    // Right-hand side and initial guess, with inactive cells pinned to 0.
    double b_norm2 = 0;
    for (long c = 0; c < n; ++c) {
      vector_values_[c] = active_[c] ? b(c, col) : 0.0;
      b_norm2 += vector_values_[c] * vector_values_[c];
    }
    if (!std::isfinite(b_norm2)) {
      throw NumericalError("PfmgSolver: right-hand side is not finite");
    }
    if (b_norm2 == 0) {  // A is SPD: the unique solution is 0
      x->col(col).setZero();
      last_iterations_ = 0;
      stats_.final_relative_residual = 0;
      stats_.solves += 1;
      continue;
    }
    CheckHypre(HYPRE_StructVectorSetBoxValues(h.b, h.lower, h.upper, vector_values_.data()),
               "StructVectorSetBoxValues(b)");
    CheckHypre(HYPRE_StructVectorSetBoxValues(h.r, h.lower, h.upper, vector_values_.data()),
               "StructVectorSetBoxValues(r)");
    for (long c = 0; c < n; ++c) {
      const double guess = (*x)(c, col);
      vector_values_[c] = active_[c] && std::isfinite(guess) ? guess : 0.0;
    }
    FillNewlyActiveGuess();
    CheckHypre(HYPRE_StructVectorSetBoxValues(h.x, h.lower, h.upper, vector_values_.data()),
               "StructVectorSetBoxValues(x)");

    // hypre's error flag is global and sticky: clear a convergence failure before going on.
    const HYPRE_Int flag = HYPRE_StructPCGSolve(h.pcg, h.a, h.b, h.x);
    if (flag != 0) HYPRE_ClearAllErrors();
    HYPRE_Int iterations = 0;
    CheckHypre(HYPRE_StructPCGGetNumIterations(h.pcg, &iterations), "PCGGetNumIterations");

    // The true residual r = b - A x, r preset to b (PCG's own estimate is a recurrence).
    CheckHypre(HYPRE_StructMatrixMatvec(-1.0, h.a, h.x, 1.0, h.r), "StructMatrixMatvec");
    CheckHypre(HYPRE_StructVectorGetBoxValues(h.r, h.lower, h.upper, vector_values_.data()),
               "StructVectorGetBoxValues(r)");
    double r_norm2 = 0;
    for (long c = 0; c < n; ++c) r_norm2 += vector_values_[c] * vector_values_[c];
    const double relative_residual = std::sqrt(r_norm2 / b_norm2);

    CheckHypre(HYPRE_StructVectorGetBoxValues(h.x, h.lower, h.upper, vector_values_.data()),
               "StructVectorGetBoxValues(x)");
    bool finite = std::isfinite(relative_residual);
    for (long c = 0; c < n && finite; ++c) finite = std::isfinite(vector_values_[c]);

    last_iterations_ = iterations;
    stats_.iterations += iterations;
    stats_.final_relative_residual = relative_residual;
    if (!finite || flag != 0) {
      std::ostringstream m;
      m << "PFMG-PCG did not converge on right-hand side " << col << " of " << b.cols()
        << ": " << iterations << " iterations, relative residual " << relative_residual
        << " > tolerance " << options_.relative_tolerance;
      if ((flag & ~HYPRE_ERROR_CONV) != 0) m << " (hypre error flag " << flag << ")";
      m << "; raise pfmg.max_iterations, loosen pfmg.relative_tolerance, or use the direct "
           "solver (--solver cholmod)";
      throw NumericalError(m.str());
    }
    for (long c = 0; c < n; ++c) (*x)(c, col) = active_[c] ? vector_values_[c] : 0.0;
    stats_.solves += 1;
  }
  newly_active_.clear();
  stats_.solve_seconds += SecondsSince(start);
}

}  // namespace shoal::field
