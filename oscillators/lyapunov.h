#pragma once
/// Largest Lyapunov exponent [per step] of the single maps and of networks.
///
/// Single map: lambda = (1/N) sum_n ln|f'(x_n)| after a transient (exact tangent dynamics).
/// Network: Benettin's two-trajectory method on the full state (x_n, x_{n-1}, x_{n-2}, the
/// mirror history): a copy perturbed by `perturbation` in x is advanced with the same update
/// order, the separation is measured and renormalised every step, lambda is the mean log
/// growth. Valid for every update order, delay and mirror setting.

#include <cstdint>
#include <string_view>

#include "oscillators/map.h"
#include "oscillators/network.h"
#include "oscillators/status.h"

namespace shoal::osc {

/// Options of the exponent estimate.
struct LyapunovOptions {
  int64_t transient = 1000;   ///< discarded steps (>= 0)
  int64_t steps = 100000;     ///< averaged steps (>= 1)
  /// Network method: initial separation. 1e-9 keeps the pair in the linear regime (orbits are
  /// O(0.1..1)) while staying ~1e6 above double rounding of x.
  double perturbation = 1e-9;
  /// Throws shoal::InputError naming the field.
  void Validate(std::string_view where = "lyapunov") const;
};

/// An exponent, or divergence at a step (exponent 0 then; never NaN).
struct LyapunovResult {
  double exponent = 0.0;  ///< [1/step]
  RunOutcome outcome;
};

/// Exponent of the 1D map `kind` at alpha from x0. Points with f'(x) = 0 contribute
/// ln(1e-300) instead of -inf.
LyapunovResult MapLyapunov(MapKind kind, double alpha, double x0, const LyapunovOptions& options);

/// Largest exponent of a network orbit starting at `initial`.
LyapunovResult NetworkLyapunov(const NetworkModel& model, const NetworkState& initial,
                               const LyapunovOptions& options);

}  // namespace shoal::osc
