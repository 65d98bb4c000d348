#pragma once
/// Outcome of iterating a map or network: finished, or diverged at a given step.

#include <cstdint>
#include <string_view>

namespace shoal::osc {

/// Whether an iteration stayed bounded.
enum class RunStatus {
  kOk,        ///< every state stayed finite and within the divergence threshold
  kDiverged,  ///< some |x| exceeded the threshold (or became non-finite) at `diverged_step`
};

/// "ok" / "diverged".
std::string_view ToString(RunStatus status);

/// A status plus the step at which divergence was detected (-1 when kOk).
struct RunOutcome {
  RunStatus status = RunStatus::kOk;
  int64_t diverged_step = -1;  ///< index n of the first state x_n that left the bound
  bool ok() const { return status == RunStatus::kOk; }
};

/// Default bound on |x| beyond which an orbit is reported as diverged. Bounded orbits of the
/// transformed map live in [-(alpha-1)/alpha - 1, 1] for alpha in (0, 4]; 1e3 is far outside
/// and still far from overflow in x^2.
inline constexpr double kDefaultDivergenceThreshold = 1e3;

}  // namespace shoal::osc
