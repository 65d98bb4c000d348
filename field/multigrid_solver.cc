#include "field/multigrid_solver.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <sstream>
#include <string>

#include "common/error.h"
#include "field/internal/face_system_check.h"
#include "field/internal/newly_active_guess.h"

namespace shoal::field {
namespace {

constexpr int W = kMultigridLanes;
using Lanes = std::array<double, W>;

using Clock = std::chrono::steady_clock;
double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// As in PfmgSolver: the true residual of a converged PCG may exceed the recurrence residual
/// by rounding; 10x the tolerance allows that and still flags a breakdown.
constexpr double kTrueResidualSlack = 10;
constexpr double kTrueResidualFloor = 1e-12;

/// One grid of the hierarchy. Conductances are stored per cell for the cell's low-side face
/// on each axis (the face to cell c - 1, c - nx, c - nx ny), 0 on walls and closed faces, so
/// the high-side face of c is the low-side entry of c + 1 (c + nx, c + nx ny): the entry of the
/// next row or plane at a wall, which is 0. Arrays are padded with zeros at the end, and block
/// vectors (kMultigridLanes values per cell, lane-minor) with zero cells at both ends, so every
/// kernel runs over all cells without branches.
struct Level {
  int nx = 0, ny = 0, nz = 0;
  long n = 0;     // cells
  long nxy = 0;   // cells per z-plane
  long pad = 0;   // padding cells: nxy in 3D, nx in 2D
  bool three_d = false;
  std::vector<double> gx, gy, gz;  // n + pad entries (gz unused in 2D)
  std::vector<double> diag, inv_diag;  // n entries; 0 for inactive cells
  std::vector<int> parent;  // coarse cell of each cell (every level but the coarsest)
  int ground_cell = 0;
  double ground_conductance = 0;
  std::vector<double> x, b, r;  // block vectors, (n + 2 pad) * W

