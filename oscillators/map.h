#pragma once
/// The paper's one-dimensional maps (Sec. II).
///
/// - kTransformed: f(x) = x (2 - alpha x - alpha)            (eq:transformedSystem)
/// - kLogistic:    f(y) = alpha y (1 - y)                    (the plain logistic map)
/// - kStrayAlpha:  f(x) = alpha x (2 - alpha x - alpha)      (the form printed in
///                 eq:coupledSystemDF, with the stray factor alpha; see delayed.h)
///
/// The transformed map is conjugate to the logistic map: y = x + (alpha - 1)/alpha maps orbits
/// of kTransformed onto orbits of kLogistic (the stationary state (alpha-1)/alpha of the
/// logistic map moves to 0).

#include <string_view>

namespace shoal::osc {

/// Which local map a device iterates.
enum class MapKind { kTransformed, kLogistic, kStrayAlpha };

/// "transformed" / "logistic" / "stray-alpha".
std::string_view ToString(MapKind kind);
/// Inverse of ToString; throws shoal::InputError naming the value and the allowed names.
MapKind ParseMapKind(std::string_view name);

/// f(x, alpha) of the given kind (inline: used in every hot loop).
inline double EvalMap(MapKind kind, double alpha, double x) {
  switch (kind) {
    case MapKind::kTransformed:
      return x * (2.0 - alpha * x - alpha);
    case MapKind::kLogistic:
      return alpha * x * (1.0 - x);
    case MapKind::kStrayAlpha:
      return alpha * x * (2.0 - alpha * x - alpha);
  }
  return 0.0;
}

/// df/dx at x.
inline double MapDerivative(MapKind kind, double alpha, double x) {
  switch (kind) {
    case MapKind::kTransformed:
      return 2.0 - 2.0 * alpha * x - alpha;
    case MapKind::kLogistic:
      return alpha * (1.0 - 2.0 * x);
    case MapKind::kStrayAlpha:
      return alpha * (2.0 - 2.0 * alpha * x - alpha);
  }
  return 0.0;
}

/// Shift of the conjugacy, (alpha - 1)/alpha. alpha must be non-zero.
double ConjugacyShift(double alpha);
/// Logistic-map value y for a transformed-map value x: y = x + (alpha - 1)/alpha.
double TransformedToLogistic(double alpha, double x);
/// Transformed-map value x for a logistic-map value y: x = y - (alpha - 1)/alpha.
double LogisticToTransformed(double alpha, double y);

}  // namespace shoal::osc
