#include "tests/field/internal/neumann_box_green.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace shoal::field::testing {

namespace {
constexpr double kPi = std::numbers::pi;

// 1D Green's function of -g'' + k^2 g = delta(x - s) on [0, L], g' = 0 at both ends:
// cosh(k x<) cosh(k (L - x>)) / (k sinh(k L)), written with decaying exponentials.
double Line1D(double k, double L, double x, double s) {
  const double lo = std::min(x, s), hi = std::max(x, s);
  const double num = std::exp(-k * (hi - lo)) + std::exp(-k * (hi + lo)) +
                     std::exp(-k * (2 * L - hi - lo)) + std::exp(-k * (2 * L - hi + lo));
  return num / (2 * k * (1 - std::exp(-2 * k * L)));
}
}  // namespace

double NeumannBoxGreen(const Eigen::Vector3d& size,
                       double sigma,
                       const Eigen::Vector3d& x,
                       const Eigen::Vector3d& xs,
                       int line_axis) {
  int a = line_axis;
  if (a < 0) (x - xs).cwiseAbs().maxCoeff(&a);
  const int b = (a + 1) % 3, c = (a + 2) % 3;
  const double dist = std::abs(x[a] - xs[a]);
  if (dist < 1e-6) throw std::invalid_argument("NeumannBoxGreen: points too close on line axis");
  const double La = size[a], Lb = size[b], Lc = size[c];
  // Mode (0, 0): -g'' = delta - 1/La, g = -max(x, s) + (x^2 + s^2) / (2 La) + La / 3, the
  // constant making its mean zero, so G has zero mean over the box whatever the line axis
  // (the expansions then agree exactly, not only up to a constant).
  double sum =
      (-std::max(x[a], xs[a]) + (x[a] * x[a] + xs[a] * xs[a]) / (2 * La) + La / 3) / (Lb * Lc);
  // Modes with k = pi sqrt((m/Lb)^2 + (n/Lc)^2) > 0; exp(-k dist) < 1e-16 beyond k_max.
  const double k_max = 37.0 / dist;
  const int m_max = static_cast<int>(k_max * Lb / kPi) + 1;
  const int n_max = static_cast<int>(k_max * Lc / kPi) + 1;
  for (int m = 0; m <= m_max; ++m) {
    const double km = m * kPi / Lb;
    const double cm = std::cos(km * x[b]) * std::cos(km * xs[b]) * (m == 0 ? 1.0 : 2.0);
    for (int n = (m == 0 ? 1 : 0); n <= n_max; ++n) {
      const double kn = n * kPi / Lc;
      const double k = std::hypot(km, kn);
      if (k > k_max) break;
      const double cn = std::cos(kn * x[c]) * std::cos(kn * xs[c]) * (n == 0 ? 1.0 : 2.0);
      sum += cm * cn / (Lb * Lc) * Line1D(k, La, x[a], xs[a]);
    }
  }
  return sum / sigma;
}

double NeumannBoxTransfer(const Eigen::Vector3d& size,
                          double sigma,
                          const Eigen::Vector3d& e_plus,
                          const Eigen::Vector3d& e_minus,
                          const Eigen::Vector3d& r_plus,
                          const Eigen::Vector3d& r_minus) {
  return NeumannBoxGreen(size, sigma, r_plus, e_plus) -
         NeumannBoxGreen(size, sigma, r_plus, e_minus) -
         NeumannBoxGreen(size, sigma, r_minus, e_plus) +
         NeumannBoxGreen(size, sigma, r_minus, e_minus);
}

double NeumannSheetGreen(const Eigen::Vector2d& size,
                         double sigma,
                         double depth,
                         const Eigen::Vector3d& x,
                         const Eigen::Vector3d& xs,
                         int line_axis) {
  int a = line_axis;
  if (a < 0) a = std::abs(x[0] - xs[0]) >= std::abs(x[1] - xs[1]) ? 0 : 1;
  const int b = 1 - a;
  const double dist = std::abs(x[a] - xs[a]);
  if (dist < 1e-6) throw std::invalid_argument("NeumannSheetGreen: points too close on line axis");
  const double La = size[a], Lb = size[b];
  double sum = (-std::max(x[a], xs[a]) + (x[a] * x[a] + xs[a] * xs[a]) / (2 * La) + La / 3) / Lb;
  const int m_max = static_cast<int>(37.0 / dist * Lb / kPi) + 1;
  for (int m = 1; m <= m_max; ++m) {
    const double k = m * kPi / Lb;
    sum += 2 * std::cos(k * x[b]) * std::cos(k * xs[b]) / Lb * Line1D(k, La, x[a], xs[a]);
  }
  return sum / (sigma * depth);
}

}  // namespace shoal::field::testing
