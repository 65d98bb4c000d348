#include "field/tank_green.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/error.h"
#include "field/internal/exp_integral.h"

namespace shoal::field {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kSqrtPi = 1.7724538509055160;
using internal::ExpIntE1;
using internal::ExpIntEin;
using internal::kEulerGamma;

// Face-current quadrature of a near image at distance rho from the face centre (extent e):
// exact (solid angle / angle) below kExactFaces * e, Gauss-Legendre 3 x 3 (2D: 3 points)
// below kGaussFaces * e, the midpoint beyond. Errors of the current through one face,
// relative to it (measured in tests/field/tank_green_test.cc): 3-point Gauss at 3 e < 3e-7,
// midpoint at 16 e < 3e-4 relative to that face's current, which is itself < 4e-3 of the
// source's current.
constexpr double kExactFaces = 3.0;
constexpr double kGaussFaces = 16.0;

// -erf(u) / r's radial derivative over r, erf(u) - 2u/sqrt(pi) exp(-u^2) over r^3, for the
// screened remainder of a near image (3D); small u by its series (no cancellation).
double ErfRemainderDerivOverR(double r, double alpha) {
  const double u = alpha * r;
  if (u < 0.5) {
    // alpha^3 (2 / sqrt(pi)) sum_{n>=1} (-1)^(n+1) 2n u^(2n-2) / (n! (2n+1)).
    double sum = 0, pow_u = 1, fact = 1;
    for (int n = 1; n <= 12; ++n) {
      fact *= n;
      const double term = 2.0 * n * pow_u / (fact * (2 * n + 1));
      sum += (n % 2 == 1) ? term : -term;
      pow_u *= u * u;
    }
    return alpha * alpha * alpha * 2 / kSqrtPi * sum;
  }
  return (std::erf(u) - 2 * u / kSqrtPi * std::exp(-u * u)) / (r * r * r);
}

// Gauss-Legendre nodes and weights on [-1, 1], 3 points.
constexpr double kGauss3X[3] = {-0.7745966692414834, 0.0, 0.7745966692414834};
constexpr double kGauss3W[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};

std::string Where(const Eigen::Vector3d& p) {
  return fmt::format("({:.6g}, {:.6g}, {:.6g}) m", p.x(), p.y(), p.z());
}

// Lagrange cubic weights (and derivative weights, per unit u) on nodes 0..3 at u.
void CubicWeights(double u, double w[4], double dw[4]) {
  const double a = u, b = u - 1, c = u - 2, d = u - 3;
  w[0] = -b * c * d / 6;
  w[1] = a * c * d / 2;
  w[2] = -a * b * d / 2;
  w[3] = a * b * c / 6;
  dw[0] = -(c * d + b * d + b * c) / 6;
  dw[1] = (c * d + a * d + a * c) / 2;
  dw[2] = -(b * d + a * d + a * b) / 2;
  dw[3] = (b * c + a * c + a * b) / 6;
}

}  // namespace

