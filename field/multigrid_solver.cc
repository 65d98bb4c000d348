#include "field/multigrid_solver.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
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
/// c of the backward-error floor c eps (||A|| ||x|| + ||b||) / ||b|| of a relative residual
/// computed in double precision (||A|| bounded by Gershgorin: 2 max diag). With a conductor
/// at 1e6 contrast (MultigridSolver.ConductorAtAHigherAllowedContrastIsSolvedAtDefaultOptions)
/// the dense Cholesky solve's residual is 6.9e-9 and this solver's 6.8e-9, against a bound of
/// 4.2e-8 with c = 1; at 1e4 the bound (4e-10) stays below 10x the default tolerance.
constexpr double kRoundingFloorFactor = 1;

/// One grid of the hierarchy. Conductances are stored per cell for the cell's low-side face
/// on each axis (the face to cell c - 1, c - nx, c - nx ny), 0 on walls and closed faces, so
/// the high-side face of c is the low-side entry of c + 1 (c + nx, c + nx ny): the entry of the
/// next row or plane at a wall, which is 0. Arrays are padded with zeros at the end, and block
/// vectors (kMultigridLanes values per cell, lane-minor) with zero cells at both ends, so every
/// kernel runs over all cells without branches.
///
/// The operator is kept in double (the fine level's is PCG's A; coarse levels are built from
/// it), and the cycle runs on single-precision copies: it is memory bound, and a
/// preconditioner needs no more (PCG's residuals and updates stay in double).
struct Level {
  int nx = 0, ny = 0, nz = 0;
  long n = 0;     // cells
  long nxy = 0;   // cells per z-plane
  long pad = 0;   // padding cells: nxy in 3D, nx in 2D
  bool three_d = false;
  std::vector<double> gx, gy, gz;  // n + pad entries (gz unused in 2D)
  std::vector<double> diag;        // n entries; 0 for inactive cells
  std::vector<float> fgx, fgy, fgz;  // single-precision copies for the cycle
  std::vector<float> fdiag;          // diag in single precision
  std::vector<float> inv_diag;       // 1 / diag, 0 for inactive cells
  std::vector<int> parent;  // coarse cell of each cell (every level but the coarsest)
  int ground_cell = 0;
  double ground_conductance = 0;
  std::vector<float> x, b;  // the cycle's block vectors, (n + 2 pad) * W