  size_t BlockSize() const { return static_cast<size_t>(n + 2 * pad) * W; }
  long Offset() const { return pad * W; }  // block index of cell 0, lane 0
  void Allocate() {
    gx.assign(static_cast<size_t>(n + pad), 0.0);
    gy.assign(static_cast<size_t>(n + pad), 0.0);
    gz.assign(three_d ? static_cast<size_t>(n + pad) : 0, 0.0);
    diag.assign(static_cast<size_t>(n), 0.0);
    inv_diag.assign(static_cast<size_t>(n), 0.0);
    x.assign(BlockSize(), 0.0);
    b.assign(BlockSize(), 0.0);
    r.assign(BlockSize(), 0.0);
  }
  /// diag = sum of the cell's faces (+ ground tie); cells with no face and no tie are inactive.
  void ComputeDiagonal() {
    for (long c = 0; c < n; ++c) {
      double d = gx[c] + gx[c + 1] + gy[c] + gy[c + nx];
      if (three_d) d += gz[c] + gz[c + nxy];
      if (c == ground_cell) d += ground_conductance;
      diag[c] = d;
      inv_diag[c] = d > 0 ? 1.0 / d : 0.0;
    }
  }
};

/// A level of nx x ny x nz cells with zero conductances and zero vectors.
Level MakeLevel(int nx, int ny, int nz) {
  Level l;
  l.nx = nx;
  l.ny = ny;
  l.nz = nz;
  l.three_d = nz > 1;
  l.n = long{nx} * ny * nz;
  l.nxy = long{nx} * ny;
  l.pad = l.three_d ? l.nxy : nx;
  l.Allocate();
  return l;
}

/// The next coarser grid of `fine` (2 x 2 x 2 aggregates; odd axes end in a half aggregate),
/// with fine.parent set. Conductances are filled by FillCoarse.
Level MakeCoarseLevel(Level& fine) {
  const auto half = [](int m) { return (m + 1) / 2; };
  Level c = MakeLevel(half(fine.nx), half(fine.ny), fine.three_d ? half(fine.nz) : 1);
  fine.parent.assign(static_cast<size_t>(fine.n), 0);
  for (int k = 0; k < fine.nz; ++k)
    for (int j = 0; j < fine.ny; ++j)
      for (int i = 0; i < fine.nx; ++i) {
        fine.parent[i + fine.nx * (j + long{fine.ny} * k)] =
            static_cast<int>(i / 2 + c.nx * (j / 2 + long{c.ny} * (k / 2)));
      }
  return c;
}

/// The fine level's conductances: the FaceSystem's faces between active cells.
void FillFine(const FaceSystem& s, Level* l) {
  std::fill(l->gx.begin(), l->gx.end(), 0.0);
  std::fill(l->gy.begin(), l->gy.end(), 0.0);
  std::fill(l->gz.begin(), l->gz.end(), 0.0);
  for (int k = 0; k < s.nz; ++k)
    for (int j = 0; j < s.ny; ++j)
      for (int i = 0; i < s.nx; ++i) {
        const int c = s.CellIndex(i, j, k);
        if (!s.active[c]) continue;
        if (i > 0 && s.active[c - 1]) l->gx[c] = s.gx[s.XFace(i, j, k)];
        if (j > 0 && s.active[c - s.nx]) l->gy[c] = s.gy[s.YFace(i, j, k)];
        if (k > 0 && s.active[c - l->nxy]) l->gz[c] = s.gz[s.ZFace(i, j, k)];
      }
  l->ground_cell = s.ground_cell;
  l->ground_conductance = s.ground_conductance;
  l->ComputeDiagonal();
}

/// Coarse conductances (1 / scale) P^T A P: a fine face on an even index separates two
/// aggregates and adds to their coarse face; faces on odd indices lie inside an aggregate.
void FillCoarse(const Level& fine, double scale, Level* c) {
  std::fill(c->gx.begin(), c->gx.end(), 0.0);
  std::fill(c->gy.begin(), c->gy.end(), 0.0);
  std::fill(c->gz.begin(), c->gz.end(), 0.0);
  const double w = 1.0 / scale;
  for (int k = 0; k < fine.nz; ++k)
    for (int j = 0; j < fine.ny; ++j)
      for (int i = 0; i < fine.nx; ++i) {
        const long f = i + fine.nx * (j + long{fine.ny} * k);
        const long p = fine.parent[f];
        if (i % 2 == 0 && i > 0) c->gx[p] += w * fine.gx[f];
        if (j % 2 == 0 && j > 0) c->gy[p] += w * fine.gy[f];
        if (fine.three_d && k % 2 == 0 && k > 0) c->gz[p] += w * fine.gz[f];
      }
  c->ground_cell = fine.parent[fine.ground_cell];
  c->ground_conductance = w * fine.ground_conductance;
  c->ComputeDiagonal();
}

/// Active cells that no open face path links to the ground cell (0 if A is nonsingular).
/// `seen` and `stack` are scratch.
long CountCutOff(const Level& l, const std::vector<uint8_t>& active, std::vector<uint8_t>* seen,
                 std::vector<int>* stack) {
  seen->assign(static_cast<size_t>(l.n), 0);
  stack->assign(1, l.ground_cell);
  (*seen)[l.ground_cell] = 1;
  while (!stack->empty()) {
    const long c = stack->back();
    stack->pop_back();
    const long nbs[6] = {c - 1, c + 1, c - l.nx, c + l.nx, c - l.nxy, c + l.nxy};
    const double gs[6] = {l.gx[c], l.gx[c + 1], l.gy[c], l.gy[c + l.nx],
                          l.three_d ? l.gz[c] : 0.0, l.three_d ? l.gz[c + l.nxy] : 0.0};
    for (int e = 0; e < 6; ++e) {
      if (gs[e] > 0 && !(*seen)[nbs[e]]) {
        (*seen)[nbs[e]] = 1;
        stack->push_back(static_cast<int>(nbs[e]));
      }
    }
  }
  long cut_off = 0;
  for (long c = 0; c < l.n; ++c) cut_off += active[c] && !(*seen)[c];
  return cut_off;
}

// ---- Kernels: y = A x and one red/black half-sweep, on block vectors ----------------------
// The bodies are templates on the dimension; the public wrappers are compiled for AVX-512,
// AVX2 and the baseline (one binary runs everywhere at the best width available).

/// y = A x; returns x . y per lane.
template <bool kThreeD>
__attribute__((always_inline)) inline Lanes ApplyBody(const Level& l, const double* xb,
                                                      double* yb) {
  Lanes dot{};
  const double* x = xb + l.Offset();
  double* y = yb + l.Offset();
  const long sx = W, sy = l.nx * W, sz = l.nxy * W;
  const double *gx = l.gx.data(), *gy = l.gy.data(), *gz = l.gz.data(), *d = l.diag.data();
  for (long c = 0; c < l.n; ++c) {
    const long o = c * W;
    const double a = d[c], xm = gx[c], xp = gx[c + 1], ym = gy[c], yp = gy[c + l.nx];
    const double zm = kThreeD ? gz[c] : 0.0, zp = kThreeD ? gz[c + l.nxy] : 0.0;
#pragma omp simd
    for (int w = 0; w < W; ++w) {
      double v = a * x[o + w] - xm * x[o + w - sx] - xp * x[o + w + sx] - ym * x[o + w - sy] -
                 yp * x[o + w + sy];
      if constexpr (kThreeD) v -= zm * x[o + w - sz] + zp * x[o + w + sz];
      y[o + w] = v;
      dot[w] += x[o + w] * v;
    }
  }
  return dot;
}

/// Gauss-Seidel on the cells of one colour in one z-plane (3D) or row (2D) `slab`. With
/// kZeroGuess the neighbours count as 0 V (the first half-sweep from a zero guess, which
/// then needs no zeroed x).
template <bool kThreeD, bool kZeroGuess = false>
__attribute__((always_inline)) inline void SweepSlab(const Level& l, int color, int slab,
                                                     double* x, const double* b) {
  const long sx = W, sy = l.nx * W, sz = l.nxy * W;
  const double *gx = l.gx.data(), *gy = l.gy.data(), *gz = l.gz.data();
  const double* inv = l.inv_diag.data();
  const int k = kThreeD ? slab : 0;
  const int j_begin = kThreeD ? 0 : slab, j_end = kThreeD ? l.ny : slab + 1;
  for (int j = j_begin; j < j_end; ++j) {
    const long row = l.nx * (j + long{l.ny} * k);
    for (long i = (j + k + color) & 1; i < l.nx; i += 2) {
      const long c = row + i, o = c * W;
      const double a = inv[c];
      if constexpr (kZeroGuess) {
#pragma omp simd
        for (int w = 0; w < W; ++w) x[o + w] = a * b[o + w];
        continue;
      }
      const double xm = gx[c], xp = gx[c + 1], ym = gy[c], yp = gy[c + l.nx];
      const double zm = kThreeD ? gz[c] : 0.0, zp = kThreeD ? gz[c + l.nxy] : 0.0;
#pragma omp simd
      for (int w = 0; w < W; ++w) {
        double v = b[o + w] + xm * x[o + w - sx] + xp * x[o + w + sx] + ym * x[o + w - sy] +
                   yp * x[o + w + sy];
        if constexpr (kThreeD) v += zm * x[o + w - sz] + zp * x[o + w + sz];
        x[o + w] = a * v;
      }
    }
  }
}

/// One red/black sweep: all cells of colour `first`, then all of the other colour, in a
/// single pass over memory: the second colour of slab s - 1 runs right after the first colour
/// of slab s, when all of its first-colour neighbours are final. The result is exactly that
/// of two separate half-sweeps. kZeroGuess: x holds no guess yet (treated as 0 V).
template <bool kThreeD, bool kZeroGuess>
__attribute__((always_inline)) inline void SweepBody(const Level& l, int first, double* xb,
                                                     const double* bb) {
  double* x = xb + l.Offset();
  const double* b = bb + l.Offset();
  const int slabs = kThreeD ? l.nz : l.ny;
  for (int s = 0; s <= slabs; ++s) {
    if (s < slabs) SweepSlab<kThreeD, kZeroGuess>(l, first, s, x, b);
    if (s > 0) SweepSlab<kThreeD>(l, 1 - first, s - 1, x, b);
  }
}

/// The coarse right-hand side P^T (b - A x), with the residual formed cell by cell.
template <bool kThreeD>
__attribute__((always_inline)) inline void RestrictResidualBody(const Level& l,
                                                                const double* xb,
                                                                const double* bb, Level& c) {
  const double* x = xb + l.Offset();
  const double* b = bb + l.Offset();
  double* cb = c.b.data() + c.Offset();
  const long sx = W, sy = l.nx * W, sz = l.nxy * W;
  const double *gx = l.gx.data(), *gy = l.gy.data(), *gz = l.gz.data(), *d = l.diag.data();
  const int* parent = l.parent.data();
  for (long f = 0; f < l.n; ++f) {
    const long o = f * W;
    double* out = cb + long{parent[f]} * W;
    const double a = d[f], xm = gx[f], xp = gx[f + 1], ym = gy[f], yp = gy[f + l.nx];
    const double zm = kThreeD ? gz[f] : 0.0, zp = kThreeD ? gz[f + l.nxy] : 0.0;
#pragma omp simd
    for (int w = 0; w < W; ++w) {
      double v = b[o + w] - a * x[o + w] + xm * x[o + w - sx] + xp * x[o + w + sx] +
                 ym * x[o + w - sy] + yp * x[o + w + sy];
      if constexpr (kThreeD) v += zm * x[o + w - sz] + zp * x[o + w + sz];
      out[w] += v;
    }
  }
}

/// y = A x on block vectors; returns x . A x per lane.
__attribute__((target_clones("avx512f", "avx2", "default"))) Lanes Apply(const Level& l,
                                                                          const double* x,
                                                                          double* y) {
  return l.three_d ? ApplyBody<true>(l, x, y) : ApplyBody<false>(l, x, y);
}

// PCG's vector operations over `n` cells of block vectors (pointers at cell 0).

/// a . b per lane.
__attribute__((target_clones("avx512f", "avx2", "default"))) Lanes Dot(long n, const double* a,
                                                                        const double* b) {
  Lanes s{};
  for (long c = 0; c < n; ++c) {
#pragma omp simd
    for (int w = 0; w < W; ++w) s[w] += a[c * W + w] * b[c * W + w];
  }
  return s;
}

/// p = z + beta p on lanes with live = 1; lanes with live = 0 keep p exactly.
__attribute__((target_clones("avx512f", "avx2", "default"))) void NewDirection(
    long n, const double* z, const Lanes& beta, const Lanes& live, double* p) {
  Lanes keep{};
  for (int w = 0; w < W; ++w) keep[w] = live[w] * beta[w] + (1 - live[w]);
  for (long c = 0; c < n; ++c) {
#pragma omp simd
    for (int w = 0; w < W; ++w) p[c * W + w] = live[w] * z[c * W + w] + keep[w] * p[c * W + w];
  }
}

/// x += alpha p, r -= alpha q; returns r . r per lane.
__attribute__((target_clones("avx512f", "avx2", "default"))) Lanes Step(
    long n, const Lanes& alpha, const double* p, const double* q, double* x, double* r) {
  Lanes rr{};
  for (long c = 0; c < n; ++c) {
#pragma omp simd
    for (int w = 0; w < W; ++w) {
      const long i = c * W + w;
      x[i] += alpha[w] * p[i];
      r[i] -= alpha[w] * q[i];
      rr[w] += r[i] * r[i];
    }
  }
  return rr;
}

__attribute__((target_clones("avx512f", "avx2", "default"))) void Sweep(
    const Level& l, int first, double* x, const double* b, bool zero_guess = false) {
  if (l.three_d) {
    zero_guess ? SweepBody<true, true>(l, first, x, b) : SweepBody<true, false>(l, first, x, b);
  } else {
    zero_guess ? SweepBody<false, true>(l, first, x, b)
               : SweepBody<false, false>(l, first, x, b);
  }
}

__attribute__((target_clones("avx512f", "avx2", "default"))) void RestrictResidual(
    const Level& l, const double* x, const double* b, Level& c) {
  std::fill(c.b.begin(), c.b.end(), 0.0);
  if (l.three_d) {
    RestrictResidualBody<true>(l, x, b, c);
  } else {
    RestrictResidualBody<false>(l, x, b, c);
  }
}

}  // namespace

struct MultigridSolver::Hierarchy {
  std::vector<Level> levels;
  Eigen::LLT<Eigen::MatrixXd> coarsest;
  std::vector<int> coarsest_index;  // coarsest cell -> dense row, -1 if inactive
  Eigen::MatrixXd coarse_rhs;       // dense right-hand sides of the coarsest solve
  // PCG block vectors on the fine level (padded like Level::x).
  std::vector<double> x, r, p, q, b;
  std::vector<double> column;        // one column, for the warm-start fill
  std::vector<uint8_t> fill_pending;  // scratch of FillNewlyActiveGuess
  std::vector<uint8_t> seen;         // scratch of CountCutOff
  std::vector<int> stack;            // scratch of CountCutOff
  bool w_cycle = true;
  int sweeps = 2;

