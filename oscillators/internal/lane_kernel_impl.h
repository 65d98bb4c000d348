#pragma once
/// Template body of the lane kernel, included by the baseline and AVX2 translation units.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "oscillators/internal/lane_kernel.h"

namespace shoal::osc::internal {
namespace LANE_KERNEL_NS {

// The vector helpers below are always inlined within the including translation unit (one of
// lane_kernel_{baseline,avx2}.cc, with a namespace of its own), so GCC's note that 32-byte
// vector arguments change the ABI without AVX (the baseline build) does not apply; it is
// reported at the end of the unit, hence disabled for the rest of it.
#pragma GCC diagnostic ignored "-Wpsabi"

// kGroup doubles as one GCC vector (split into AVX2 or SSE2 registers by the compiler); every
// operation is the element-wise IEEE double operation.
typedef double V __attribute__((vector_size(kGroup * sizeof(double))));
typedef int64_t M __attribute__((vector_size(kGroup * sizeof(int64_t))));
static_assert(kGroup == 4, "the recording flush transposes 4 x 4 tiles of V");

[[gnu::always_inline]] inline V Load(const double* p) {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline void Store(double* p, V v) { std::memcpy(p, &v, sizeof v); }
[[gnu::always_inline]] inline V Splat(double a) {
  V v;
  for (int w = 0; w < kGroup; ++w) v[w] = a;
  return v;
}
[[gnu::always_inline]] inline V Abs(V v) {
  M bits;
  std::memcpy(&bits, &v, sizeof v);
  bits &= INT64_MAX;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}
// mask ? a : b element-wise, as bit operations (GCC scalarises a vector ?: on doubles).
[[gnu::always_inline]] inline V Select(M mask, V a, V b) {
  M ia, ib;
  std::memcpy(&ia, &a, sizeof a);
  std::memcpy(&ib, &b, sizeof b);
  const M r = (mask & ia) | (~mask & ib);
  V v;
  std::memcpy(&v, &r, sizeof v);
  return v;
}
// EvalMap (map.h) on vectors, the same expressions in the same order.
template <MapKind kMap>
[[gnu::always_inline]] inline V MapOf(V alpha, V x) {
  if constexpr (kMap == MapKind::kTransformed) return x * (2.0 - alpha * x - alpha);
  if constexpr (kMap == MapKind::kLogistic) return alpha * x * (1.0 - x);
  if constexpr (kMap == MapKind::kStrayAlpha) return alpha * x * (2.0 - alpha * x - alpha);
}

template <MapKind kMap, bool kSelf, bool kDelay, bool kCoupled>
void Run(Lanes& L, const LaneRecord& rec) {
  const int n = L.n, m = L.m;
  double* __restrict x = L.x.data();
  double* __restrict p1 = L.p1.data();
  double* __restrict p2 = L.p2.data();
  const double* __restrict g = L.g.data();
  const double* __restrict alpha = L.alpha.data();
  const double* __restrict k3 = L.k3.data();
  const double* __restrict k4 = L.k4.data();
  const double thr = rec.threshold;
  const V thr_v = Splat(thr);
  const int64_t last = rec.transient + rec.record - 1;
  // Recorded states go through a [step][lane] buffer (contiguous per step) and are written out
  // lane by lane every kChunk steps: direct strided writes would touch one page per lane.
  constexpr int kChunk = 32;
  std::vector<double> buffer(static_cast<size_t>(kChunk) * static_cast<size_t>(n));
  int buffered = 0;
  int64_t flushed = 0;  // recorded states already written
  auto flush = [&] {
    // 4 x 4 tiles transposed in registers (4 row loads, 8 shuffles, 4 lane stores); the lane
    // and step remainders element by element.
    const int used = L.used;
    const int lanes4 = used / 4 * 4, steps4 = buffered / 4 * 4;
    for (int l0 = 0; l0 < lanes4; l0 += 4) {
      double* dst = rec.out + static_cast<int64_t>(l0) * rec.record + flushed;
      for (int c = 0; c < steps4; c += 4) {
        const double* src = buffer.data() + static_cast<size_t>(c) * n + l0;
        const V r0 = Load(src), r1 = Load(src + n), r2 = Load(src + 2 * n), r3 = Load(src + 3 * n);
        const V t0 = __builtin_shuffle(r0, r1, M{0, 4, 2, 6});
        const V t1 = __builtin_shuffle(r0, r1, M{1, 5, 3, 7});
        const V t2 = __builtin_shuffle(r2, r3, M{0, 4, 2, 6});
        const V t3 = __builtin_shuffle(r2, r3, M{1, 5, 3, 7});
        Store(dst + c, __builtin_shuffle(t0, t2, M{0, 1, 4, 5}));
        Store(dst + rec.record + c, __builtin_shuffle(t1, t3, M{0, 1, 4, 5}));
        Store(dst + 2 * rec.record + c, __builtin_shuffle(t0, t2, M{2, 3, 6, 7}));
        Store(dst + 3 * rec.record + c, __builtin_shuffle(t1, t3, M{2, 3, 6, 7}));
      }
    }
    for (int l = 0; l < used; ++l) {
      double* dst = rec.out + static_cast<int64_t>(l) * rec.record + flushed;
      for (int c = l < lanes4 ? steps4 : 0; c < buffered; ++c) {
        dst[c] = buffer[static_cast<size_t>(c) * n + l];
      }
    }
    flushed += buffered;
    buffered = 0;
  };
  // First step at which some |x^j| of a lane exceeded the threshold or was NaN (+inf while
  // bounded), tracked branch-free per lane: lanes are independent items, so a diverged lane may
  // keep iterating (to inf/NaN) without affecting the others; its samples are discarded.
  constexpr double kNever = std::numeric_limits<double>::infinity();
  std::vector<double> first_bad(static_cast<size_t>(n), kNever);
  double* __restrict bad = first_bad.data();
  for (int64_t step = 0;; ++step) {
    if (step >= rec.transient) {  // record x_step of the chosen device
      const double* xd = x + static_cast<int64_t>(rec.device) * n;
      double* row = buffer.data() + static_cast<size_t>(buffered) * n;
      for (int l = 0; l < n; ++l) row[l] = xd[l];
      if (++buffered == kChunk) flush();
    }
    if (step == last) {
      flush();
      break;
    }
    // Groups of kGroup lanes (n is a multiple of kLaneMultiple) as GCC vectors (element-wise IEEE double
    // operations, no contraction: the same rounding as the scalar Step): per group, the
    // coupling sum from x_n in device order (synchronous: before any update of that lane), then
    // every device's update, with the sum and the bound flags in registers.
    const V step1 = Splat(static_cast<double>(step + 1));
    constexpr int kU = kLaneMultiple / kGroup;  // independent groups interleaved (latency)
    for (int l0 = 0; l0 < n; l0 += kLaneMultiple) {
      V s[kU];
      M bad_now[kU];
      for (int u = 0; u < kU; ++u) {
        s[u] = Splat(0.0);
        bad_now[u] = M{} & 0;  // all false
      }
      if constexpr (kCoupled) {
        for (int u = 0; u < kU; ++u) s[u] = Load(g + l0 + u * kGroup) * Load(x + l0 + u * kGroup);
        for (int j = 1; j < m; ++j) {
          const int64_t o = static_cast<int64_t>(j) * n + l0;
          for (int u = 0; u < kU; ++u) {
            s[u] += Load(g + o + u * kGroup) * Load(x + o + u * kGroup);
          }
        }
      }
      for (int j = 0; j < m; ++j) {
        for (int u = 0; u < kU; ++u) {
          const int64_t o = static_cast<int64_t>(j) * n + l0 + u * kGroup;
          const V xq = Load(x + o);
          V v = MapOf<kMap>(Load(alpha + o), xq);
          if constexpr (kCoupled) {
            v += (kSelf || m == 1) ? s[u] : s[u] - Load(g + o) * xq;
          } else {
            v += Splat(0.0);  // the uncoupled Step adds a 0.0 coupling term too
          }
          if constexpr (kDelay) {
            const V q1 = Load(p1 + o);
            v += Load(k3 + l0 + u * kGroup) * q1;
            v += Load(k4 + l0 + u * kGroup) * Load(p2 + o);
            Store(p2 + o, q1);
            Store(p1 + o, xq);
          }
          Store(x + o, v);
          // !(|v| <= thr) is true for |v| > thr, +-inf and NaN.
          bad_now[u] |= ~(Abs(v) <= thr_v);
        }
      }
      // The min keeps the first bad step.
      for (int u = 0; u < kU; ++u) {
        const V prev = Load(bad + l0 + u * kGroup);
        Store(bad + l0 + u * kGroup, Select(bad_now[u] & (step1 < prev), step1, prev));
      }
    }
  }
  for (int l = 0; l < L.used; ++l) {
    if (bad[l] != kNever) L.diverged[static_cast<size_t>(l)] = static_cast<int64_t>(bad[l]);
  }
}

template <MapKind kMap>
void Dispatch(bool self, bool delay, bool coupled, Lanes& L, const LaneRecord& rec) {
  if (coupled) {
    if (self) {
      delay ? Run<kMap, true, true, true>(L, rec) : Run<kMap, true, false, true>(L, rec);
    } else {
      delay ? Run<kMap, false, true, true>(L, rec) : Run<kMap, false, false, true>(L, rec);
    }
  } else {
    delay ? Run<kMap, true, true, false>(L, rec) : Run<kMap, true, false, false>(L, rec);
  }
}

inline void RunAll(MapKind map, bool self, bool delay, bool coupled, Lanes& L,
                   const LaneRecord& rec) {
  switch (map) {
    case MapKind::kTransformed:
      return Dispatch<MapKind::kTransformed>(self, delay, coupled, L, rec);
    case MapKind::kLogistic:
      return Dispatch<MapKind::kLogistic>(self, delay, coupled, L, rec);
    case MapKind::kStrayAlpha:
      return Dispatch<MapKind::kStrayAlpha>(self, delay, coupled, L, rec);
  }
}

}  // namespace LANE_KERNEL_NS
}  // namespace shoal::osc::internal