  size_t BlockSize() const { return static_cast<size_t>(n + 2 * pad) * W; }
  long Offset() const { return pad * W; }  // block index of cell 0, lane 0
  void Allocate() {
    const size_t faces = static_cast<size_t>(n + pad);
    gx.assign(faces, 0.0);
    gy.assign(faces, 0.0);
    gz.assign(three_d ? faces : 0, 0.0);
    fgx.assign(faces, 0.0f);
    fgy.assign(faces, 0.0f);
    fgz.assign(three_d ? faces : 0, 0.0f);
    diag.assign(static_cast<size_t>(n), 0.0);
    fdiag.assign(static_cast<size_t>(n), 0.0f);
    inv_diag.assign(static_cast<size_t>(n), 0.0f);
    x.assign(BlockSize(), 0.0f);
    b.assign(BlockSize(), 0.0f);
  }
  /// diag = sum of the cell's faces (+ ground tie); cells with no face and no tie are inactive.
  /// Also refreshes the single-precision copies.
  void ComputeDiagonal() {
    for (long c = 0; c < n; ++c) {
      double d = gx[c] + gx[c + 1] + gy[c] + gy[c + nx];
      if (three_d) d += gz[c] + gz[c + nxy];
      if (c == ground_cell) d += ground_conductance;
      diag[c] = d;
      fdiag[c] = static_cast<float>(d);
      inv_diag[c] = d > 0 ? static_cast<float>(1.0 / d) : 0.0f;
    }
    std::copy(gx.begin(), gx.end(), fgx.begin());
    std::copy(gy.begin(), gy.end(), fgy.begin());
    std::copy(gz.begin(), gz.end(), fgz.begin());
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
/// A scanline flood fill: whole x-runs of open faces are marked at once, and one seed is
/// pushed per stretch of open, unseen neighbours that is itself linked along x. `seen` and
/// `stack` are scratch.
long CountCutOff(const Level& l, const std::vector<uint8_t>& active, std::vector<uint8_t>* seen,
                 std::vector<int>* stack) {
  seen->assign(static_cast<size_t>(l.n), 0);
  uint8_t* mark = seen->data();
  stack->assign(1, l.ground_cell);
  // Neighbour offsets across y and z faces, and the face array and offset of each.
  struct Across {
    long step;
    const double* face;
    long face_offset;  // face of cell c toward c + step is face[c + face_offset]
  };
  std::vector<Across> across = {{-l.nx, l.gy.data(), 0}, {l.nx, l.gy.data(), l.nx}};
  if (l.three_d) {
    across.push_back({-l.nxy, l.gz.data(), 0});
    across.push_back({l.nxy, l.gz.data(), l.nxy});
  }
  const double* gx = l.gx.data();
  while (!stack->empty()) {
    const long c = stack->back();
    stack->pop_back();
    if (mark[c]) continue;
    long lo = c, hi = c;
    while (gx[lo] > 0 && !mark[lo - 1]) --lo;      // gx[lo] > 0: open to lo - 1
    while (gx[hi + 1] > 0 && !mark[hi + 1]) ++hi;  // gx[hi + 1] > 0: open to hi + 1
    for (long q = lo; q <= hi; ++q) mark[q] = 1;
    for (const Across& a : across) {
      bool in_stretch = false;
      for (long q = lo; q <= hi; ++q) {
        const bool open = a.face[q + a.face_offset] > 0 && !mark[q + a.step];
        if (open && !(in_stretch && gx[q + a.step] > 0)) stack->push_back(static_cast<int>(q + a.step));
        in_stretch = open;
      }
    }
  }
  long cut_off = 0;
  for (long c = 0; c < l.n; ++c) cut_off += active[c] && !mark[c];
  return cut_off;
}

// ---- Kernels: y = A x and one red/black half-sweep, on block vectors ----------------------
// The bodies are templates on the dimension; the public wrappers are compiled for AVX-512,
// AVX2 and the baseline (one binary runs everywhere at the best width available).

/// y = A x; returns x . y per lane.
/// kResidual = false: y = A x, returns x . y per lane. kResidual = true: y = b - A x,
/// returns y . y per lane.
template <bool kThreeD, bool kResidual>
__attribute__((always_inline)) inline Lanes ApplyBody(const Level& l, const double* xb,
                                                      const double* bb, double* yb) {
  Lanes dot{};
  const double* x = xb + l.Offset();
  const double* b = bb + l.Offset();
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
      if constexpr (kResidual) {
        v = b[o + w] - v;
        dot[w] += v * v;
      } else {
        dot[w] += x[o + w] * v;
      }
      y[o + w] = v;
    }
  }
  return dot;
}

/// Gauss-Seidel on the cells of one colour in one z-plane (3D) or row (2D) `slab`. With
/// kZeroGuess the neighbours count as 0 V (the first half-sweep from a zero guess, which
/// then needs no zeroed x).
template <bool kThreeD, bool kZeroGuess = false>
__attribute__((always_inline)) inline void SweepSlab(const Level& l, int color, int slab,
                                                     float* x, const float* b) {
  const long sx = W, sy = l.nx * W, sz = l.nxy * W;
  const float *gx = l.fgx.data(), *gy = l.fgy.data(), *gz = l.fgz.data();
  const float* inv = l.inv_diag.data();
  const int k = kThreeD ? slab : 0;
  const int j_begin = kThreeD ? 0 : slab, j_end = kThreeD ? l.ny : slab + 1;
  for (int j = j_begin; j < j_end; ++j) {
    const long row = l.nx * (j + long{l.ny} * k);
    for (long i = (j + k + color) & 1; i < l.nx; i += 2) {
      const long c = row + i, o = c * W;
      const float a = inv[c];
      if constexpr (kZeroGuess) {
#pragma omp simd
        for (int w = 0; w < W; ++w) x[o + w] = a * b[o + w];
        continue;
      }
      const float xm = gx[c], xp = gx[c + 1], ym = gy[c], yp = gy[c + l.nx];
      const float zm = kThreeD ? gz[c] : 0.0f, zp = kThreeD ? gz[c + l.nxy] : 0.0f;
#pragma omp simd
      for (int w = 0; w < W; ++w) {
        float v = b[o + w] + xm * x[o + w - sx] + xp * x[o + w + sx] + ym * x[o + w - sy] +
                  yp * x[o + w + sy];
        if constexpr (kThreeD) v += zm * x[o + w - sz] + zp * x[o + w + sz];
        x[o + w] = a * v;
      }
    }
  }
}

