#pragma once
/// Lane-batched kernel of the bifurcation sweep (bifurcation.cc): `n` independent items
/// ("lanes") of the same size m advanced together, synchronous update, no mirror:
///   x^j' = f_j(x^j) + C + k3 x^j_{n-1} + k4 x^j_{n-2},  C = sum_i g^i x^i (minus g^j x^j
///   without self term); for m = 1, C = g x.
/// The operation order equals network.cc's Step, so results are bitwise identical to it.
/// Compiled twice (baseline and AVX2 without FMA, which rounds identically) and dispatched at
/// run time.

#include <cstdint>
#include <vector>

#include "oscillators/map.h"

namespace shoal::osc::internal {

/// Lanes are advanced in groups of kGroup (one AVX2 vector), kLaneMultiple / kGroup groups
/// interleaved to hide the latency of the coupling sum: Lanes::n must be a multiple of
/// kLaneMultiple.
inline constexpr int kGroup = 4;
inline constexpr int kLaneMultiple = 8;

/// Lane data, layout [device j * n + lane l].
struct Lanes {
  int m = 0;                           // devices per item
  int n = 0;                           // lanes, a multiple of kLaneMultiple (padding: all zero)
  int used = 0;                        // lanes with output (<= n); the rest are padding
  std::vector<double> alpha, g, x, p1, p2;  // m * n
  std::vector<double> k3, k4;               // n
  std::vector<int64_t> diverged;            // n, -1 while bounded
};

/// Where and what to record.
struct LaneRecord {
  int64_t transient = 0;  // steps before the first recorded state
  int record = 1;         // recorded states
  int device = 0;         // recorded device
  double threshold = 1e3;  // divergence bound on |x|
  double* out = nullptr;   // lane l's samples at out[l * record + r], l < Lanes::used
};

/// Runs the lanes for transient + record - 1 steps. `map`, `self` (keep j = i term),
/// `delay` (k3/k4 non-zero in some lane), `coupled` (some g non-zero) select the
/// specialisation.
void RunLanes(MapKind map, bool self, bool delay, bool coupled, Lanes& lanes,
              const LaneRecord& rec);

// The two builds (lane_kernel_baseline.cc, lane_kernel_avx2.cc); RunLanes picks one.
void RunLanesBaseline(MapKind map, bool self, bool delay, bool coupled, Lanes& lanes,
                      const LaneRecord& rec);
void RunLanesAvx2(MapKind map, bool self, bool delay, bool coupled, Lanes& lanes,
                  const LaneRecord& rec);

}  // namespace shoal::osc::internal