TankGreen::TankGreen(const Eigen::Vector3d& size, double sigma, double sheet_depth)
    : size_(size), sigma_(sigma), depth_(sheet_depth), dims_(sheet_depth > 0 ? 2 : 3) {
  for (int a = 0; a < dims_; ++a) {
    if (!(std::isfinite(size[a]) && size[a] > 0)) {
      throw InputError(
          fmt::format("TankGreen: tank size {} must be positive and finite", Where(size)));
    }
  }
  if (!(std::isfinite(sigma) && sigma > 0)) {
    throw InputError(
        fmt::format("TankGreen: conductivity {} S/m must be positive and finite", sigma));
  }
  if (!(std::isfinite(sheet_depth) && sheet_depth >= 0)) {
    throw InputError(
        fmt::format("TankGreen: sheet depth {} m must be >= 0 and finite", sheet_depth));
  }
  measure_ = dims_ == 3 ? size.x() * size.y() * size.z() : size.x() * size.y();
  l_min_ = size.head(dims_).minCoeff();
  table_h_ = l_min_ / kTableDivisions;
  // Screening: every far image is at least L_min outside the tank, so with alpha = kCut / L_min
  // its screened term erfc(alpha r) / r is below exp(-kCut^2) and the real-space sum is the
  // near images alone. Fewer modes (thin tanks): lower alpha, far images enter real space.
  alpha_ = kCut / l_min_;
  auto count = [&](double alpha) {
    long n = 1;
    for (int a = 0; a < dims_; ++a) {
      n *= static_cast<long>(2 * kCut * alpha * size[a] / kPi) + 1;
    }
    return n;
  };
  while (count(alpha_) > kMaxModes) alpha_ *= 0.9;
  r_cut_ = kCut / alpha_;
  const double k_cut = 2 * kCut * alpha_;
  for (int a = 0; a < 3; ++a) {
    if (a >= dims_) {
      modes_[a] = 1;
      k_[a] = {0.0};
      continue;
    }
    modes_[a] = static_cast<int>(k_cut * size[a] / kPi) + 1;
    k_[a].resize(modes_[a]);
    for (int m = 0; m < modes_[a]; ++m) k_[a][m] = kPi * m / size[a];
  }
  damp_.assign(num_modes(), 0.0);
  const double inv4a2 = 1 / (4 * alpha_ * alpha_);
  for (int p = 0; p < modes_[2]; ++p)
    for (int n = 0; n < modes_[1]; ++n)
      for (int m = 0; m < modes_[0]; ++m) {
        const double k2 = k_[0][m] * k_[0][m] + k_[1][n] * k_[1][n] + k_[2][p] * k_[2][p];
        if (k2 == 0 || k2 > k_cut * k_cut) continue;
        const double w = (m ? 2.0 : 1.0) * (n ? 2.0 : 1.0) * (p ? 2.0 : 1.0);
        damp_[m + modes_[0] * (n + modes_[1] * p)] = w * std::exp(-k2 * inv4a2) / k2;
      }
}

void TankGreen::CheckInside(const Eigen::Vector3d& x, const char* what) const {
  const double tol = 1e-9 * size_.head(dims_).maxCoeff();
  for (int a = 0; a < dims_; ++a) {
    if (!(x[a] >= -tol && x[a] <= size_[a] + tol)) {
      throw InputError(fmt::format(
          "TankGreen: {} {} (relative to the tank's low corner) is outside the tank [0, {}]", what,
          Where(x), Where(size_)));
    }
  }
}

TankGreen::Source TankGreen::Prepare(const Eigen::Vector3d& p) const {
  CheckInside(p, "source");
  Source s;
  s.p = p;
  if (dims_ == 2) s.p.z() = 0;
  // Per axis the source, its image in the low wall and its image in the high wall.
  auto axis_image = [&](int a, int which) {
    return which == 0 ? s.p[a] : which == 1 ? -s.p[a] : 2 * size_[a] - s.p[a];
  };
  const int nz = dims_ == 3 ? 3 : 1;
  s.num_images = 0;
  for (int iz = 0; iz < nz; ++iz)
    for (int iy = 0; iy < 3; ++iy)
      for (int ix = 0; ix < 3; ++ix) {
        s.images[s.num_images++] =
            Eigen::Vector3d(axis_image(0, ix), axis_image(1, iy), dims_ == 3 ? axis_image(2, iz) : 0);
      }
  // Reciprocal coefficients: damp * prod_a cos(k_a p_a).
  std::array<std::vector<double>, 3> c;
  for (int a = 0; a < 3; ++a) {
    c[a].resize(modes_[a]);
    for (int m = 0; m < modes_[a]; ++m) c[a][m] = a < dims_ ? std::cos(k_[a][m] * s.p[a]) : 1.0;
  }
  s.coeff.resize(num_modes());
  for (int q = 0; q < modes_[2]; ++q)
    for (int n = 0; n < modes_[1]; ++n) {
      const double cnq = c[1][n] * c[2][q];
      const long base = modes_[0] * (n + static_cast<long>(modes_[1]) * q);
      for (int m = 0; m < modes_[0]; ++m) s.coeff[base + m] = damp_[base + m] * c[0][m] * cnq;
    }
  return s;
}