/// x += P x_c on the cells of one slab (inactive cells stay at 0 V).
__attribute__((always_inline)) inline void ProlongSlab(const Level& l, const Level& c, int slab,
                                                       float* x) {
  const long slab_cells = l.three_d ? l.nxy : l.nx;
  const float* cx = c.x.data() + c.Offset();
  for (long f = slab * slab_cells; f < (slab + 1) * slab_cells; ++f) {
    if (l.inv_diag[f] <= 0) continue;
    const float* from = cx + long{l.parent[f]} * W;
#pragma omp simd
    for (int w = 0; w < W; ++w) x[f * W + w] += from[w];
  }
}

/// r . x per lane over the cells of one slab (r in double, at cell 0).
__attribute__((always_inline)) inline void DotSlab(const Level& l, int slab, const double* r,
                                                   const float* x, Lanes* sum) {
  const long slab_cells = l.three_d ? l.nxy : l.nx;
  Lanes s{};
  for (long f = slab * slab_cells; f < (slab + 1) * slab_cells; ++f) {
#pragma omp simd
    for (int w = 0; w < W; ++w) s[w] += r[f * W + w] * x[f * W + w];
  }
  for (int w = 0; w < W; ++w) (*sum)[w] += s[w];
}

/// The coarse right-hand side P^T (b - A x) from the cells of one slab (added to c.b). The
/// residual is formed from differences, b - sum_f g_f (x_c - x_f) - g0 x_c, not as
/// b - d x_c + sum_f g_f x_f: inside a conductor x is nearly uniform, and the second form
/// would cancel terms 1e4 times larger than the residual in single precision.
template <bool kThreeD>
__attribute__((always_inline)) inline void RestrictSlab(const Level& l, int slab,
                                                        const float* x, const float* b,
                                                        Level& c) {
  const long slab_cells = kThreeD ? l.nxy : l.nx;
  float* cb = c.b.data() + c.Offset();
  const long sx = W, sy = l.nx * W, sz = l.nxy * W;
  const float *gx = l.fgx.data(), *gy = l.fgy.data(), *gz = l.fgz.data();
  const int* parent = l.parent.data();
  const long begin = slab * slab_cells, end = (slab + 1) * slab_cells;
  for (long f = begin; f < end; ++f) {
    const long o = f * W;
    float* out = cb + long{parent[f]} * W;
    const float xm = gx[f], xp = gx[f + 1], ym = gy[f], yp = gy[f + l.nx];
    const float zm = kThreeD ? gz[f] : 0.0f, zp = kThreeD ? gz[f + l.nxy] : 0.0f;
#pragma omp simd
    for (int w = 0; w < W; ++w) {
      const float xc = x[o + w];
      float v = b[o + w] - xm * (xc - x[o + w - sx]) - xp * (xc - x[o + w + sx]) -
                ym * (xc - x[o + w - sy]) - yp * (xc - x[o + w + sy]);
      if constexpr (kThreeD) v -= zm * (xc - x[o + w - sz]) + zp * (xc - x[o + w + sz]);
      out[w] += v;
    }
  }
  if (l.ground_cell >= begin && l.ground_cell < end) {
    const float g0 = static_cast<float>(l.ground_conductance);
    float* out = cb + long{parent[l.ground_cell]} * W;
    for (int w = 0; w < W; ++w) out[w] -= g0 * x[l.ground_cell * W + w];
  }
}

/// What a smoothing pass does besides its sweeps, each fused into the same pass over memory:
/// add the coarse correction first (x += P x_c, one slab ahead of the first sweep), then
/// restrict the residual to the next level (P^T (b - A x) into restrict_to->b, zeroed here,
/// one slab behind the last sweep), and accumulate r . x on the final x (also behind).
struct SmoothExtras {
  const Level* coarse = nullptr;
  Level* restrict_to = nullptr;
  const double* dot_with = nullptr;  // r at cell 0, or null
  Lanes* dot = nullptr;
};

