#pragma once
/// Random per-dipole coupling gains of eq:couplingTermRandom: g^j = e - Random(), where Random()
/// is uniform in [0, spread) (paper: spread = 3e-3), so every g^j lies in (e - spread, e].

#include <cstdint>
#include <vector>

namespace shoal::osc {

/// The paper's spread of Random() in eq:couplingTermRandom.
inline constexpr double kPaperGainSpread = 3e-3;

/// m gains g^j = e - U[0, spread), drawn from shoal::Rng(seed) in device order.
/// Throws shoal::InputError if m < 1, spread < 0 or a value is not finite.
std::vector<double> RandomGains(int m, double e, double spread, uint64_t seed);

}  // namespace shoal::osc