double TankGreen::FarRealSum(const Eigen::Vector3d& x,
                             const Eigen::Vector3d& p,
                             Eigen::Vector3d* grad) const {
  if (r_cut_ <= l_min_) return 0.0;  // no far image within the cutoff of a tank point
  // Per axis the offsets x - (s p + 2 L n) within the cutoff, flagged near for (s, n) in
  // {(+1, 0), (-1, 0), (-1, 1)} (those are the near images, handled elsewhere).
  constexpr int kMaxOffsets = 64;
  double off[3][kMaxOffsets];
  bool near[3][kMaxOffsets];
  int count[3] = {0, 0, 0};
  for (int a = 0; a < dims_; ++a) {
    const double L = size_[a];
    const int n_max = static_cast<int>(std::ceil(r_cut_ / (2 * L))) + 1;
    for (int n = -n_max; n <= n_max + 1; ++n) {
      for (int sgn : {1, -1}) {
        const double d = x[a] - (sgn * p[a] + 2 * L * n);
        if (std::abs(d) > r_cut_ || count[a] == kMaxOffsets) continue;
        off[a][count[a]] = d;
        near[a][count[a]++] = (sgn == 1 && n == 0) || (sgn == -1 && (n == 0 || n == 1));
      }
    }
  }
  if (dims_ == 2) {
    off[2][0] = 0;
    near[2][0] = true;
    count[2] = 1;
  }
  double sum = 0;
  const double rc2 = r_cut_ * r_cut_;
  for (int i = 0; i < count[0]; ++i)
    for (int j = 0; j < count[1]; ++j) {
      const double xy2 = off[0][i] * off[0][i] + off[1][j] * off[1][j];
      if (xy2 > rc2) continue;
      for (int k = 0; k < count[2]; ++k) {
        if (near[0][i] && near[1][j] && near[2][k]) continue;
        const double r2 = xy2 + off[2][k] * off[2][k];
        if (r2 > rc2) continue;
        const double r = std::sqrt(r2), u = alpha_ * r;
        double f_over_r;  // radial derivative / r
        if (dims_ == 3) {
          const double erfc_u = std::erfc(u);
          sum += erfc_u / r;
          f_over_r = -(erfc_u + 2 * u / kSqrtPi * std::exp(-u * u)) / (r2 * r);
        } else {
          sum += ExpIntE1(u * u);
          f_over_r = -2 * std::exp(-u * u) / r2;
        }
        if (grad) *grad += f_over_r * Eigen::Vector3d(off[0][i], off[1][j], off[2][k]);
      }
    }
  return sum;
}