/// `sweeps` red/black Gauss-Seidel sweeps (colour `first`, then the other), all in one pass
/// over memory as a wavefront over slabs: sweep m relaxes its first colour on slab s - 2m and
/// its second colour on slab s - 2m - 1 at step s, so every cell sees exactly the neighbour
/// values of separate sweeps (the result is bitwise that of separate half-sweeps and passes),
/// while the slabs in flight (about 2 sweeps + 2) stay in cache. kZeroGuess: x holds no
/// guess yet (treated as 0 V by the first half-sweep).
template <bool kThreeD, bool kZeroGuess>
__attribute__((always_inline)) inline void SmoothBody(const Level& l, int first, int sweeps,
                                                      float* xb, const float* bb,
                                                      const SmoothExtras& e) {
  float* x = xb + l.Offset();
  const float* b = bb + l.Offset();
  const int slabs = kThreeD ? l.nz : l.ny;
  if (e.restrict_to) std::fill(e.restrict_to->b.begin(), e.restrict_to->b.end(), 0.0f);
  if (e.dot) *e.dot = {};
  if (e.coarse) ProlongSlab(l, *e.coarse, 0, x);
  const int lag = 2 * sweeps;  // slabs between the first sweep's front and the last's end
  for (int s = 0; s < slabs + lag; ++s) {
    if (e.coarse && s + 1 < slabs) ProlongSlab(l, *e.coarse, s + 1, x);
    for (int m = 0; m < sweeps; ++m) {
      const int t = s - 2 * m;
      if (t >= 0 && t < slabs) {
        if (kZeroGuess && m == 0) {
          SweepSlab<kThreeD, kZeroGuess>(l, first, t, x, b);
        } else {
          SweepSlab<kThreeD>(l, first, t, x, b);
        }
      }
      if (t - 1 >= 0 && t - 1 < slabs) SweepSlab<kThreeD>(l, 1 - first, t - 1, x, b);
    }
    const int done = s - lag + 1;  // after this step, slabs <= done are final
    if (e.dot && done >= 0 && done < slabs) DotSlab(l, done, e.dot_with, x, e.dot);
    if (e.restrict_to && done - 1 >= 0 && done - 1 < slabs) {
      RestrictSlab<kThreeD>(l, done - 1, x, b, *e.restrict_to);
    }
  }
}

/// y = A x on block vectors; returns x . A x per lane.
__attribute__((target_clones("avx512f", "avx2", "default"))) Lanes Apply(const Level& l,
                                                                          const double* x,
                                                                          double* y) {
  return l.three_d ? ApplyBody<true, false>(l, x, x, y) : ApplyBody<false, false>(l, x, x, y);
}

/// r = b - A x on block vectors; returns r . r per lane.
__attribute__((target_clones("avx512f", "avx2", "default"))) Lanes Residual(const Level& l,
                                                                             const double* x,
                                                                             const double* b,
                                                                             double* r) {
  return l.three_d ? ApplyBody<true, true>(l, x, b, r) : ApplyBody<false, true>(l, x, b, r);
}

// PCG's vector operations over `n` cells of block vectors (pointers at cell 0).

template <typename T>
__attribute__((always_inline)) inline Lanes DotBody(long n, const double* a, const T* b) {
  Lanes s{};
  for (long c = 0; c < n; ++c) {
#pragma omp simd
    for (int w = 0; w < W; ++w) s[w] += a[c * W + w] * b[c * W + w];
  }
  return s;
}

/// The cycle's right-hand side: b = r rounded to single precision (whole block vectors).
__attribute__((target_clones("avx512f", "avx2", "default"))) void Round(size_t size,
                                                                         const double* r,
                                                                         float* b) {
#pragma omp simd
  for (size_t i = 0; i < size; ++i) b[i] = static_cast<float>(r[i]);
}

/// x += pending p (the previous step's update, deferred to share this pass over p), then
/// p = z + beta p on lanes with live = 1; lanes with live = 0 keep p exactly.
__attribute__((target_clones("avx512f", "avx2", "default"))) void NewDirection(
    long n, const float* z, const Lanes& beta, const Lanes& live, const Lanes& pending,
    double* p, double* x) {
  Lanes keep{};
  for (int w = 0; w < W; ++w) keep[w] = live[w] * beta[w] + (1 - live[w]);
  for (long c = 0; c < n; ++c) {
#pragma omp simd
    for (int w = 0; w < W; ++w) {
      const long i = c * W + w;
      x[i] += pending[w] * p[i];
      p[i] = live[w] * z[i] + keep[w] * p[i];
    }
  }
}

/// x += alpha p (the last deferred update).
__attribute__((target_clones("avx512f", "avx2", "default"))) void AddScaled(
    long n, const Lanes& alpha, const double* p, double* x) {
  for (long c = 0; c < n; ++c) {
#pragma omp simd
    for (int w = 0; w < W; ++w) x[c * W + w] += alpha[w] * p[c * W + w];
  }
}

