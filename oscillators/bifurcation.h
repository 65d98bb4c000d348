#pragma once
/// Bifurcation (orbit) diagrams over any sweep parameter, OpenMP-parallel.
///
/// For each of `num_values` parameter values v_k (linear from `from` to `to`, inclusive) and
/// each of `attempts` attempts, a network is built from `base` with the parameter set
/// (sweep.h), each device starts at a random x0 ~ U[x0_lo, x0_hi) (x0_lo == x0_hi: fixed), the
/// orbit runs `transient` steps and then the next `record` states of device `device` are kept.
/// Every (value, attempt) item draws its initial conditions, random gains and random update
/// order from Rng(StreamSeed(seed, {k, attempt, stream})), so the result is bitwise identical
/// for any thread count and schedule. Random gains (kE, or base.random_gains) are redrawn per
/// item.
///
/// A diverged item has status kDiverged with its step; its samples are 0 and must be skipped
/// (never NaN). Items are classified from their recorded samples (period.h, no exponent).
///
/// Hot path: single-device maps (any coupling reduces to c x; k3/k4 delays allowed) and
/// synchronous uncoupled or per-dipole networks, all without mirror, run a lane-batched kernel
/// (internal/lane_kernel.h: blocks of up to 128 items, fewer for large m so that a block stays
/// in L2, advanced together branch-free, allocation-free per step, AVX2 when the CPU has it;
/// the first diverged step is tracked per lane) that rounds exactly like network.h's
/// Step; everything else (mirror, matrix/neighbour networks, asynchronous order) runs Step.
/// Blocks are a fixed partition of the items, so results do not depend on the thread count.

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "oscillators/network.h"
#include "oscillators/period.h"
#include "oscillators/sweep.h"

namespace shoal::osc {

/// What to sweep and how.
struct BifurcationSpec {
  NetworkSpec base;                              ///< everything not swept
  SweepParameter parameter = SweepParameter::kAlpha;
  double from = 2.8;                             ///< first value
  double to = 4.0;                               ///< last value (== from allowed if num_values == 1)
  int num_values = 100;                          ///< >= 1
  int attempts = 1;                              ///< random restarts per value, >= 1
  int64_t transient = 1000;                      ///< discarded steps, >= 0
  int record = 100;                              ///< kept steps per item, >= 1
  double x0_lo = 0.0;                            ///< initial conditions U[x0_lo, x0_hi)
  double x0_hi = 0.1;
  uint64_t seed = 1;
  int device = 0;                                ///< recorded device, 0 <= device < m (all m)
  bool classify = true;                          ///< fill BifurcationResult::orbit
  PeriodOptions period;                          ///< tolerances of the classification
  /// Throws shoal::InputError "<where>.<field> = <value>; must be <range>" (also validates the
  /// base spec at the first and last parameter value).
  void Validate(std::string_view where = "bifurcation") const;
};

/// Result, items ordered (value, attempt).
struct BifurcationResult {
  std::vector<double> values;     ///< num_values parameter values
  int attempts = 0;
  int record = 0;
  /// samples[(k * attempts + a) * record + r]: recorded x of `device`, r-th kept step.
  std::vector<double> samples;
  std::vector<RunOutcome> outcome;  ///< per item
  std::vector<OrbitClass> orbit;    ///< per item when classify (without exponent)

  /// Index of item (value k, attempt a).
  size_t item(int k, int a) const { return static_cast<size_t>(k) * attempts + a; }
  /// Sample r of item (k, a).
  double sample(int k, int a, int r) const { return samples[item(k, a) * record + r]; }
  /// The `record` samples of item (k, a), e.g. for PeriodTwoRatio (ratio.h needs record >= 4).
  std::span<const double> series(int k, int a) const {
    return {samples.data() + item(k, a) * record, static_cast<size_t>(record)};
  }
};

/// Computes the diagram (OpenMP over items). Throws shoal::InputError on an invalid spec.
BifurcationResult ComputeBifurcation(const BifurcationSpec& spec);

}  // namespace shoal::osc