  /// Conductances of every level and the coarsest factor for `system` (same grid as the
  /// levels). Throws NumericalError if the system is singular.
  void Fill(const FaceSystem& system, double coarse_scale);

  /// x = B b on level `l` (B: one symmetric cycle from a zero guess).
  void Cycle(size_t l, const double* b, double* x);
  void SolveCoarsest(const double* b, double* x);
};

void MultigridSolver::Hierarchy::SolveCoarsest(const double* b, double* x) {
  const Level& l = levels.back();
  const long o = l.Offset();
  for (long c = 0; c < l.n; ++c) {
    const int row = coarsest_index[c];
    if (row < 0) continue;
    for (int w = 0; w < W; ++w) coarse_rhs(row, w) = b[o + c * W + w];
  }
  coarsest.solveInPlace(coarse_rhs);
  for (long c = 0; c < l.n; ++c) {
    const int row = coarsest_index[c];
    for (int w = 0; w < W; ++w) x[o + c * W + w] = row < 0 ? 0.0 : coarse_rhs(row, w);
  }
}

void MultigridSolver::Hierarchy::Cycle(size_t li, const double* b, double* x) {
  Level& l = levels[li];
  if (li + 1 == levels.size()) {
    SolveCoarsest(b, x);
    return;
  }
  Level& c = levels[li + 1];
  const long o = l.Offset(), co = c.Offset();
  const int visits = li > 0 && w_cycle ? 2 : 1;
  for (int visit = 0; visit < visits; ++visit) {
    for (int s = 0; s < sweeps; ++s) {
      Sweep(l, 0, x, b, visit == 0 && s == 0);  // red, then black; x starts at 0
    }
    RestrictResidual(l, x, b, c);
    Cycle(li + 1, c.b.data(), c.x.data());
    for (long f = 0; f < l.n; ++f) {
      if (l.diag[f] <= 0) continue;  // inactive cells stay at 0 V
      const double* cx = c.x.data() + co + long{l.parent[f]} * W;
      double* fx = x + o + f * W;
      for (int w = 0; w < W; ++w) fx[w] += cx[w];
    }
    for (int s = 0; s < sweeps; ++s) Sweep(l, 1, x, b);  // black, then red
  }
}

void MultigridOptions::Validate() const {
  if (!(relative_tolerance == 0 || (relative_tolerance > 0 && relative_tolerance < 1))) {
    std::ostringstream m;
    m << "multigrid.relative_tolerance = " << relative_tolerance
      << "; must be in (0, 1), or 0 for automatic";
    throw InputError(m.str());
  }
  if (max_iterations < 1) {
    std::ostringstream m;
    m << "multigrid.max_iterations = " << max_iterations << "; must be >= 1";
    throw InputError(m.str());
  }
  if (smoothing_sweeps < 1 || smoothing_sweeps > 10) {
    std::ostringstream m;
    m << "multigrid.smoothing_sweeps = " << smoothing_sweeps << "; must be in 1..10";
    throw InputError(m.str());
  }
  if (!(coarse_scale >= 1 && coarse_scale < 2)) {
    std::ostringstream m;
    m << "multigrid.coarse_scale = " << coarse_scale
      << "; must be in [1, 2) (2 and above can make the preconditioner indefinite)";
    throw InputError(m.str());
  }
}

MultigridSolver::MultigridSolver(const MultigridOptions& options) : options_(options) {
  options_.Validate();
  stats_.name = "multigrid-pcg";
}

MultigridSolver::~MultigridSolver() = default;

double MultigridSolver::tolerance() const {
  return options_.relative_tolerance > 0 ? options_.relative_tolerance : kMultigridTolerance;
}

int MultigridSolver::num_levels() const {
  return hierarchy_ ? static_cast<int>(hierarchy_->levels.size()) : 0;
}

double MultigridSolver::EstimateMemoryBytes(long num_cells, bool three_d) {
  // Per cell of a level: 5 conductance/diagonal arrays, the parent index, 3 block vectors.
  // The fine level adds 5 PCG block vectors and a column. Coarse levels hold 1/7 (3D) or
  // 1/3 (2D) of the fine cells in all; the coarsest dense factor is at most 512^2 doubles.
  const double level = 5 + 0.5 + 3.0 * W;
  const double fine = level + 5.0 * W + 1;
  const double coarse_fraction = three_d ? 1.0 / 7 : 1.0 / 3;
  return 8.0 * static_cast<double>(num_cells) * (fine + coarse_fraction * level) +
         8.0 * static_cast<double>(kMultigridCoarsestCells) * (kMultigridCoarsestCells + W);
}

void MultigridSolver::Hierarchy::Fill(const FaceSystem& system, double coarse_scale) {
  FillFine(system, &levels[0]);
  const long cut_off = CountCutOff(levels[0], system.active, &seen, &stack);
  if (cut_off > 0) {
    std::ostringstream m;
    m << "MultigridSolver: " << cut_off
      << " active cells have no conducting path to the ground cell " << system.ground_cell
      << " (water sealed off by insulators); the system is singular";
    throw NumericalError(m.str());
  }
  for (size_t l = 1; l < levels.size(); ++l) FillCoarse(levels[l - 1], coarse_scale, &levels[l]);

  // The coarsest level: a dense Cholesky factor of its active cells.
  const Level& c = levels.back();
  coarsest_index.assign(static_cast<size_t>(c.n), -1);
  int m = 0;
  for (long q = 0; q < c.n; ++q)
    if (c.diag[q] > 0) coarsest_index[q] = m++;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(m, m);
  for (long q = 0; q < c.n; ++q) {
    const int row = coarsest_index[q];
    if (row < 0) continue;
    a(row, row) = c.diag[q];
    auto couple = [&](long nb, double g) {
      if (g > 0) a(row, coarsest_index[nb]) -= g;
    };
    couple(q - 1, c.gx[q]);
    couple(q + 1, c.gx[q + 1]);
    couple(q - c.nx, c.gy[q]);
    couple(q + c.nx, c.gy[q + c.nx]);
    if (c.three_d) {
      couple(q - c.nxy, c.gz[q]);
      couple(q + c.nxy, c.gz[q + c.nxy]);
    }
  }
  coarsest.compute(a);
  if (coarsest.info() != Eigen::Success) {
    throw NumericalError(
        "MultigridSolver: the coarsest-level operator is not positive definite (is all water "
        "connected to the ground?)");
  }
  coarse_rhs.resize(m, W);
}

void MultigridSolver::Setup(const FaceSystem& system) {
  const auto start = Clock::now();
  internal::CheckFaceSystem(system);
  const long n = system.num_cells();
  auto h = std::make_unique<Hierarchy>();
  h->w_cycle = options_.w_cycle;
  h->sweeps = options_.smoothing_sweeps;
  h->levels.push_back(MakeLevel(system.nx, system.ny, system.nz));
  while (h->levels.back().n > kMultigridCoarsestCells &&
         h->levels.back().n > 1) {
    Level coarse = MakeCoarseLevel(h->levels.back());
    h->levels.push_back(std::move(coarse));
  }
  h->Fill(system, options_.coarse_scale);
  const size_t block = h->levels[0].BlockSize();
  for (std::vector<double>* v : {&h->x, &h->r, &h->p, &h->q, &h->b}) v->assign(block, 0.0);
  h->column.assign(static_cast<size_t>(n), 0.0);
  hierarchy_ = std::move(h);
  active_ = system.active;
  newly_active_.clear();
  stats_.setups += 1;
  stats_.memory_bytes = EstimateMemoryBytes(n, system.nz > 1);
  stats_.setup_seconds += SecondsSince(start);
}

void MultigridSolver::Update(const FaceSystem& system, const std::vector<int>& changed_cells) {
  const Level* fine = hierarchy_ ? &hierarchy_->levels[0] : nullptr;
  if (!fine || system.nx != fine->nx || system.ny != fine->ny || system.nz != fine->nz) {
    Setup(system);
    return;
  }
  const auto start = Clock::now();
  internal::CheckFaceSystem(system);
  const long n = system.num_cells();
  for (int c : changed_cells) {
    if (c < 0 || c >= n) {
      std::ostringstream m;
      m << "FaceSystem update: changed cell " << c << " outside 0.." << n - 1;
      throw InputError(m.str());
    }
  }
  // Rebuilding every level is O(cells) (a few ms at 150k cells), cheaper than tracking the
  // aggregates a change touches; the hint only bounds nothing here.
  hierarchy_->Fill(system, options_.coarse_scale);
  newly_active_.clear();
  for (long c = 0; c < n; ++c)
    if (system.active[c] && !active_[c]) newly_active_.push_back(static_cast<int>(c));
  active_ = system.active;
  stats_.updates += 1;
  stats_.update_seconds += SecondsSince(start);
}

void MultigridSolver::Solve(const Eigen::MatrixXd& b, Eigen::MatrixXd* x) {
  SHOAL_CHECK(hierarchy_ != nullptr) << "MultigridSolver::Solve before Setup";
  SHOAL_CHECK(x != nullptr);
  const auto start = Clock::now();
  Hierarchy& h = *hierarchy_;
  const Level& f = h.levels[0];
  const long n = f.n;
  if (b.rows() != n) {
    std::ostringstream m;
    m << "MultigridSolver::Solve: right-hand side has " << b.rows() << " rows; the grid has "
      << n << " cells";
    throw InputError(m.str());
  }
  if (x->rows() != n || x->cols() != b.cols()) x->setZero(n, b.cols());
  const double tol = tolerance();
  const long o = f.Offset();
  std::string first_error;
  long iterations_total = 0;

  for (Eigen::Index col0 = 0; col0 < b.cols(); col0 += W) {
    const int lanes = static_cast<int>(std::min<Eigen::Index>(W, b.cols() - col0));
    // Pack right-hand sides and warm starts; unused lanes solve b = 0.
    std::fill(h.b.begin(), h.b.end(), 0.0);
    std::fill(h.x.begin(), h.x.end(), 0.0);
    Lanes b_norm{};
    bool finite_b = true;
    for (int w = 0; w < lanes; ++w) {
      const Eigen::Index col = col0 + w;
      for (long c = 0; c < n; ++c) {
        const double guess = (*x)(c, col);
        h.column[c] = active_[c] && std::isfinite(guess) ? guess : 0.0;
      }
      internal::FillNewlyActiveGuess(f.nx, f.ny, f.nz, active_, newly_active_,
                                     h.column.data(), &h.fill_pending);
      for (long c = 0; c < n; ++c) {
        const double bv = active_[c] ? b(c, col) : 0.0;
        h.b[o + c * W + w] = bv;
        h.x[o + c * W + w] = h.column[c];
        b_norm[w] += bv * bv;
      }
      finite_b = finite_b && std::isfinite(b_norm[w]);
    }
    if (!finite_b) throw NumericalError("MultigridSolver: right-hand side is not finite");

    // Lock-step PCG: every lane runs its own recurrences; a converged lane is frozen.
    // Inactive cells have b = 0 and zero rows, so r = 0 there throughout.
    Apply(f, h.x.data(), h.q.data());
    for (size_t i = 0; i < h.r.size(); ++i) h.r[i] = h.b[i] - h.q[i];
    const Lanes r_norm = Dot(n, h.r.data() + o, h.r.data() + o);
    Lanes rz_old{}, alpha{}, beta{}, live{};
    std::array<int, W> its{};
    std::array<bool, W> done{}, failed{};
    for (int w = 0; w < W; ++w) {
      b_norm[w] = std::sqrt(b_norm[w]);
      done[w] = w >= lanes || b_norm[w] == 0 || std::sqrt(r_norm[w]) <= tol * b_norm[w];
    }
    double* z = h.levels[0].x.data();
    for (int it = 0; it < options_.max_iterations; ++it) {
      if (std::all_of(done.begin(), done.end(), [](bool d) { return d; })) break;
      h.Cycle(0, h.r.data(), z);
      const Lanes rz = Dot(n, h.r.data() + o, z + o);
      for (int w = 0; w < W; ++w) {
        live[w] = done[w] ? 0.0 : 1.0;
        beta[w] = its[w] == 0 || done[w] ? 0.0 : rz[w] / rz_old[w];
      }
      NewDirection(n, z + o, beta, live, h.p.data() + o);
      const Lanes pq = Apply(f, h.p.data(), h.q.data());
      for (int w = 0; w < W; ++w) {
        // rz <= 0 or pq <= 0: the preconditioner or A is not positive definite (breakdown).
        if (!done[w] && !(rz[w] > 0 && pq[w] > 0 && std::isfinite(rz[w] / pq[w]))) {
          done[w] = failed[w] = true;
        }
        alpha[w] = done[w] ? 0.0 : rz[w] / pq[w];
      }
      const Lanes r2 = Step(n, alpha, h.p.data() + o, h.q.data() + o, h.x.data() + o,
                            h.r.data() + o);
      for (int w = 0; w < W; ++w) {
        if (done[w]) continue;
        rz_old[w] = rz[w];
        ++its[w];
        done[w] = std::sqrt(r2[w]) <= tol * b_norm[w];
      }
    }

    // The true residual of every lane, then unpack the converged ones.
    Apply(f, h.x.data(), h.q.data());
    for (size_t i = 0; i < h.r.size(); ++i) h.r[i] = h.b[i] - h.q[i];
    const Lanes true_r = Dot(n, h.r.data() + o, h.r.data() + o);
    for (int w = 0; w < lanes; ++w) {
      const Eigen::Index col = col0 + w;
      iterations_total += its[w];
      last_iterations_ = its[w];
      const double rel = b_norm[w] > 0 ? std::sqrt(true_r[w]) / b_norm[w] : 0.0;
      const bool ok = !failed[w] && std::isfinite(rel) &&
                      rel <= std::max(kTrueResidualSlack * tol, kTrueResidualFloor);
      if (!ok) {
        if (first_error.empty()) {
          std::ostringstream m;
          m << "multigrid PCG did not converge on right-hand side " << col << " of " << b.cols()
            << ": " << its[w] << " iterations, relative residual " << rel << " > tolerance "
            << tol << (failed[w] ? " (breakdown: preconditioned residual not positive)" : "")
            << "; raise multigrid.max_iterations, loosen multigrid.relative_tolerance, or use "
               "the direct solver (--solver cholmod)";
          first_error = m.str();
        }
        continue;
      }
      stats_.final_relative_residual = rel;
      stats_.solves += 1;
      for (long c = 0; c < n; ++c) (*x)(c, col) = f.diag[c] > 0 ? h.x[o + c * W + w] : 0.0;
    }
  }
  stats_.iterations += iterations_total;
  newly_active_.clear();
  stats_.solve_seconds += SecondsSince(start);
  if (!first_error.empty()) throw NumericalError(first_error);
}

}  // namespace shoal::field