/// r -= alpha q, and b = r rounded to single precision (the next cycle's right-hand side);
/// returns r . r per lane.
__attribute__((target_clones("avx512f", "avx2", "default"))) Lanes Step(
    long n, const Lanes& alpha, const double* q, double* r, float* b) {
  Lanes rr{};
  for (long c = 0; c < n; ++c) {
#pragma omp simd
    for (int w = 0; w < W; ++w) {
      const long i = c * W + w;
      r[i] -= alpha[w] * q[i];
      b[i] = static_cast<float>(r[i]);
      rr[w] += r[i] * r[i];
    }
  }
  return rr;
}

/// Smoothing sweeps on block vectors (SmoothBody).
__attribute__((target_clones("avx512f", "avx2", "default"))) void Smooth(
    const Level& l, int first, int sweeps, bool zero_guess, float* x, const float* b,
    const SmoothExtras& extras) {
  if (l.three_d) {
    zero_guess ? SmoothBody<true, true>(l, first, sweeps, x, b, extras)
               : SmoothBody<true, false>(l, first, sweeps, x, b, extras);
  } else {
    zero_guess ? SmoothBody<false, true>(l, first, sweeps, x, b, extras)
               : SmoothBody<false, false>(l, first, sweeps, x, b, extras);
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
  double norm_a = 0;  // Gershgorin bound of ||A||_2 on the fine level: 2 max diag

  /// Conductances of every level and the coarsest factor for `system` (same grid as the
  /// levels). Throws NumericalError if the system is singular.
  void Fill(const FaceSystem& system, double coarse_scale);

  /// x = B b on level `l` (B: one symmetric cycle from a zero guess). With `dot`, also
  /// *dot = dot_with . x (per lane, dot_with in double at cell 0), fused into the last sweep.
  void Cycle(size_t l, const float* b, float* x, const double* dot_with = nullptr,
             Lanes* dot = nullptr);
  void SolveCoarsest(const float* b, float* x);
};

void MultigridSolver::Hierarchy::SolveCoarsest(const float* b, float* x) {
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
    for (int w = 0; w < W; ++w) {
      x[o + c * W + w] = row < 0 ? 0.0f : static_cast<float>(coarse_rhs(row, w));
    }
  }
}

