#include "field/cholmod_solver.h"

#include <cholmod.h>
#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "common/error.h"

namespace shoal::field {

std::string ToString(CholmodOrdering ordering) {
  switch (ordering) {
    case CholmodOrdering::kAuto:
      return "auto";
    case CholmodOrdering::kAmd:
      return "amd";
    case CholmodOrdering::kMetis:
      return "metis";
  }
  return "?";
}

void CholmodOptions::Validate() const {
  if (max_updown_rank < 0) {
    throw InputError(fmt::format("cholmod.max_updown_rank = {}; must be >= 0", max_updown_rank));
  }
  if (max_consecutive_updowns < 1) {
    throw InputError(
        fmt::format("cholmod.max_consecutive_updowns = {}; must be >= 1", max_consecutive_updowns));
  }
  if (!(updown_residual_limit > 0 && updown_residual_limit < 1)) {
    throw InputError(fmt::format("cholmod.updown_residual_limit = {}; must be in (0, 1)",
                                 updown_residual_limit));
  }
  if (!(memory_limit_bytes >= 0) || !std::isfinite(memory_limit_bytes)) {
    throw InputError(
        fmt::format("cholmod.memory_limit_bytes = {}; must be >= 0 (0 = half of"
                    " physical memory)",
                    memory_limit_bytes));
  }
}

namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

double PhysicalMemoryBytes() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * page : 8e9;
}

// A fresh factorisation's residual above this means the system is too ill-conditioned
// to trust (a well-posed FV system solves to ~1e-13 even at contrast 1e4).
constexpr double kFreshResidualLimit = 1e-6;
// Relative pivot (a pivot over its own row's diagonal entry) below which the matrix is
// singular to working precision. Each pivot is measured against its own diagonal, not the
// largest pivot, so a legitimately weak cell (small conductances on every face, e.g. a cell
// almost covered by an insulator) is not mistaken for a singularity: an isolated weak cell
// has a relative pivot near 1. A grounded FV Laplacian of N cells at contrast C has relative
// pivots >= about 1 / (N C) (>= 1e-11 for the largest grids CHOLMOD can hold); the last
// pivot of a floating component is rounding noise, ~1e-16 of its diagonal.
constexpr double kSingularPivotRatio = 1e-14;

// Maps CHOLMOD's status after `what` to a NumericalError (OK returns).
void CheckStatus(const cholmod_common& cm, const char* what) {
  switch (cm.status) {
    case CHOLMOD_OK:
      return;
    case CHOLMOD_NOT_POSDEF:
      throw NumericalError(fmt::format(
          "CHOLMOD {}: the field matrix is not positive definite (singular: a water region"
          " without a ground tie, or a negative conductance); check the obstacles and the"
          " ground point",
          what));
    case CHOLMOD_DSMALL:
      throw NumericalError(fmt::format(
          "CHOLMOD {}: a pivot of the field matrix is (near) zero, so it is singular; check for"
          " water cells cut off by insulators or a zero ground conductance",
          what));
    case CHOLMOD_OUT_OF_MEMORY:
      throw NumericalError(fmt::format(
          "CHOLMOD {}: out of memory; use a coarser grid or the iterative (PFMG) solver", what));
    case CHOLMOD_TOO_LARGE:
      throw NumericalError(
          fmt::format("CHOLMOD {}: problem too large (integer overflow); use a coarser grid or the"
                      " iterative (PFMG) solver",
                      what));
    case CHOLMOD_INVALID:
      throw NumericalError(fmt::format("CHOLMOD {}: invalid input (a bug in shoal)", what));
    case CHOLMOD_NOT_INSTALLED:
      throw NumericalError(fmt::format(
          "CHOLMOD {}: a required CHOLMOD module (METIS/Modify/Supernodal) is not installed;"
          " choose the AMD ordering",
          what));
    case CHOLMOD_GPU_PROBLEM:
      throw NumericalError(fmt::format("CHOLMOD {}: GPU failure", what));
    default:
      throw NumericalError(fmt::format("CHOLMOD {}: unknown status {}", what, cm.status));
  }
}

