#pragma once
/// Stationary states of the single maps (Sec. II) and their linear stability.
///
/// Transformed map: x = 0 (multiplier 2 - alpha, stable for alpha in (1, 3)) and
/// x = -(alpha-1)/alpha (multiplier alpha, stable for alpha in (-1, 1)). Logistic map: 0 and
/// (alpha-1)/alpha. Stray-alpha map: 0 and (2 alpha - alpha^2 - 1)/alpha^2.

#include <vector>

#include "oscillators/map.h"

namespace shoal::osc {

/// A fixed point of a 1D map with its multiplier f'(x).
struct MapStationaryState {
  double x = 0.0;
  double multiplier = 0.0;  ///< f'(x)
  bool stable = false;      ///< |f'(x)| < 1
};

/// Both fixed points of `kind` at alpha (one if they coincide). Throws shoal::InputError
/// when alpha = 0 or is not finite.
std::vector<MapStationaryState> MapStationaryStates(MapKind kind, double alpha);

/// Period-2 points {p, f(p)} of `kind` at alpha found by solving f(f(x)) = x (the quadratic
/// left after dividing out the fixed points), with the multiplier f'(p) f'(f(p)) of the
/// 2-cycle. Empty when the 2-cycle is not real (e.g. transformed/logistic alpha < 3).
struct MapPeriodTwo {
  double high = 0.0;        ///< the larger point
  double low = 0.0;         ///< the smaller point
  double multiplier = 0.0;  ///< f'(high) f'(low)
  bool stable = false;      ///< |multiplier| < 1
};
/// Period-2 orbit (std::vector of size 0 or 1). Throws shoal::InputError on bad alpha.
std::vector<MapPeriodTwo> MapPeriodTwoOrbit(MapKind kind, double alpha);

}  // namespace shoal::osc