double TankGreen::SmoothSum(const Eigen::Vector3d& x, const Source& s, Eigen::Vector3d* grad) const {
  if (grad) grad->setZero();
  // Near images: screened remainders (the singular parts are left out).
  double real = 0;
  Eigen::Vector3d real_grad = Eigen::Vector3d::Zero();
  for (int i = 0; i < s.num_images; ++i) {
    Eigen::Vector3d d = x - s.images[i];
    if (dims_ == 2) d.z() = 0;
    const double r = d.norm(), u = alpha_ * r;
    if (dims_ == 3) {
      real += r > 0 ? -std::erf(u) / r : -2 * alpha_ / kSqrtPi;
      if (grad) real_grad += ErfRemainderDerivOverR(r, alpha_) * d;
    } else {
      real += ExpIntEin(u * u) - kEulerGamma - 2 * std::log(alpha_);
      if (grad) {
        const double u2 = u * u;
        const double g = u2 < 1e-12 ? 2 * alpha_ * alpha_ : 2 * alpha_ * alpha_ * (-std::expm1(-u2)) / u2;
        real_grad += g * d;
      }
    }
  }
  real += FarRealSum(x, s.p, grad ? &real_grad : nullptr);
  // Reciprocal cosine series.
  thread_local std::array<std::vector<double>, 3> cs, sn;
  for (int a = 0; a < 3; ++a) {
    cs[a].resize(modes_[a]);
    sn[a].resize(modes_[a]);
    for (int m = 0; m < modes_[a]; ++m) {
      const double arg = a < dims_ ? k_[a][m] * x[a] : 0.0;
      cs[a][m] = std::cos(arg);
      sn[a][m] = -k_[a][m] * std::sin(arg);
    }
  }
  double recip = 0;
  Eigen::Vector3d recip_grad = Eigen::Vector3d::Zero();
  for (int q = 0; q < modes_[2]; ++q)
    for (int n = 0; n < modes_[1]; ++n) {
      const long base = modes_[0] * (n + static_cast<long>(modes_[1]) * q);
      double t = 0, tx = 0;
      for (int m = 0; m < modes_[0]; ++m) {
        t += s.coeff[base + m] * cs[0][m];
        tx += s.coeff[base + m] * sn[0][m];
      }
      recip += t * cs[1][n] * cs[2][q];
      if (grad) {
        recip_grad.x() += tx * cs[1][n] * cs[2][q];
        recip_grad.y() += t * sn[1][n] * cs[2][q];
        recip_grad.z() += t * cs[1][n] * sn[2][q];
      }
    }
  const double inv4a2 = 1 / (4 * alpha_ * alpha_);
  if (grad) *grad = real_grad / (4 * kPi) + recip_grad / measure_;
  return real / (4 * kPi) + (recip - inv4a2) / measure_;
}

double TankGreen::Green(const Eigen::Vector3d& x, const Source& s) const {
  CheckInside(x, "point");
  const double tol = 1e-12 * size_.head(dims_).maxCoeff();
  double singular = 0;
  for (int i = 0; i < s.num_images; ++i) {
    Eigen::Vector3d d = x - s.images[i];
    if (dims_ == 2) d.z() = 0;
    const double r = d.norm();
    if (r < tol) {
      throw InputError(fmt::format(
          "TankGreen: the points {} and {} coincide{}; the Green's function is singular there",
          Where(x), Where(s.p), i == 0 ? "" : " through a wall image (a point on a wall)"));
    }
    singular += dims_ == 3 ? 1 / r : -2 * std::log(r);
  }
  return (singular / (4 * kPi) + SmoothSum(x, s, nullptr)) / Scale();
}

double TankGreen::RegularPart(const Source& s, double min_image_distance) const {
  const double tol = 1e-12 * size_.head(dims_).maxCoeff();
  double singular = 0;
  for (int i = 1; i < s.num_images; ++i) {
    Eigen::Vector3d d = s.p - s.images[i];
    if (dims_ == 2) d.z() = 0;
    const double r = std::max(d.norm(), min_image_distance);
    if (r < tol) {
      throw InputError(fmt::format("TankGreen: the point {} is on a wall, where its image"
                                   " coincides with it; the regular part is singular there",
                                   Where(s.p)));
    }
    singular += dims_ == 3 ? 1 / r : -2 * std::log(r);
  }
  return (singular / (4 * kPi) + SmoothSum(s.p, s, nullptr)) / Scale();
}

Eigen::Vector3d TankGreen::SmoothGradient(const Eigen::Vector3d& x, const Source& s) const {
  Eigen::Vector3d g;
  SmoothSum(x, s, &g);
  return g / Scale();
}

double TankGreen::SmoothValue(const Eigen::Vector3d& x, const Source& s) const {
  return SmoothSum(x, s, nullptr) / Scale();
}

