#include "field/box_green.h"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "common/error.h"
#include "field/internal/exp_integral.h"

namespace shoal::field {
namespace {

constexpr double kPi = std::numbers::pi;
using internal::ExpIntE1;
using internal::kEulerGamma;
// Both Ewald sums stop where the Gaussian factor is exp(-kEwaldCut^2) = 4.5e-19:
// erfc(alpha r_cut) = 3.8e-20, E1(alpha^2 r_cut^2) = 1e-20, exp(-k_cut^2 / 4 alpha^2) = 4.5e-19.
constexpr double kEwaldCut = 6.5;
// alpha = kAlphaBalance / V^(1/3) (2D: / A^(1/2)) balances the number of real-space images
// against the number of reciprocal modes (~200 each for a cube).
constexpr double kAlphaBalance = 1.73;
// Points closer than this fraction of the largest box side count as coinciding.
constexpr double kCoincident = 1e-12;

std::string Where(const Eigen::Vector3d& p) {
  return fmt::format("({:.6g}, {:.6g}, {:.6g}) m", p.x(), p.y(), p.z());
}

}  // namespace

BoxGreen::BoxGreen(const Eigen::Vector3d& size, double sigma, double sheet_depth)
    : size_(size), sigma_(sigma), depth_(sheet_depth), dims_(sheet_depth > 0 ? 2 : 3) {
  for (int a = 0; a < dims_; ++a) {
    if (!(std::isfinite(size[a]) && size[a] > 0)) {
      throw InputError(
          fmt::format("BoxGreen: tank size {} must be positive and finite", Where(size)));
    }
  }
  if (!(std::isfinite(sigma) && sigma > 0)) {
    throw InputError(
        fmt::format("BoxGreen: conductivity {} S/m must be positive and finite", sigma));
  }
  if (!(std::isfinite(sheet_depth) && sheet_depth >= 0)) {
    throw InputError(
        fmt::format("BoxGreen: sheet depth {} m must be >= 0 and finite", sheet_depth));
  }
  measure_ = dims_ == 3 ? size.x() * size.y() * size.z() : size.x() * size.y();
  alpha_ = kAlphaBalance / std::pow(measure_, 1.0 / dims_);
  r_cut_ = kEwaldCut / alpha_;
  k_cut_ = 2 * kEwaldCut * alpha_;
}

void BoxGreen::CheckInside(const Eigen::Vector3d& x, const char* what) const {
  const double tol = 1e-9 * size_.head(dims_).maxCoeff();
  for (int a = 0; a < dims_; ++a) {
    if (!(x[a] >= -tol && x[a] <= size_[a] + tol)) {
      throw InputError(
          fmt::format("BoxGreen: {} {} (relative to the tank's low corner) is outside"
                      " the tank [0, {}]",
                      what, Where(x), Where(size_)));
    }
  }
}

double BoxGreen::Sum(const Eigen::Vector3d& x, const Eigen::Vector3d& xs, bool regular) const {
  const double tol = kCoincident * size_.head(dims_).maxCoeff();
  // Real space. Per axis, the offsets x - (s xs + 2 L n) of the images s = +-1, n in Z within
  // the cutoff; the images of the box are the products of the per-axis sets. `direct` marks
  // the offset of the source itself (s = +1, n = 0).
  std::array<std::vector<double>, 3> off;
  std::array<int, 3> direct = {0, 0, 0};
  for (int a = 0; a < dims_; ++a) {
    const double L = size_[a];
    const int n_max = static_cast<int>(std::ceil(r_cut_ / (2 * L))) + 1;
    for (int n = -n_max; n <= n_max; ++n) {
      for (int s : {1, -1}) {
        const double d = x[a] - (s * xs[a] + 2 * L * n);
        if (std::abs(d) > r_cut_) continue;
        if (s == 1 && n == 0) direct[a] = static_cast<int>(off[a].size());
        off[a].push_back(d);
      }
    }
  }
  if (dims_ == 2) off[2] = {0.0};
  const double rc2 = r_cut_ * r_cut_;
  double real = 0;
  for (size_t i = 0; i < off[0].size(); ++i) {
    const double x2 = off[0][i] * off[0][i];
    for (size_t j = 0; j < off[1].size(); ++j) {
      const double xy2 = x2 + off[1][j] * off[1][j];
      if (xy2 > rc2) continue;
      for (size_t k = 0; k < off[2].size(); ++k) {
        const double r2 = xy2 + off[2][k] * off[2][k];
        if (r2 > rc2) continue;
        const bool is_direct = static_cast<int>(i) == direct[0] &&
                               static_cast<int>(j) == direct[1] &&
                               (dims_ == 2 || static_cast<int>(k) == direct[2]);
        if (regular && is_direct) continue;
        if (r2 < tol * tol) {
          throw InputError(fmt::format(
              "BoxGreen: the points {} and {} coincide{}; the Green's function is singular there",
              Where(x), Where(xs), is_direct ? "" : " through a wall image (a point on a wall)"));
        }
        const double r = std::sqrt(r2);
        real += dims_ == 3 ? std::erfc(alpha_ * r) / r : ExpIntE1(alpha_ * alpha_ * r2);
      }
    }
  }
  real /= 4 * kPi;
  // The direct image's limit: erfc(a r) / r - 1 / r -> -2 a / sqrt(pi) (3D);
  // E1(a^2 r^2) + 2 ln r -> -gamma - 2 ln a (2D); both over 4 pi.
  if (regular) {
    real += dims_ == 3 ? -2 * alpha_ / std::sqrt(kPi) / (4 * kPi)
                       : (-kEulerGamma - 2 * std::log(alpha_)) / (4 * kPi);
  }

  // Reciprocal space: the cosine modes k = pi (m / Lx, n / Ly, p / Lz) >= 0 with per-axis
  // factor 1 (index 0) or 2 cos(k x) cos(k xs), Gaussian-damped.
  std::array<std::vector<double>, 3> kk, fac;
  for (int a = 0; a < 3; ++a) {
    if (a >= dims_) {
      kk[a] = {0.0};
      fac[a] = {1.0};
      continue;
    }
    const double L = size_[a];
    const int m_max = static_cast<int>(k_cut_ * L / kPi);
    for (int m = 0; m <= m_max; ++m) {
      const double k = kPi * m / L;
      kk[a].push_back(k * k);
      fac[a].push_back(m == 0 ? 1.0 : 2 * std::cos(k * x[a]) * std::cos(k * xs[a]));
    }
  }
  const double kc2 = k_cut_ * k_cut_, inv4a2 = 1 / (4 * alpha_ * alpha_);
  double recip = 0;
  for (size_t m = 0; m < kk[0].size(); ++m) {
    for (size_t n = 0; n < kk[1].size(); ++n) {
      const double kmn = kk[0][m] + kk[1][n];
      if (kmn > kc2) break;
      const double fmn = fac[0][m] * fac[1][n];
      for (size_t p = (m == 0 && n == 0) ? 1 : 0; p < kk[2].size(); ++p) {
        const double k2 = kmn + kk[2][p];
        if (k2 > kc2) break;
        recip += fmn * fac[2][p] * std::exp(-k2 * inv4a2) / k2;
      }
    }
  }
  return real + (recip - inv4a2) / measure_;
}

double BoxGreen::Green(const Eigen::Vector3d& x, const Eigen::Vector3d& x_source) const {
  CheckInside(x, "point");
  CheckInside(x_source, "source");
  const double scale = is_2d() ? sigma_ * depth_ : sigma_;
  return Sum(x, x_source, false) / scale;
}

double BoxGreen::RegularPart(const Eigen::Vector3d& x) const {
  CheckInside(x, "point");
  const double scale = is_2d() ? sigma_ * depth_ : sigma_;
  return Sum(x, x, true) / scale;
}

double BoxGreen::Transfer(const Eigen::Vector3d& e_plus,
                          const Eigen::Vector3d& e_minus,
                          const Eigen::Vector3d& r_plus,
                          const Eigen::Vector3d& r_minus) const {
  return Green(r_plus, e_plus) - Green(r_plus, e_minus) - Green(r_minus, e_plus) +
         Green(r_minus, e_minus);
}

}  // namespace shoal::field
