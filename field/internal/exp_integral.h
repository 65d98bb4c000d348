#pragma once
/// Exponential integrals for the 2D Ewald sums (field/box_green.h, field/tank_green.h).

namespace shoal::field::internal {

inline constexpr double kEulerGamma = 0.57721566490153286;

/// E1(x) = int_x^inf exp(-t) / t dt, x > 0: power series below 1, continued fraction
/// (modified Lentz) above (Numerical Recipes 3rd ed., sec. 6.3). Relative accuracy ~1e-16.
double ExpIntE1(double x);

/// Ein(x) = int_0^x (1 - exp(-t)) / t dt = E1(x) + ln x + gamma, x >= 0: the entire part of
/// E1 (power series below 4, E1 above). Absolute accuracy ~1e-15.
double ExpIntEin(double x);

}  // namespace shoal::field::internal