TankGreen::SmoothTable TankGreen::Tabulate(const Source& s,
                                           const Eigen::Vector3d& lo,
                                           const Eigen::Vector3d& hi) const {
  SmoothTable t;
  std::array<int, 3> first = {0, 0, 0};
  std::array<double, 3> step = {1, 1, 1};
  for (int a = 0; a < 3; ++a) {
    if (a >= dims_) {
      t.n[a] = 1;
      t.lo[a] = 0;
      continue;
    }
    const int cells = std::max(3, static_cast<int>(std::ceil(size_[a] / table_h_ - 1e-9)));
    step[a] = size_[a] / cells;
    int i0 = static_cast<int>(std::floor(std::max(0.0, lo[a]) / step[a])) - 1;
    int i1 = static_cast<int>(std::ceil(std::min(size_[a], hi[a]) / step[a])) + 1;
    i0 = std::clamp(i0, 0, cells);
    i1 = std::clamp(i1, 0, cells);
    while (i1 - i0 < 3) {  // a full cubic stencil
      if (i0 > 0) --i0;
      if (i1 - i0 < 3 && i1 < cells) ++i1;
    }
    first[a] = i0;
    t.step[a] = step[a];
    t.n[a] = i1 - i0 + 1;
    t.lo[a] = i0 * step[a];
  }
  // Node coordinates and the reciprocal series by separable passes (z, then y, then x).
  std::array<std::vector<double>, 3> pos;
  for (int a = 0; a < 3; ++a) {
    pos[a].resize(t.n[a]);
    for (int i = 0; i < t.n[a]; ++i) pos[a][i] = a < dims_ ? (first[a] + i) * step[a] : 0.0;
  }
  const int mx = modes_[0], my = modes_[1], mz = modes_[2];
  const int nx = t.n[0], ny = t.n[1], nz = t.n[2];
  std::array<std::vector<double>, 3> ct;  // cos(k_m x_i), index m * n + i
  for (int a = 0; a < 3; ++a) {
    ct[a].resize(static_cast<size_t>(modes_[a]) * t.n[a]);
    for (int m = 0; m < modes_[a]; ++m)
      for (int i = 0; i < t.n[a]; ++i) ct[a][m * t.n[a] + i] = std::cos(k_[a][m] * pos[a][i]);
  }
  std::vector<double> t1(static_cast<size_t>(mx) * my * nz, 0.0);  // [k][n][m]
  for (int k = 0; k < nz; ++k)
    for (int q = 0; q < mz; ++q) {
      const double c = ct[2][q * nz + k];
      for (int n = 0; n < my; ++n) {
        const double* src = &s.coeff[mx * (n + static_cast<long>(my) * q)];
        double* dst = &t1[mx * (n + static_cast<long>(my) * k)];
        for (int m = 0; m < mx; ++m) dst[m] += src[m] * c;
      }
    }
  std::vector<double> t2(static_cast<size_t>(mx) * ny * nz, 0.0);  // [k][j][m]
  for (int k = 0; k < nz; ++k)
    for (int n = 0; n < my; ++n) {
      const double* src = &t1[mx * (n + static_cast<long>(my) * k)];
      for (int j = 0; j < ny; ++j) {
        const double c = ct[1][n * ny + j];
        double* dst = &t2[mx * (j + static_cast<long>(ny) * k)];
        for (int m = 0; m < mx; ++m) dst[m] += src[m] * c;
      }
    }
  t.value.assign(static_cast<size_t>(nx) * ny * nz, 0.0);
  const double inv4a2 = 1 / (4 * alpha_ * alpha_);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j) {
      const double* src = &t2[mx * (j + static_cast<long>(ny) * k)];
      for (int i = 0; i < nx; ++i) {
        double recip = 0;
        for (int m = 0; m < mx; ++m) recip += src[m] * ct[0][m * nx + i];
        const Eigen::Vector3d x(pos[0][i], pos[1][j], pos[2][k]);
        double real = 0;
        for (int im = 0; im < s.num_images; ++im) {
          Eigen::Vector3d d = x - s.images[im];
          if (dims_ == 2) d.z() = 0;
          const double r = d.norm(), u = alpha_ * r;
          if (dims_ == 3) {
            real += r > 0 ? (u > kCut ? -1 / r : -std::erf(u) / r) : -2 * alpha_ / kSqrtPi;
          } else {
            real += u > kCut ? 2 * std::log(r) : ExpIntEin(u * u) - kEulerGamma - 2 * std::log(alpha_);
          }
        }
        real += FarRealSum(x, s.p, nullptr);
        t.value[i + nx * (j + static_cast<size_t>(ny) * k)] =
            (real / (4 * kPi) + (recip - inv4a2) / measure_) / Scale();
      }
    }
  return t;
}

