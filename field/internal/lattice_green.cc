#include "field/internal/lattice_green.h"

#include <array>
#include <cmath>
#include <cstdlib>
#include <numbers>

#include "common/error.h"

namespace shoal::field::internal {
namespace {

// 10-point Gauss-Legendre nodes and weights on [-1, 1].
constexpr std::array<double, 5> kNode = {0.1488743389816312, 0.4333953941292472, 0.6794095682990244,
                                         0.8650633666889845, 0.9739065285171717};
constexpr std::array<double, 5> kWeight = {0.2955242247147529, 0.2692667143744893,
                                           0.2190863625159820, 0.1494513491505806,
                                           0.0666713443086881};

template <typename F>
double GaussLegendre(F f, double a, double b) {
  const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
  double sum = 0;
  for (int q = 0; q < 5; ++q) {
    sum += kWeight[q] * (f(mid - half * kNode[q]) + f(mid + half * kNode[q]));
  }
  return sum * half;
}

// exp(-x) I_nu(x) by its large-x asymptotic series (x >= 600: terms shrink fast).
double ScaledBesselAsymptotic(int nu, double x) {
  const double mu = 4.0 * nu * nu;
  double term = 1.0, sum = 1.0;
  for (int k = 1; k <= 6; ++k) {
    term *= -(mu - (2.0 * k - 1) * (2.0 * k - 1)) / (k * 8.0 * x);
    sum += term;
  }
  return sum / std::sqrt(2.0 * std::numbers::pi * x);
}

double ScaledBessel(int nu, double x) {
  if (x >= 600) return ScaledBesselAsymptotic(nu, x);
  return std::cyl_bessel_i(static_cast<double>(nu), x) * std::exp(-x);
}

double Compute(int l, int m, int n) {
  auto integrand = [&](double t) {
    const double x = 2 * t;
    return ScaledBessel(l, x) * ScaledBessel(m, x) * ScaledBessel(n, x);
  };
  // [0, T] on unit panels (the integrand is smooth), then t = T / v^2 on v in (0, 1]
  // where the integrand ~ t^-3/2 turns into a smooth function of v.
  constexpr double kT = 300;
  double sum = 0;
  for (double a = 0; a < kT; a += 1.0) sum += GaussLegendre(integrand, a, a + 1.0);
  auto tail = [&](double v) {
    if (v <= 0) return 0.0;
    const double t = kT / (v * v);
    return integrand(t) * 2.0 * kT / (v * v * v);
  };
  for (int panel = 0; panel < 8; ++panel) {
    sum += GaussLegendre(tail, panel / 8.0, (panel + 1) / 8.0);
  }
  return sum;
}

}  // namespace

double LatticeGreen3(int l, int m, int n) {
  l = std::abs(l);
  m = std::abs(m);
  n = std::abs(n);
  SHOAL_CHECK(l <= 4 && m <= 4 && n <= 4) << "LatticeGreen3 offset " << l << m << n;
  static const auto table = [] {
    std::array<double, 125> t{};
    for (int a = 0; a <= 4; ++a)
      for (int b = 0; b <= 4; ++b)
        for (int c = 0; c <= 4; ++c) t[a + 5 * (b + 5 * c)] = -1;
    return t;
  }();
  // Values are computed on first use (thread-safe: each entry is a pure function).
  static std::array<double, 125> cache = table;
#pragma omp critical(shoal_lattice_green3)
  {
    double& v = cache[l + 5 * (m + 5 * n)];
    if (v < 0) v = Compute(l, m, n);
  }
  return cache[l + 5 * (m + 5 * n)];
}

double LatticeGreenDifference2(int l, int m) {
  l = std::abs(l);
  m = std::abs(m);
  SHOAL_CHECK(l <= 1 && m <= 1) << "LatticeGreenDifference2 offset " << l << m;
  if (l == 0 && m == 0) return 0.0;
  if (l + m == 1) return 0.25;
  return 1.0 / std::numbers::pi;
}

}  // namespace shoal::field::internal