// Runs CHOLMOD's BLAS (OpenBLAS built on OpenMP follows omp_get_max_threads) on one
// thread while alive, so factors and solves are bitwise identical for any thread count.
class ScopedSingleThreadBlas {
 public:
  explicit ScopedSingleThreadBlas(bool active) : previous_(active ? omp_get_max_threads() : 0) {
    if (previous_ > 0) omp_set_num_threads(1);
  }
  ~ScopedSingleThreadBlas() {
    if (previous_ > 0) omp_set_num_threads(previous_);
  }
  ScopedSingleThreadBlas(const ScopedSingleThreadBlas&) = delete;
  ScopedSingleThreadBlas& operator=(const ScopedSingleThreadBlas&) = delete;

 private:
  int previous_;
};

}  // namespace

struct CholmodSolver::Impl {
  CholmodOptions options;
  SolverStats stats;
  cholmod_common cm;
  cholmod_sparse* A = nullptr;  // upper triangle, full-grid pattern
  cholmod_factor* L = nullptr;
  int nx = 0, ny = 0, nz = 0;
  bool two_d = false;
  bool simplicial = false;
  bool factor_from_updown = false;
  int consecutive_updowns = 0;
  int updown_count = 0;
  double factor_nnz = 0;
  // Effective face conductances and diagonal extras of the factorised matrix.
  std::vector<double> gx, gy, gz, extra;
  std::vector<double> diagonal;  // of A, per cell (original order), set by FillValues
  std::vector<long> inverse_perm;
  std::vector<uint8_t> active;  // of the factorised system

  Impl() {
    cholmod_l_start(&cm);
    cm.print = 0;
    cm.error_handler = nullptr;
  }
  ~Impl() {
    Free();
    cholmod_l_finish(&cm);
  }

  void Free() {
    if (L) cholmod_l_free_factor(&L, &cm);
    if (A) cholmod_l_free_sparse(&A, &cm);
  }

  int n() const { return nx * ny * nz; }