namespace {
// Per axis the base node and the cubic weights (value and derivative per metre) at x.
struct Stencil3 {
  int base[3] = {0, 0, 0};
  double w[3][4] = {}, dw[3][4] = {};
  int depth = 4;  // nodes along z (1 in 2D)
};
Stencil3 TableStencil(const TankGreen::SmoothTable& t, const Eigen::Vector3d& x, int dims) {
  Stencil3 st;
  st.depth = dims == 3 ? 4 : 1;
  for (int a = 0; a < 3; ++a) {
    if (a >= dims) {
      st.w[a][0] = 1;
      st.dw[a][0] = 0;
      continue;
    }
    const double u = (x[a] - t.lo[a]) / t.step[a];
    st.base[a] = std::clamp(static_cast<int>(std::floor(u)) - 1, 0, t.n[a] - 4);
    CubicWeights(u - st.base[a], st.w[a], st.dw[a]);
    for (double& d : st.dw[a]) d /= t.step[a];
  }
  return st;
}
}  // namespace

Eigen::Vector3d TankGreen::TableGradient(const SmoothTable& t, const Eigen::Vector3d& x) const {
  const Stencil3 st = TableStencil(t, x, dims_);
  const int nx = t.n[0], ny = t.n[1];
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  for (int c = 0; c < st.depth; ++c)
    for (int b = 0; b < 4; ++b) {
      const double* row =
          &t.value[st.base[0] + nx * ((st.base[1] + b) + static_cast<size_t>(ny) * (st.base[2] + c))];
      double v = 0, dv = 0;
      for (int a = 0; a < 4; ++a) {
        v += row[a] * st.w[0][a];
        dv += row[a] * st.dw[0][a];
      }
      g.x() += dv * st.w[1][b] * st.w[2][c];
      g.y() += v * st.dw[1][b] * st.w[2][c];
      if (dims_ == 3) g.z() += v * st.w[1][b] * st.dw[2][c];
    }
  return g;
}

double TankGreen::TableValue(const SmoothTable& t, const Eigen::Vector3d& x) const {
  const Stencil3 st = TableStencil(t, x, dims_);
  const int nx = t.n[0], ny = t.n[1];
  double sum = 0;
  for (int c = 0; c < st.depth; ++c)
    for (int b = 0; b < 4; ++b) {
      const double* row =
          &t.value[st.base[0] + nx * ((st.base[1] + b) + static_cast<size_t>(ny) * (st.base[2] + c))];
      double v = 0;
      for (int a = 0; a < 4; ++a) v += row[a] * st.w[0][a];
      sum += v * st.w[1][b] * st.w[2][c];
    }
  return sum;
}

double TankGreen::GreenFromTable(const Eigen::Vector3d& x,
                                 const Source& s,
                                 const SmoothTable& table) const {
  double singular = 0;
  for (int i = 0; i < s.num_images; ++i) {
    Eigen::Vector3d d = x - s.images[i];
    if (dims_ == 2) d.z() = 0;
    const double r = d.norm();
    singular += dims_ == 3 ? 1 / r : -2 * std::log(r);
  }
  return singular / (4 * kPi * Scale()) + TableValue(table, x);
}