void MultigridSolver::Hierarchy::Cycle(size_t li, const float* b, float* x,
                                       const double* dot_with, Lanes* dot) {
  Level& l = levels[li];
  if (li + 1 == levels.size()) {
    SolveCoarsest(b, x);
    if (dot) *dot = DotBody(l.n, dot_with, x + l.Offset());
    return;
  }
  Level& c = levels[li + 1];
  const int visits = li > 0 && w_cycle ? 2 : 1;
  for (int visit = 0; visit < visits; ++visit) {
    // Red then black, from x = 0 on the first visit; then the residual to the coarse level.
    SmoothExtras pre;
    pre.restrict_to = &c;
    Smooth(l, 0, sweeps, visit == 0, x, b, pre);
    Cycle(li + 1, c.b.data(), c.x.data());
    // x += P x_c, then black then red (the mirror image: a symmetric cycle).
    SmoothExtras post;
    post.coarse = &c;
    if (visit == visits - 1 && dot) {
      post.dot_with = dot_with;
      post.dot = dot;
    }
    Smooth(l, 1, sweeps, false, x, b, post);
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
  // Per cell of a level, in doubles: 4 double operator arrays, 5 single-precision cycle
  // arrays, the parent index, and 2 single-precision block vectors of W lanes. The fine level
  // adds 5 double PCG block vectors and a column. Coarse levels hold 1/7 (3D) or 1/3 (2D) of
  // the fine cells in all; the coarsest dense factor is at most kMultigridCoarsestCells^2.
  const double level = 4 + 2.5 + 0.5 + 1.0 * W;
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
  norm_a = 2 * *std::max_element(levels[0].diag.begin(), levels[0].diag.end());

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
  ready_ = false;
  h->Fill(system, options_.coarse_scale);
  const size_t block = h->levels[0].BlockSize();
  for (std::vector<double>* v : {&h->x, &h->r, &h->p, &h->q, &h->b}) v->assign(block, 0.0);
  h->column.assign(static_cast<size_t>(n), 0.0);
  hierarchy_ = std::move(h);
  ready_ = true;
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
  // Rebuilding every level is O(cells) (~2.5 ms at 150k cells), simpler than tracking the
  // aggregates a change touches; the hint is only checked. Until Fill succeeds the
  // hierarchy is half-built, so Solve refuses to run.
  ready_ = false;
  hierarchy_->Fill(system, options_.coarse_scale);
  ready_ = true;
  newly_active_.clear();
  for (long c = 0; c < n; ++c)
    if (system.active[c] && !active_[c]) newly_active_.push_back(static_cast<int>(c));
  active_ = system.active;
  stats_.updates += 1;
  stats_.update_seconds += SecondsSince(start);
}

void MultigridSolver::Solve(const Eigen::MatrixXd& b, Eigen::MatrixXd* x) {
  if (hierarchy_ && !ready_) {
    throw NumericalError(
        "MultigridSolver: the last Setup or Update failed (see its error); nothing to solve "
        "until a valid system is set up");
  }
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
    const Lanes r_norm = Residual(f, h.x.data(), h.b.data(), h.r.data());
    Lanes rz_old{}, alpha{}, beta{}, live{};
    std::array<int, W> its{};
    std::array<bool, W> done{}, failed{};
    for (int w = 0; w < W; ++w) {
      b_norm[w] = std::sqrt(b_norm[w]);
      done[w] = w >= lanes || b_norm[w] == 0 || std::sqrt(r_norm[w]) <= tol * b_norm[w];
    }
    float* z = h.levels[0].x.data();
    float* cycle_b = h.levels[0].b.data();
    Round(h.r.size(), h.r.data(), cycle_b);
    Lanes pending{};  // x += pending p is deferred into the next pass over p
    for (int it = 0; it < options_.max_iterations; ++it) {
      if (std::all_of(done.begin(), done.end(), [](bool d) { return d; })) break;
      Lanes rz{};
      h.Cycle(0, cycle_b, z, h.r.data() + o, &rz);
      for (int w = 0; w < W; ++w) {
        live[w] = done[w] ? 0.0 : 1.0;
        beta[w] = its[w] == 0 || done[w] ? 0.0 : rz[w] / rz_old[w];
      }
      NewDirection(n, z + o, beta, live, pending, h.p.data() + o, h.x.data() + o);
      const Lanes pq = Apply(f, h.p.data(), h.q.data());
      for (int w = 0; w < W; ++w) {
        // rz <= 0 or pq <= 0: the preconditioner or A is not positive definite (breakdown).
        if (!done[w] && !(rz[w] > 0 && pq[w] > 0 && std::isfinite(rz[w] / pq[w]))) {
          done[w] = failed[w] = true;
        }
        alpha[w] = done[w] ? 0.0 : rz[w] / pq[w];
      }
      const Lanes r2 = Step(n, alpha, h.q.data() + o, h.r.data() + o, cycle_b + o);
      pending = alpha;
      for (int w = 0; w < W; ++w) {
        if (done[w]) continue;
        rz_old[w] = rz[w];
        ++its[w];
        done[w] = std::sqrt(r2[w]) <= tol * b_norm[w];
      }
    }
    AddScaled(n, pending, h.p.data() + o, h.x.data() + o);

    // The true residual of every lane, then unpack the converged ones.
    const Lanes true_r = Residual(f, h.x.data(), h.b.data(), h.r.data());
    const Lanes x_norm2 = DotBody(n, h.x.data() + o, h.x.data() + o);
    for (int w = 0; w < lanes; ++w) {
      const Eigen::Index col = col0 + w;
      iterations_total += its[w];
      last_iterations_ = its[w];
      if (b_norm[w] == 0) {  // A is SPD: the unique solution is 0, whatever the guess
        x->col(col).setZero();
        stats_.final_relative_residual = 0;
        stats_.solves += 1;
        continue;
      }
      const double rel = std::sqrt(true_r[w]) / b_norm[w];
      // Accepted: within kTrueResidualSlack of the tolerance, or at the rounding floor of
      // double precision (backward error: ||r|| <= c eps (||A|| ||x|| + ||b||)), which very
      // high conductor contrasts put above the tolerance; a direct solve does no better there.
      const double floor = kRoundingFloorFactor * std::numeric_limits<double>::epsilon() *
                           (h.norm_a * std::sqrt(x_norm2[w]) + b_norm[w]) / b_norm[w];
      const bool ok =
          !failed[w] && std::isfinite(rel) &&
          rel <= std::max({kTrueResidualSlack * tol, kTrueResidualFloor, floor});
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
