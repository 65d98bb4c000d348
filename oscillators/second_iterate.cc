#include "oscillators/second_iterate.h"

#include <algorithm>
#include <cmath>

#include "common/random.h"
#include "oscillators/internal/validate.h"

namespace shoal::osc {

namespace {
using C = std::complex<double>;
using C2 = std::array<C, 2>;

// f and f' of the transformed map for real or complex x.
template <typename T>
T F1(double alpha, T x) {
  return x * (2.0 - alpha * x - alpha);
}
template <typename T>
T DF1(double alpha, T x) {
  return 2.0 - 2.0 * alpha * x - alpha;
}

// F of the m = 2 ring: (f(x1) + k2 x2, f(x2) + k2 x1).
template <typename T>
std::array<T, 2> Pair(double alpha, double k2, const std::array<T, 2>& x) {
  return {F1(alpha, x[0]) + k2 * x[1], F1(alpha, x[1]) + k2 * x[0]};
}

// 2x2 matrix as row-major array.
template <typename T>
using M2 = std::array<T, 4>;
template <typename T>
M2<T> PairJacobian(double alpha, double k2, const std::array<T, 2>& x) {
  return {DF1(alpha, x[0]), T(k2), T(k2), DF1(alpha, x[1])};
}
template <typename T>
M2<T> Mul(const M2<T>& a, const M2<T>& b) {
  return {a[0] * b[0] + a[1] * b[2], a[0] * b[1] + a[1] * b[3], a[2] * b[0] + a[3] * b[2],
          a[2] * b[1] + a[3] * b[3]};
}
template <typename T>
M2<T> SecondJacobian(double alpha, double k2, const std::array<T, 2>& x) {
  return Mul(PairJacobian(alpha, k2, Pair(alpha, k2, x)), PairJacobian(alpha, k2, x));
}

double Norm(const C2& v) { return std::sqrt(std::norm(v[0]) + std::norm(v[1])); }

C2 Residual(double alpha, double k2, const C2& x) {
  const C2 g = Pair(alpha, k2, Pair(alpha, k2, x));
  return {g[0] - x[0], g[1] - x[1]};
}

// Damped Newton on G(x) - x = 0; returns true when the residual tolerance was reached.
bool Newton(double alpha, double k2, C2& x, const SecondIterateOptions& o) {
  C2 r = Residual(alpha, k2, x);
  double rn = Norm(r);
  for (int it = 0; it < o.max_newton_iterations && rn > o.residual_tolerance; ++it) {
    M2<C> j = SecondJacobian(alpha, k2, x);
    j[0] -= 1.0;
    j[3] -= 1.0;
    const C det = j[0] * j[3] - j[1] * j[2];
    if (std::abs(det) < 1e-300) return false;
    const C2 dx = {(j[3] * r[0] - j[1] * r[1]) / det, (-j[2] * r[0] + j[0] * r[1]) / det};
    double step = 1.0;
    for (int h = 0; h < 30; ++h, step *= 0.5) {  // backtrack until the residual decreases
      const C2 xt = {x[0] - step * dx[0], x[1] - step * dx[1]};
      const C2 rt = Residual(alpha, k2, xt);
      const double rtn = Norm(rt);
      if (rtn < rn || h == 29) {
        x = xt;
        r = rt;
        rn = rtn;
        break;
      }
    }
    if (!(std::isfinite(rn)) || Norm(x) > 1e6) return false;
  }
  return rn <= o.residual_tolerance;
}

std::array<C, 2> Eig2(const M2<C>& m) {
  const C tr = m[0] + m[3];
  const C det = m[0] * m[3] - m[1] * m[2];
  const C d = std::sqrt(tr * tr / 4.0 - det);
  return {tr / 2.0 + d, tr / 2.0 - d};
}
}  // namespace

void SecondIterateOptions::Validate(std::string_view where) const {
  internal::CheckIntRange(where, "starts", starts, 1, 10000000);
  internal::CheckPositive(where, "start_radius", start_radius);
  internal::CheckIntRange(where, "max_newton_iterations", max_newton_iterations, 1, 100000);
  internal::CheckPositive(where, "residual_tolerance", residual_tolerance);
  internal::CheckPositive(where, "distinct_tolerance", distinct_tolerance);
  internal::CheckPositive(where, "real_tolerance", real_tolerance);
}

Eigen::Vector2d CoupledPairMap(double alpha, double k2, const Eigen::Vector2d& x) {
  const auto y = Pair<double>(alpha, k2, {x[0], x[1]});
  return {y[0], y[1]};
}

Eigen::Vector2d CoupledPairSecondIterate(double alpha, double k2, const Eigen::Vector2d& x) {
  return CoupledPairMap(alpha, k2, CoupledPairMap(alpha, k2, x));
}

Eigen::Matrix2d CoupledPairSecondIterateJacobian(double alpha, double k2,
                                                 const Eigen::Vector2d& x) {
  const M2<double> j = SecondJacobian<double>(alpha, k2, {x[0], x[1]});
  Eigen::Matrix2d out;
  out << j[0], j[1], j[2], j[3];
  return out;
}

std::vector<SecondIterateState> CoupledPairStationaryStates(double alpha, double k2,
                                                            const SecondIterateOptions& options) {
  internal::CheckFinite("second_iterate", "alpha", alpha);
  internal::CheckFinite("second_iterate", "k2", k2);
  options.Validate();
  Rng rng(options.seed);
  std::vector<C2> roots;
  const double r = options.start_radius;
  for (int s = 0; s < options.starts && roots.size() < 16; ++s) {
    C2 x = {C(rng.Uniform(-r, r), rng.Uniform(-r, r)), C(rng.Uniform(-r, r), rng.Uniform(-r, r))};
    if (!Newton(alpha, k2, x, options)) continue;
    // Snap tiny imaginary parts of real roots and re-polish in real arithmetic.
    if (std::fabs(x[0].imag()) < 1e-6 && std::fabs(x[1].imag()) < 1e-6) {
      C2 xr = {C(x[0].real(), 0.0), C(x[1].real(), 0.0)};
      if (Newton(alpha, k2, xr, options)) x = xr;
    }
    bool seen = false;
    for (const C2& q : roots) {
      if (Norm({x[0] - q[0], x[1] - q[1]}) < options.distinct_tolerance) seen = true;
    }
    if (!seen) roots.push_back(x);
  }
  std::vector<SecondIterateState> out;
  for (const C2& x : roots) {
    SecondIterateState st;
    st.x = x;
    st.real = std::fabs(x[0].imag()) < options.real_tolerance &&
              std::fabs(x[1].imag()) < options.real_tolerance;
    const C2 fx = Pair(alpha, k2, x);
    st.fixed_point_of_f = Norm({fx[0] - x[0], fx[1] - x[1]}) < options.distinct_tolerance;
    st.eigenvalues = Eig2(SecondJacobian(alpha, k2, x));
    st.stable = std::max(std::abs(st.eigenvalues[0]), std::abs(st.eigenvalues[1])) <= 1.0;
    out.push_back(st);
  }
  std::sort(out.begin(), out.end(), [](const SecondIterateState& a, const SecondIterateState& b) {
    if (a.real != b.real) return a.real;
    if (a.x[0].real() != b.x[0].real()) return a.x[0].real() < b.x[0].real();
    if (a.x[1].real() != b.x[1].real()) return a.x[1].real() < b.x[1].real();
    if (a.x[0].imag() != b.x[0].imag()) return a.x[0].imag() < b.x[0].imag();
    return a.x[1].imag() < b.x[1].imag();
  });
  return out;
}

}  // namespace shoal::osc
