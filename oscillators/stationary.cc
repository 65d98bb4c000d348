#include "oscillators/stationary.h"

#include <cmath>

#include "oscillators/internal/quadratic.h"
#include "oscillators/internal/validate.h"

namespace shoal::osc {

namespace {
void CheckAlpha(double alpha) {
  internal::CheckFinite("stationary", "alpha", alpha);
  if (alpha == 0.0) internal::Fail("stationary", "alpha", "0", "non-zero");
}
MapStationaryState Make(MapKind kind, double alpha, double x) {
  const double mu = MapDerivative(kind, alpha, x);
  return {x, mu, std::fabs(mu) < 1.0};
}
}  // namespace

std::vector<MapStationaryState> MapStationaryStates(MapKind kind, double alpha) {
  CheckAlpha(alpha);
  // x = A x^2 + B x  ->  x = 0 or x = (1 - B) / A.
  const internal::Quadratic q = internal::QuadraticOf(kind, alpha);
  std::vector<MapStationaryState> out{Make(kind, alpha, 0.0)};
  const double x2 = (1.0 - q.b) / q.a;
  if (x2 != 0.0) out.push_back(Make(kind, alpha, x2));
  return out;
}

std::vector<MapPeriodTwo> MapPeriodTwoOrbit(MapKind kind, double alpha) {
  CheckAlpha(alpha);
  // f(f(x)) - x = (f(x) - x) (A^2 x^2 + A (B + 1) x + (B + 1)) for f = A x^2 + B x, so the
  // 2-cycle is x = (-(B + 1) +- sqrt((B + 1)(B - 3))) / (2A).
  const internal::Quadratic q = internal::QuadraticOf(kind, alpha);
  const double disc = (q.b + 1.0) * (q.b - 3.0);
  if (!(disc > 0.0)) return {};
  const double r = std::sqrt(disc);
  const double p1 = (-(q.b + 1.0) + r) / (2.0 * q.a);
  const double p2 = (-(q.b + 1.0) - r) / (2.0 * q.a);
  MapPeriodTwo o;
  o.high = std::max(p1, p2);
  o.low = std::min(p1, p2);
  o.multiplier = MapDerivative(kind, alpha, o.high) * MapDerivative(kind, alpha, o.low);
  o.stable = std::fabs(o.multiplier) < 1.0;
  return {o};
}

}  // namespace shoal::osc
