#pragma once
/// Template body of the lane kernel, included by the baseline and AVX2 translation units.

#include <algorithm>
#include <cmath>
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
  double* __restrict sum = L.sum.data();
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
    for (int l = 0; l < n; ++l) {
      double* dst = rec.out + static_cast<int64_t>(l) * rec.record + flushed;
      for (int c = 0; c < buffered; ++c) dst[c] = buffer[static_cast<size_t>(c) * n + l];
    }
    flushed += buffered;
    buffered = 0;
  };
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
    // Coupling sum from x_n before any update (synchronous), in device order.
    if (kCoupled) {
      for (int l = 0; l < n; ++l) sum[l] = g[l] * x[l];
      for (int j = 1; j < m; ++j) {
        const double* gj = g + static_cast<int64_t>(j) * n;
        const double* xj = x + static_cast<int64_t>(j) * n;
        for (int l = 0; l < n; ++l) sum[l] += gj[l] * xj[l];
      }
    }
    // Bound check as pure double reductions (cheap in SIMD): the largest |x'| catches values
    // beyond the threshold and +-inf; the sum of x' * 0 is NaN iff some x' is inf or NaN.
    double max_abs_s = 0.0, nan_probe_s = 0.0;
    for (int j = 0; j < m; ++j) {
      const int64_t o = static_cast<int64_t>(j) * n;
#pragma omp simd reduction(max : max_abs_s) reduction(+ : nan_probe_s)
      for (int l = 0; l < n; ++l) {
        const int64_t q = o + l;
        const double xq = x[q];
        double v = EvalMap(kMap, alpha[q], xq);
        if (kCoupled) v += (kSelf || m == 1) ? sum[l] : sum[l] - g[q] * xq;
        else v += 0.0;  // the uncoupled Step adds a 0.0 coupling term too
        if (kDelay) {
          v += k3[l] * p1[q];
          v += k4[l] * p2[q];
          p2[q] = p1[q];
          p1[q] = xq;
        }
        x[q] = v;
        max_abs_s = std::max(max_abs_s, std::fabs(v));
        nan_probe_s += v * 0.0;
      }
    }
    double worst = max_abs_s, probe = nan_probe_s;
    if (!(worst <= thr) || !(probe == 0.0)) {
      for (int l = 0; l < n; ++l) {
        bool ok = true;
        for (int j = 0; j < m; ++j) ok = ok && std::fabs(x[static_cast<int64_t>(j) * n + l]) <= thr;
        if (!ok && L.diverged[static_cast<size_t>(l)] < 0) L.diverged[static_cast<size_t>(l)] = step + 1;
        if (L.diverged[static_cast<size_t>(l)] >= 0) {
          // Frozen at 0, a fixed point of every map: stays finite; never reported.
          for (int j = 0; j < m; ++j) {
            const int64_t q = static_cast<int64_t>(j) * n + l;
            x[q] = p1[q] = p2[q] = 0.0;
          }
        }
      }
    }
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
