#include "field/internal/exp_integral.h"

#include <cmath>

namespace shoal::field::internal {

double ExpIntE1(double x) {
  if (x <= 1.0) return -kEulerGamma - std::log(x) + ExpIntEin(x);
  constexpr double kTiny = 1e-300;
  double b = x + 1, c = 1 / kTiny, d = 1 / b, h = d;
  for (int i = 1; i < 200; ++i) {
    const double a = -static_cast<double>(i) * i;
    b += 2;
    d = 1 / (a * d + b);
    c = b + a / c;
    const double del = c * d;
    h *= del;
    if (std::abs(del - 1) < 1e-17) break;
  }
  return h * std::exp(-x);
}

double ExpIntEin(double x) {
  if (x > 4.0) return ExpIntE1(x) + std::log(x) + kEulerGamma;
  // Ein(x) = sum_{k>=1} (-1)^(k+1) x^k / (k k!); at x = 4 the largest term is ~3.
  double sum = 0, term = 1;
  for (int k = 1; k < 80; ++k) {
    term *= -x / k;
    const double add = -term / k;
    sum += add;
    if (std::abs(add) < 1e-18 * std::abs(sum)) break;
  }
  return sum;
}

}  // namespace shoal::field::internal