  // Effective conductances: faces with an inactive cell carry nothing.
  void Extract(const FaceSystem& s,
               std::vector<double>* ex,
               std::vector<double>* ey,
               std::vector<double>* ez,
               std::vector<double>* ed) const {
    ex->assign(s.gx.size(), 0.0);
    ey->assign(s.gy.size(), 0.0);
    ez->assign(s.gz.size(), 0.0);
    ed->assign(n(), 0.0);
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const int c = s.CellIndex(i, j, k);
          if (!s.active[c]) {
            (*ed)[c] = 1.0;
            continue;
          }
          if (i > 0 && s.active[c - 1]) (*ex)[s.XFace(i, j, k)] = s.gx[s.XFace(i, j, k)];
          if (j > 0 && s.active[c - nx]) (*ey)[s.YFace(i, j, k)] = s.gy[s.YFace(i, j, k)];
          if (k > 0 && s.active[c - nx * ny]) (*ez)[s.ZFace(i, j, k)] = s.gz[s.ZFace(i, j, k)];
        }
    if (s.active[s.ground_cell]) (*ed)[s.ground_cell] += s.ground_conductance;
  }

  void CheckSystem(const FaceSystem& s) const {
    const size_t nc = static_cast<size_t>(s.nx) * s.ny * s.nz;
    const bool ok = s.nx > 0 && s.ny > 0 && s.nz > 0 &&
                    s.gx.size() == static_cast<size_t>(s.nx + 1) * s.ny * s.nz &&
                    s.gy.size() == static_cast<size_t>(s.nx) * (s.ny + 1) * s.nz &&
                    (s.nz == 1 ? (s.gz.empty() || s.gz.size() == 2 * nc)
                               : s.gz.size() == static_cast<size_t>(s.nx) * s.ny * (s.nz + 1)) &&
                    s.active.size() == nc && s.ground_cell >= 0 &&
                    static_cast<size_t>(s.ground_cell) < nc;
    if (!ok) {
      throw InputError(
          fmt::format("CholmodSolver: FaceSystem arrays do not match its grid {} x {}"
                      " x {}",
                      s.nx, s.ny, s.nz));
    }
    for (const auto* v : {&s.gx, &s.gy, &s.gz}) {
      for (double g : *v) {
        if (!(g >= 0) || !std::isfinite(g)) {
          throw NumericalError(
              fmt::format("CholmodSolver: face conductance {} S is negative or"
                          " not finite",
                          g));
        }
      }
    }
  }

  // Fills A's values from the stored conductances (pattern fixed per grid).
  void FillValues() {
    auto* x = static_cast<double*>(A->x);
    diagonal.resize(n());
    long pos = 0;
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const int c = i + nx * (j + ny * k);
          const double wx0 = gx[i + (nx + 1) * (j + ny * k)];
          const double wx1 = gx[i + 1 + (nx + 1) * (j + ny * k)];
          const double wy0 = gy[i + nx * (j + (ny + 1) * k)];
          const double wy1 = gy[i + nx * (j + 1 + (ny + 1) * k)];
          double diag = wx0 + wx1 + wy0 + wy1 + extra[c];
          double wz0 = 0;
          if (nz > 1) {
            wz0 = gz[c];
            diag += wz0 + gz[c + nx * ny];
          }
          if (k > 0) x[pos++] = -wz0;
          if (j > 0) x[pos++] = -wy0;
          if (i > 0) x[pos++] = -wx0;
          diagonal[c] = diag;
          x[pos++] = diag;
        }
  }

  void BuildPattern() {
    const long nn = n();
    long nnz = nn;
    nnz += static_cast<long>(nx - 1) * ny * nz + static_cast<long>(nx) * (ny - 1) * nz +
           static_cast<long>(nx) * ny * (nz - 1);
    A = cholmod_l_allocate_sparse(nn, nn, nnz, /*sorted=*/1, /*packed=*/1, /*stype=*/1,
                                  CHOLMOD_REAL, &cm);
    CheckStatus(cm, "allocating the matrix");
    auto* p = static_cast<SuiteSparse_long*>(A->p);
    auto* ri = static_cast<SuiteSparse_long*>(A->i);
    long pos = 0;
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const long c = i + static_cast<long>(nx) * (j + static_cast<long>(ny) * k);
          p[c] = pos;
          if (k > 0) ri[pos++] = c - static_cast<long>(nx) * ny;
          if (j > 0) ri[pos++] = c - nx;
          if (i > 0) ri[pos++] = c - 1;
          ri[pos++] = c;
        }
    p[nn] = pos;
    SHOAL_CHECK(pos == nnz) << pos << " vs " << nnz;
  }

  double MemoryLimit() const {
    return options.memory_limit_bytes > 0 ? options.memory_limit_bytes
                                          : 0.5 * PhysicalMemoryBytes();
  }

  void Analyse() {
    const bool metis = options.ordering == CholmodOrdering::kMetis ||
                       (options.ordering == CholmodOrdering::kAuto && !two_d);
    cm.nmethods = 1;
    cm.method[0].ordering = metis ? CHOLMOD_METIS : CHOLMOD_AMD;
    cm.postorder = 1;
    simplicial = two_d && options.update_policy == CholmodUpdatePolicy::kAuto;
    cm.supernodal = simplicial ? CHOLMOD_SIMPLICIAL : CHOLMOD_SUPERNODAL;
    cm.final_ll = simplicial ? 0 : 1;
    L = cholmod_l_analyze(A, &cm);
    CheckStatus(cm, "symbolic analysis");
    if (!L) throw NumericalError("CHOLMOD symbolic analysis failed");
    factor_nnz = cm.lnz;
    // Factor memory: values and row indices (simplicial) or the supernodal arrays.
    const double bytes =
        L->is_super ? 8.0 * static_cast<double>(L->xsize) + 8.0 * static_cast<double>(L->ssize)
                    : 16.0 * cm.lnz + 48.0 * n();
    stats.memory_bytes = bytes;
    if (bytes > MemoryLimit()) {
      const double limit = MemoryLimit();
      Free();
      throw NumericalError(fmt::format(
          "CHOLMOD: the factor of the {} x {} x {} grid would need about {:.3g} GB ({:.3g}e6"
          " nonzeros), more than the limit of {:.3g} GB; use a coarser grid or the iterative"
          " (PFMG) solver",
          nx, ny, nz, bytes / 1e9, cm.lnz / 1e6, limit / 1e9));
    }
    const auto* perm = static_cast<const SuiteSparse_long*>(L->Perm);
    inverse_perm.assign(n(), 0);
    for (long q = 0; q < n(); ++q) inverse_perm[perm[q]] = q;
  }

  // Smallest relative pivot: min over pivots q of pivot_q / A(perm[q], perm[q]) (the pivot
  // is D of LDL' or the squared diagonal of LL'). In (0, 1] for a positive definite A.
  double PivotRatio() const {
    double lo = std::numeric_limits<double>::infinity();
    const auto* x = static_cast<const double*>(L->x);
    const auto* perm = static_cast<const SuiteSparse_long*>(L->Perm);
    long q = 0;
    auto visit = [&](double d) {
      const double a = diagonal[perm[q++]];
      lo = std::min(lo, a > 0 ? d / a : 0.0);
    };
    if (L->is_super) {
      const auto* super = static_cast<const SuiteSparse_long*>(L->super);
      const auto* pi = static_cast<const SuiteSparse_long*>(L->pi);
      const auto* px = static_cast<const SuiteSparse_long*>(L->px);
      for (size_t sn = 0; sn < L->nsuper; ++sn) {
        const long ncols = super[sn + 1] - super[sn];
        const long nrows = pi[sn + 1] - pi[sn];
        for (long jj = 0; jj < ncols; ++jj) {
          const double d = x[px[sn] + jj * nrows + jj];
          visit(d * d);
        }
      }
    } else {
      const auto* p = static_cast<const SuiteSparse_long*>(L->p);
      for (size_t j = 0; j < L->n; ++j) {
        const double d = x[p[j]];
        visit(L->is_ll ? d * d : d);
      }
    }
    return q > 0 ? lo : 0.0;
  }

  void Factorise() {
    cholmod_l_factorize(A, L, &cm);
    if (cm.status == CHOLMOD_OK && L->minor < L->n) cm.status = CHOLMOD_NOT_POSDEF;
    CheckStatus(cm, "numeric factorisation");
    // A floating component has an exactly singular block whose last pivot is rounding
    // noise (it may come out positive): catch it by the pivot ratio.
    if (!(PivotRatio() > kSingularPivotRatio)) {
      cm.status = CHOLMOD_DSMALL;
      CheckStatus(cm, "numeric factorisation");
    }
    factor_from_updown = false;
    consecutive_updowns = 0;
  }

  // Rank-1 terms of A_new - A_old: (column entries (row, value), sign).
  struct Term {
    long a, b;     // rows (b = -1 for a diagonal term)
    double delta;  // conductance change
  };

  void ApplyUpdown(const std::vector<Term>& terms) {
    for (int sign : {1, -1}) {
      std::vector<const Term*> chosen;
      for (const Term& t : terms) {
        if ((t.delta > 0) == (sign > 0)) chosen.push_back(&t);
      }
      if (chosen.empty()) continue;
      const long k = static_cast<long>(chosen.size());
      cholmod_sparse* C = cholmod_l_allocate_sparse(n(), k, 2 * k, 1, 1, 0, CHOLMOD_REAL, &cm);
      CheckStatus(cm, "allocating the update");
      auto* p = static_cast<SuiteSparse_long*>(C->p);
      auto* ri = static_cast<SuiteSparse_long*>(C->i);
      auto* x = static_cast<double*>(C->x);
      long pos = 0;
      for (long col = 0; col < k; ++col) {
        const Term& t = *chosen[col];
        const double w = std::sqrt(std::abs(t.delta));
        p[col] = pos;
        long ra = inverse_perm[t.a];
        if (t.b < 0) {
          ri[pos] = ra;
          x[pos++] = w;
        } else {
          long rb = inverse_perm[t.b];
          double va = w, vb = -w;
          if (rb < ra) {
            std::swap(ra, rb);
            std::swap(va, vb);
          }
          ri[pos] = ra;
          x[pos++] = va;
          ri[pos] = rb;
          x[pos++] = vb;
        }
      }
      p[k] = pos;
      C->nzmax = std::max<size_t>(1, pos);
      cholmod_l_updown(sign > 0 ? 1 : 0, C, L, &cm);
      const int status = cm.status;
      cholmod_l_free_sparse(&C, &cm);
      cm.status = status;
      CheckStatus(cm, sign > 0 ? "rank update" : "rank downdate");
    }
    factor_from_updown = true;
    ++consecutive_updowns;
    ++updown_count;
    ++stats.low_rank_updates;
  }

  // r = b - A x for one column, ||r|| / ||b||.
  double RelativeResidual(const double* b, const double* x) const {
    const auto* p = static_cast<const SuiteSparse_long*>(A->p);
    const auto* ri = static_cast<const SuiteSparse_long*>(A->i);
    const auto* ax = static_cast<const double*>(A->x);
    std::vector<double> ax_full(n(), 0.0);
    for (long c = 0; c < n(); ++c) {
      for (long q = p[c]; q < p[c + 1]; ++q) {
        const long r = ri[q];
        ax_full[r] += ax[q] * x[c];
        if (r != c) ax_full[c] += ax[q] * x[r];
      }
    }
    double rr = 0, bb = 0;
    for (long c = 0; c < n(); ++c) {
      rr += (b[c] - ax_full[c]) * (b[c] - ax_full[c]);
      bb += b[c] * b[c];
    }
    return bb > 0 ? std::sqrt(rr / bb) : std::sqrt(rr);
  }
};