namespace {

// Current through the face of a unit source at p, exact: 3D solid angle of the rectangle
// {x_a = lo_a} x [lo_u, lo_u + e] x [lo_v, lo_v + e] over 4 pi; 2D the angle of the segment
// over 2 pi. A point in the face's plane counts as just below it (on the low side in every
// axis), so the currents of the faces around a cell add up to the source inside it.
double ExactFaceCurrent(const Eigen::Vector3d& p,
                        int axis,
                        const Eigen::Vector3d& lo,
                        double e,
                        int dims) {
  const double z = lo[axis] - p[axis];
  const double tiny = 1e-14 * e;
  if (dims == 2) {
    const int u = 1 - axis;
    const double a0 = lo[u] - p[u], a1 = a0 + e;
    if (std::abs(z) < tiny) return (a0 < 0 && a1 >= 0) ? 0.5 : 0.0;
    return (std::atan(a1 / z) - std::atan(a0 / z)) / (2 * kPi);
  }
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  const double u0 = lo[u] - p[u], u1 = u0 + e;
  const double v0 = lo[v] - p[v], v1 = v0 + e;
  if (std::abs(z) < tiny) return (u0 < 0 && u1 >= 0 && v0 < 0 && v1 >= 0) ? 0.5 : 0.0;
  auto f = [&](double a, double b) {
    return std::atan(a * b / (z * std::sqrt(a * a + b * b + z * z)));
  };
  return (f(u1, v1) - f(u0, v1) - f(u1, v0) + f(u0, v0)) / (4 * kPi);
}

// The same by Gauss-Legendre, 3 x 3 points (2D: 3), or the midpoint rule.
double QuadratureFaceCurrent(const Eigen::Vector3d& p,
                             int axis,
                             const Eigen::Vector3d& lo,
                             double e,
                             int dims,
                             bool gauss) {
  const int u = dims == 2 ? 1 - axis : (axis + 1) % 3, v = (axis + 2) % 3;
  const int nu = gauss ? 3 : 1, nv = dims == 3 ? nu : 1;
  double sum = 0;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      Eigen::Vector3d q = lo;
      q[u] += 0.5 * e * (1 + (gauss ? kGauss3X[i] : 0.0));
      if (dims == 3) q[v] += 0.5 * e * (1 + (gauss ? kGauss3X[j] : 0.0));
      Eigen::Vector3d d = q - p;
      if (dims == 2) d.z() = 0;
      const double r2 = d.squaredNorm();
      // Weight of the node on the face (area, 2D length); current density per ampere:
      // 3D d_a / (4 pi r^3), 2D d_a / (2 pi r^2) per unit length of the segment.
      const double wu = gauss ? 0.5 * e * kGauss3W[i] : e;
      if (dims == 3) {
        const double wv = gauss ? 0.5 * e * kGauss3W[j] : e;
        sum += wu * wv * d[axis] / (4 * kPi * r2 * std::sqrt(r2));
      } else {
        sum += wu * d[axis] / (2 * kPi * r2);
      }
    }
  return sum;
}

}  // namespace

double TankGreen::NearFaceCurrentExact(const Source& s,
                                       int axis,
                                       const Eigen::Vector3d& lo,
                                       double extent) const {
  double sum = 0;
  for (int i = 0; i < s.num_images; ++i) sum += ExactFaceCurrent(s.images[i], axis, lo, extent, dims_);
  return sum;
}

double TankGreen::FaceCurrent(const Source& s,
                              const SmoothTable& table,
                              int axis,
                              const Eigen::Vector3d& lo,
                              double extent) const {
  Eigen::Vector3d centre = lo;
  for (int a = 0; a < dims_; ++a) {
    if (a != axis) centre[a] += 0.5 * extent;
  }
  double sum = 0;
  const double exact2 = kExactFaces * kExactFaces * extent * extent;
  const double gauss2 = kGaussFaces * kGaussFaces * extent * extent;
  for (int i = 0; i < s.num_images; ++i) {
    Eigen::Vector3d d = centre - s.images[i];
    if (dims_ == 2) d.z() = 0;
    const double r2 = d.squaredNorm();
    if (r2 < exact2) {
      sum += ExactFaceCurrent(s.images[i], axis, lo, extent, dims_);
    } else {
      sum += QuadratureFaceCurrent(s.images[i], axis, lo, extent, dims_, r2 < gauss2);
    }
  }
  // Smooth remainder: -sigma dG_rem/dx_a times the face area (2D: extent x depth).
  const Eigen::Vector3d g = TableGradient(table, centre);
  const double area = dims_ == 3 ? extent * extent : extent * depth_;
  return sum - sigma_ * g[axis] * area;
}

}  // namespace shoal::field
