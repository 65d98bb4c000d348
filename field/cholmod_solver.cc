#include "field/cholmod_solver.h"

#include <cholmod.h>
#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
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
  if (bilinear_check_interval < 1) {
    throw InputError(fmt::format("cholmod.bilinear_check_interval = {}; must be >= 1",
                                 bilinear_check_interval));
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

// The kernel of the blocked sparse forward solve: y[rows[p]][:] -= l[p] * yv[:] for one
// column of L, 8 vectors wide (y holds 8 values per row). Cloned for AVX2 (picked at load
// time on CPUs that have it) without FMA, so both clones round identically.
__attribute__((target_clones("avx2", "default"))) void ScatterColumn8(
    double* __restrict y,
    const SuiteSparse_long* __restrict rows,
    const double* __restrict l,
    long count,
    const double* __restrict yv) {
  // GCC/Clang vector extension: 4 doubles (one AVX register, two SSE2 ones in the default
  // clone); loads and stores through memcpy (no alignment assumed).
  using Vec4 = double __attribute__((vector_size(32)));
  Vec4 a0, a1;
  std::memcpy(&a0, yv, sizeof a0);
  std::memcpy(&a1, yv + 4, sizeof a1);
  for (long p = 0; p < count; ++p) {
    double* yi = y + rows[p] * 8;
    const Vec4 lp = {l[p], l[p], l[p], l[p]};
    Vec4 y0, y1;
    std::memcpy(&y0, yi, sizeof y0);
    std::memcpy(&y1, yi + 4, sizeof y1);
    y0 -= lp * a0;
    y1 -= lp * a1;
    std::memcpy(yi, &y0, sizeof y0);
    std::memcpy(yi + 4, &y1, sizeof y1);
  }
}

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
  std::vector<double> next_gx, next_gy, next_gz, next_extra;  // Update's scratch, same sizes
  std::vector<double> diagonal;  // of A, per cell (original order), set by FillValues
  bool values_stale = false;      // A->x and diagonal lag the conductances (EnsureValues)
  std::vector<long> inverse_perm;
  std::vector<uint8_t> active;  // of the factorised system
  int updowns_since_check = 0;  // up/downdates since the factor's accuracy was last verified
  std::vector<long> col_to_super;  // supernodal factor: supernode of each column of L
  // Workspace of the sparse forward solves, one entry per column of L: values (all 0
  // between uses), visit stamps, and the supernodes of a reach.
  std::vector<double> work_y;
  std::vector<long> work_mark;
  long stamp = 0;
  std::vector<long> work_supernodes;
  std::vector<double> work_block;  // kBlock values per column of L, allocated on first use

  // A forward solve y = L^{-1} P w: its nonzero rows (ascending, in L's order) and values.
  struct Forward {
    std::vector<long> rows;
    std::vector<double> y;
  };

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

  void EnsureValues() {
    if (values_stale) FillValues();
  }

  // Fills A's values from the stored conductances (pattern fixed per grid).
  void FillValues() {
    values_stale = false;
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
    simplicial = two_d && options.update_policy == CholmodUpdatePolicy::kAuto;
    // kAuto: METIS in 3D and for the 2D up/downdate factor, whose cost (up/downdates, sparse
    // forward solves) follows the elimination-tree paths that nested dissection keeps short;
    // AMD for 2D factors that are only refactorised (bench/field_bench, docs/performance.md).
    const bool metis = options.ordering == CholmodOrdering::kMetis ||
                       (options.ordering == CholmodOrdering::kAuto && (!two_d || simplicial));
    cm.nmethods = 1;
    cm.method[0].ordering = metis ? CHOLMOD_METIS : CHOLMOD_AMD;
    cm.postorder = 1;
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
    col_to_super.clear();
    if (L->is_super) {
      const auto* super = static_cast<const SuiteSparse_long*>(L->super);
      col_to_super.resize(n());
      for (size_t sn = 0; sn < L->nsuper; ++sn) {
        for (long j = super[sn]; j < super[sn + 1]; ++j) col_to_super[j] = static_cast<long>(sn);
      }
    }
    work_y.assign(n(), 0.0);
    work_mark.assign(n(), -1);
    stamp = 0;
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
    EnsureValues();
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
    updowns_since_check = 0;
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
    ++updowns_since_check;
    ++updown_count;
    ++stats.low_rank_updates;
  }

  // Reach of the rows `start` (L's order): every column a forward solve with that
  // right-hand side pattern touches, ascending (a topological order: L's off-diagonal rows
  // exceed their column). It is the union of the elimination-tree paths from `start` to the
  // root; CHOLMOD keeps the rows of each column of L sorted (cholmod_core.h), so a column's
  // parent is its first off-diagonal row (of a supernode: of its last column). Cost: the
  // path lengths, not the entries of L.
  void Reach(const std::vector<long>& start, std::vector<long>* rows) {
    rows->clear();
    ++stamp;
    if (L->is_super) {
      const auto* lsuper = static_cast<const SuiteSparse_long*>(L->super);
      const auto* pi = static_cast<const SuiteSparse_long*>(L->pi);
      const auto* ls = static_cast<const SuiteSparse_long*>(L->s);
      std::vector<long>& supernodes = work_supernodes;
      supernodes.clear();
      for (long q : start) {
        for (long sn = col_to_super[q]; sn >= 0 && work_mark[sn] != stamp;) {
          work_mark[sn] = stamp;
          supernodes.push_back(sn);
          const long first_off = pi[sn] + (lsuper[sn + 1] - lsuper[sn]);
          sn = first_off < pi[sn + 1] ? col_to_super[ls[first_off]] : -1;
        }
      }
      std::sort(supernodes.begin(), supernodes.end());
      for (long sn : supernodes) {
        for (long j = lsuper[sn]; j < lsuper[sn + 1]; ++j) rows->push_back(j);
      }
      return;
    }
    const auto* lp = static_cast<const SuiteSparse_long*>(L->p);
    const auto* li = static_cast<const SuiteSparse_long*>(L->i);
    const auto* lnz = static_cast<const SuiteSparse_long*>(L->nz);
    for (long q : start) {
      for (long j = q; j >= 0 && work_mark[j] != stamp;) {
        work_mark[j] = stamp;
        rows->push_back(j);
        j = lnz[j] > 1 ? li[lp[j] + 1] : -1;  // first entry of a column: its diagonal
      }
    }
    std::sort(rows->begin(), rows->end());
  }

  // Y = L^{-1} P W for up to kBlock sparse vectors at once, over the union of their reaches
  // (L unit lower with D on its diagonal for LDL', non-unit for LL'): each entry of L is
  // loaded once for the whole block, and the block's values of a row share a cache line.
  // Terms on inactive cells are dropped (identity rows with a zero right-hand side in
  // Solve). out[v] gets the union's rows; a vector's values outside its own reach stay 0.
  static constexpr int kBlock = 8;  // = ScatterColumn8's width
  void ForwardSolveBlock(const std::vector<const SparseCells*>& w, Forward* out) {
    const int nv = static_cast<int>(w.size());
    SHOAL_CHECK(nv >= 1 && nv <= kBlock) << nv;
    std::vector<long> start;
    for (const SparseCells* v : w) {
      for (const auto& [c, x] : *v) {
        if (active[c]) start.push_back(inverse_perm[c]);
      }
    }
    std::vector<long> rows;
    Reach(start, &rows);
    if (work_block.size() < static_cast<size_t>(kBlock) * n()) {
      work_block.assign(static_cast<size_t>(kBlock) * n(), 0.0);
    }
    double* y = work_block.data();  // y[row * kBlock + v], all 0 between uses
    for (int v = 0; v < nv; ++v) {
      for (const auto& [c, x] : *w[v]) {
        if (active[c]) y[inverse_perm[c] * kBlock + v] += x;
      }
    }
    const auto* lx = static_cast<const double*>(L->x);
    if (L->is_super) {
      const auto* lsuper = static_cast<const SuiteSparse_long*>(L->super);
      const auto* pi = static_cast<const SuiteSparse_long*>(L->pi);
      const auto* px = static_cast<const SuiteSparse_long*>(L->px);
      const auto* ls = static_cast<const SuiteSparse_long*>(L->s);
      // Rows are whole supernodes in ascending order: walk them supernode by supernode.
      for (size_t at = 0; at < rows.size();) {
        const long sn = col_to_super[rows[at]];
        const long k1 = lsuper[sn], ncols = lsuper[sn + 1] - k1;
        const long nrows = pi[sn + 1] - pi[sn];
        const long* srows = ls + pi[sn];
        // Column jj of the supernode: its nrows entries at px[sn] + jj * nrows (row jj first).
        for (long jj = 0; jj < ncols; ++jj) {
          const double* col = lx + px[sn] + jj * nrows;
          double* yj = y + (k1 + jj) * kBlock;
          const double inv = 1.0 / col[jj];
          double yv[kBlock];  // a local copy: no aliasing with the rows below
          for (int v = 0; v < kBlock; ++v) yv[v] = yj[v] *= inv;
          ScatterColumn8(y, srows + jj + 1, col + jj + 1, nrows - jj - 1, yv);
        }
        at += static_cast<size_t>(ncols);
      }
    } else {
      const auto* lp = static_cast<const SuiteSparse_long*>(L->p);
      const auto* li = static_cast<const SuiteSparse_long*>(L->i);
      const auto* lnz = static_cast<const SuiteSparse_long*>(L->nz);
      const bool ll = L->is_ll;
      for (long j : rows) {
        double* yj = y + j * kBlock;
        if (ll) {
          const double inv = 1.0 / lx[lp[j]];
          for (int v = 0; v < kBlock; ++v) yj[v] *= inv;
        }
        double yv[kBlock];  // a local copy: no aliasing with the rows below
        for (int v = 0; v < kBlock; ++v) yv[v] = yj[v];
        ScatterColumn8(y, li + lp[j] + 1, lx + lp[j] + 1, lnz[j] - 1, yv);
      }
    }
    for (int v = 0; v < nv; ++v) {
      out[v].rows = rows;
      out[v].y.resize(rows.size());
      for (size_t k = 0; k < rows.size(); ++k) out[v].y[k] = y[rows[k] * kBlock + v];
    }
    for (long j : rows) std::fill_n(y + j * kBlock, kBlock, 0.0);
  }

  // a' D^{-1} b (D = I for LL'), summed in ascending row order over a's rows so that
  // Dot(a, b) == Dot(b, a) bitwise (the nonzero terms are the same, in the same order).
  double Dot(const Forward& a, const Forward& b) {
    for (size_t k = 0; k < b.rows.size(); ++k) work_y[b.rows[k]] = b.y[k];
    const auto* lx = static_cast<const double*>(L->x);
    const auto* lp = static_cast<const SuiteSparse_long*>(L->p);
    const bool ldl = !L->is_ll;
    double sum = 0;
    for (size_t k = 0; k < a.rows.size(); ++k) {
      const long j = a.rows[k];
      const double term = a.y[k] * work_y[j];
      sum += ldl ? term / lx[lp[j]] : term;
    }
    for (long j : b.rows) work_y[j] = 0;
    return sum;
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
  // The new conductances go to scratch vectors kept between updates (swapped in below), so
  // a step allocates nothing of the grid's size.
  std::vector<double>& gx = m.next_gx;
  std::vector<double>& gy = m.next_gy;
  std::vector<double>& gz = m.next_gz;
  std::vector<double>& extra = m.next_extra;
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
  // A's values are only read by a refactorisation and by residual checks: an up/downdate
  // leaves them stale until then (one pass over the grid less per step).
  m.values_stale = true;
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
  m.EnsureValues();  // for the residual check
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
    if (worst <= m.options.updown_residual_limit) {
      m.updowns_since_check = 0;  // the factor is verified (SolveBilinear's check)
      break;
    }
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

Eigen::MatrixXd CholmodSolver::SolveBilinear(int num_cells,
                                             const std::vector<SparseCells>& sources,
                                             const std::vector<SparseCells>& readings,
                                             Eigen::MatrixXd* /*fields*/) {
  Impl& m = *impl_;
  SHOAL_CHECK(m.L != nullptr) << "CholmodSolver::SolveBilinear before Setup";
  SHOAL_CHECK(num_cells == m.n()) << num_cells << " cells for a grid of " << m.n();
  auto check = [&](const std::vector<SparseCells>& vs, const char* what) {
    for (size_t k = 0; k < vs.size(); ++k) {
      for (const auto& [c, w] : vs[k]) {
        if (c < 0 || c >= num_cells) {
          throw InputError(fmt::format("SolveBilinear: {} {} has cell index {}, outside the"
                                       " grid of {} cells",
                                       what, k, c, num_cells));
        }
      }
    }
  };
  check(sources, "source");
  check(readings, "reading");
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(readings.size()),
                                              static_cast<Eigen::Index>(sources.size()));
  if (sources.empty() || readings.empty()) return out;

  // Accuracy guard of an up/downdated factor: a periodic full solve with Solve's residual
  // check (which refactorises if the factor drifted); see the class comment.
  if (m.factor_from_updown && m.updowns_since_check >= m.options.bilinear_check_interval) {
    Eigen::MatrixXd b = Eigen::MatrixXd::Zero(m.n(), 1);
    for (const auto& [c, w] : sources.front()) b(c, 0) += w;
    Eigen::MatrixXd x;
    Solve(b, &x);  // resets updowns_since_check, or refactorises (which resets it)
    m.updowns_since_check = 0;
  }

  const auto start = Clock::now();
  // Distinct vectors (a reading equal to a source, e.g. an emitter's own pair, shares its
  // forward solve), then one sparse forward solve each.
  std::vector<const SparseCells*> distinct;
  auto index_of = [&](const SparseCells& v) {
    for (size_t k = 0; k < distinct.size(); ++k) {
      if (*distinct[k] == v) return k;
    }
    distinct.push_back(&v);
    return distinct.size() - 1;
  };
  std::vector<size_t> source_at(sources.size()), reading_at(readings.size());
  for (size_t k = 0; k < sources.size(); ++k) source_at[k] = index_of(sources[k]);
  for (size_t k = 0; k < readings.size(); ++k) reading_at[k] = index_of(readings[k]);
  std::vector<Impl::Forward> y(distinct.size());
  for (size_t k = 0; k < distinct.size(); k += Impl::kBlock) {
    const size_t end = std::min(distinct.size(), k + Impl::kBlock);
    m.ForwardSolveBlock({distinct.begin() + k, distinct.begin() + end}, &y[k]);
  }
  for (size_t r = 0; r < readings.size(); ++r) {
    for (size_t s = 0; s < sources.size(); ++s) {
      out(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(s)) =
          m.Dot(y[reading_at[r]], y[source_at[s]]);
    }
  }
  if (!out.allFinite()) {
    throw NumericalError("CHOLMOD SolveBilinear: non-finite readings; the field matrix is"
                         " singular or ill-conditioned");
  }
  m.stats.sparse_solves += static_cast<int>(distinct.size());
  m.stats.solve_seconds += Seconds(start);
  return out;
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