CholmodSolver::CholmodSolver(const CholmodOptions& options) : impl_(std::make_unique<Impl>()) {
  options.Validate();
  impl_->options = options;
  impl_->stats.name = "cholmod";
}

CholmodSolver::~CholmodSolver() = default;

void CholmodSolver::Setup(const FaceSystem& system) {
  Impl& m = *impl_;
  const ScopedSingleThreadBlas blas(m.options.deterministic);
  const auto start = Clock::now();
  m.CheckSystem(system);
  m.Free();
  m.nx = system.nx;
  m.ny = system.ny;
  m.nz = system.nz;
  m.two_d = system.nz == 1;
  m.Extract(system, &m.gx, &m.gy, &m.gz, &m.extra);
  m.active = system.active;
  m.BuildPattern();
  m.FillValues();
  m.Analyse();
  m.Factorise();
  ++m.stats.setups;
  m.stats.setup_seconds += Seconds(start);
}

void CholmodSolver::Update(const FaceSystem& system, const std::vector<int>& /*changed_cells*/) {
  Impl& m = *impl_;
  if (!m.L || system.nx != m.nx || system.ny != m.ny || system.nz != m.nz) {
    Setup(system);
    return;
  }
  const ScopedSingleThreadBlas blas(m.options.deterministic);
  const auto start = Clock::now();
  m.CheckSystem(system);
  std::vector<double> gx, gy, gz, extra;
  m.Extract(system, &gx, &gy, &gz, &extra);
  // The rank-1 terms of the change (only needed to decide and for an up/downdate).
  std::vector<Impl::Term> terms;
  const int nx = m.nx, ny = m.ny, nz = m.nz;
  const long limit = m.options.max_updown_rank;
  bool within = m.simplicial && m.consecutive_updowns < m.options.max_consecutive_updowns;
  auto add = [&](long a, long b, double before, double after) {
    if (before == after || !within) return;
    terms.push_back({a, b, after - before});
    if (static_cast<long>(terms.size()) > limit) within = false;
  };
  for (int k = 0; k < nz && within; ++k)
    for (int j = 0; j < ny && within; ++j)
      for (int i = 0; i < nx && within; ++i) {
        const long c = i + static_cast<long>(nx) * (j + static_cast<long>(ny) * k);
        if (i > 0) add(c, c - 1, m.gx[system.XFace(i, j, k)], gx[system.XFace(i, j, k)]);
        if (j > 0) add(c, c - nx, m.gy[system.YFace(i, j, k)], gy[system.YFace(i, j, k)]);
        if (k > 0) {
          add(c, c - static_cast<long>(nx) * ny, m.gz[system.ZFace(i, j, k)],
              gz[system.ZFace(i, j, k)]);
        }
        add(c, -1, m.extra[c], extra[c]);
      }
  m.gx.swap(gx);
  m.gy.swap(gy);
  m.gz.swap(gz);
  m.extra.swap(extra);
  m.active = system.active;
  m.FillValues();
  if (within && !terms.empty()) {
    m.ApplyUpdown(terms);
  } else if (!terms.empty() || !within) {
    m.Factorise();
  }
  ++m.stats.updates;
  m.stats.update_seconds += Seconds(start);
}

