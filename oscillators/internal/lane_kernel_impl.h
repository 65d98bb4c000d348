#pragma once
/// Template body of the lane kernel, included by the baseline and AVX2 translation units.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "oscillators/internal/lane_kernel.h"

namespace shoal::osc::internal {
namespace LANE_KERNEL_NS {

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
  const int64_t last = rec.transient + rec.record - 1;
  // Recorded states go through a [step][lane] buffer (contiguous per step) and are written out
  // lane by lane every kChunk steps: direct strided writes would touch one page per lane.
  constexpr int kChunk = 32;
  std::vector<double> buffer(static_cast<size_t>(kChunk) * static_cast<size_t>(n));
  int buffered = 0;
  int64_t flushed = 0;  // recorded states already written
  auto flush = [&] {
    // 8 x 8 tiles: contiguous reads from the buffer and contiguous writes per lane (a plain
    // lane-by-lane transpose reads with a stride of n doubles and stalls on every load).
    constexpr int kTile = 8;
    for (int l0 = 0; l0 < L.used; l0 += kTile) {
      const int l1 = std::min(L.used, l0 + kTile);
      for (int c0 = 0; c0 < buffered; c0 += kTile) {
        const int c1 = std::min(buffered, c0 + kTile);
        for (int l = l0; l < l1; ++l) {
          double* dst = rec.out + static_cast<int64_t>(l) * rec.record + flushed;
          for (int c = c0; c < c1; ++c) dst[c] = buffer[static_cast<size_t>(c) * n + l];
        }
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
    // Groups of kGroup lanes (n is a multiple of it): per group, the coupling sum from x_n in
    // device order (synchronous: before any update of that lane), then every device's update,
    // with the sum and the bound flag in registers rather than memory.
    const double step1 = static_cast<double>(step + 1);
    for (int l0 = 0; l0 < n; l0 += kGroup) {
      double s[kGroup], ok[kGroup];
      if constexpr (kCoupled) {
        for (int w = 0; w < kGroup; ++w) s[w] = g[l0 + w] * x[l0 + w];
        for (int j = 1; j < m; ++j) {
          const double* gj = g + static_cast<int64_t>(j) * n + l0;
          const double* xj = x + static_cast<int64_t>(j) * n + l0;
          for (int w = 0; w < kGroup; ++w) s[w] += gj[w] * xj[w];
        }
      }
      for (int w = 0; w < kGroup; ++w) ok[w] = 1.0;
      for (int j = 0; j < m; ++j) {
        const int64_t o = static_cast<int64_t>(j) * n + l0;
        for (int w = 0; w < kGroup; ++w) {
          const int64_t q = o + w;
          const double xq = x[q];
          double v = EvalMap(kMap, alpha[q], xq);
          if constexpr (kCoupled) {
            v += (kSelf || m == 1) ? s[w] : s[w] - g[q] * xq;
          } else {
            v += 0.0;  // the uncoupled Step adds a 0.0 coupling term too
          }
          if constexpr (kDelay) {
            v += k3[l0 + w] * p1[q];
            v += k4[l0 + w] * p2[q];
            p2[q] = p1[q];
            p1[q] = xq;
          }
          x[q] = v;
          // !(|v| <= thr) is true for |v| > thr, +-inf and NaN.
          ok[w] = std::fabs(v) <= thr ? ok[w] : 0.0;
        }
      }
      // The min keeps the first bad step.
      for (int w = 0; w < kGroup; ++w) {
        bad[l0 + w] = ok[w] != 0.0 ? bad[l0 + w] : std::min(bad[l0 + w], step1);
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
