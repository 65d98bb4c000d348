#include "oscillators/random_gains.h"

#include "common/random.h"
#include "oscillators/internal/validate.h"

namespace shoal::osc {

std::vector<double> RandomGains(int m, double e, double spread, uint64_t seed) {
  internal::CheckIntRange("random_gains", "m", m, 1, 100000000);
  internal::CheckFinite("random_gains", "e", e);
  internal::CheckNonNegative("random_gains", "spread", spread);
  Rng rng(seed);
  std::vector<double> g(static_cast<size_t>(m));
  // eq:couplingTermRandom: g^j = e - Random(), Random() uniform in [0, spread).
  for (double& v : g) v = e - spread * rng.Uniform();
  return g;
}

}  // namespace shoal::osc