void CholmodSolver::Solve(const Eigen::MatrixXd& b, Eigen::MatrixXd* x) {
  Impl& m = *impl_;
  SHOAL_CHECK(m.L != nullptr) << "CholmodSolver::Solve before Setup";
  SHOAL_CHECK(b.rows() == m.n()) << b.rows() << " rows for " << m.n() << " cells";
  const ScopedSingleThreadBlas blas(m.options.deterministic);
  const auto start = Clock::now();
  Eigen::MatrixXd rhs = b;
  // Inactive cells (identity rows) get a zero right-hand side, hence 0 V.
  for (long c = 0; c < m.n(); ++c) {
    if (!m.active[c]) rhs.row(c).setZero();
  }
  for (int attempt = 0; attempt < 2; ++attempt) {
    cholmod_dense B;
    B.nrow = m.n();
    B.ncol = rhs.cols();
    B.nzmax = static_cast<size_t>(rhs.size());
    B.d = m.n();
    B.x = rhs.data();
    B.z = nullptr;
    B.xtype = CHOLMOD_REAL;
    B.dtype = CHOLMOD_DOUBLE;
    cholmod_dense* X = cholmod_l_solve(CHOLMOD_A, m.L, &B, &m.cm);
    CheckStatus(m.cm, "solve");
    if (!X) throw NumericalError("CHOLMOD solve failed");
    x->resize(m.n(), rhs.cols());
    std::copy_n(static_cast<const double*>(X->x), x->size(), x->data());
    cholmod_l_free_dense(&X, &m.cm);
    double worst = 0;
    for (long col = 0; col < rhs.cols(); ++col) {
      worst = std::max(worst, m.RelativeResidual(rhs.col(col).data(), x->col(col).data()));
    }
    if (!x->allFinite()) worst = std::numeric_limits<double>::infinity();
    m.stats.final_relative_residual = worst;
    if (worst <= m.options.updown_residual_limit) break;
    if (m.factor_from_updown && attempt == 0) {
      m.Factorise();  // drifted: rebuild and solve again
      continue;
    }
    if (!(worst <= kFreshResidualLimit)) {
      throw NumericalError(fmt::format(
          "CHOLMOD solve: relative residual {:.3g} (limit {:.1g}); the field matrix is too"
          " ill-conditioned; lower raster.max_conductivity_contrast",
          worst, kFreshResidualLimit));
    }
    break;
  }
  m.stats.solves += static_cast<int>(rhs.cols());
  m.stats.solve_seconds += Seconds(start);
}

const SolverStats& CholmodSolver::stats() const { return impl_->stats; }
int CholmodSolver::updown_count() const { return impl_->updown_count; }
double CholmodSolver::factor_nonzeros() const { return impl_->factor_nnz; }

LinearSolverFactory MakeCholmodFactory(const CholmodOptions& options) {
  options.Validate();
  return [options](const FaceSystem&) -> std::unique_ptr<LinearSolver> {
    return std::make_unique<CholmodSolver>(options);
  };
}

}  // namespace shoal::field
