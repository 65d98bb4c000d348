#pragma once
/// Every local map is f(x) = A x^2 + B x (no constant term); its coefficients.

#include "oscillators/map.h"

namespace shoal::osc::internal {

struct Quadratic {
  double a = 0.0;  // coefficient of x^2
  double b = 0.0;  // coefficient of x
};

inline Quadratic QuadraticOf(MapKind kind, double alpha) {
  switch (kind) {
    case MapKind::kTransformed:  // x(2 - alpha x - alpha)
      return {-alpha, 2.0 - alpha};
    case MapKind::kLogistic:  // alpha x (1 - x)
      return {-alpha, alpha};
    case MapKind::kStrayAlpha:  // alpha x (2 - alpha x - alpha)
      return {-alpha * alpha, alpha * (2.0 - alpha)};
  }
  return {};
}

}  // namespace shoal::osc::internal
