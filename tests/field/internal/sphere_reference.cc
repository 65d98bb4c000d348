#include "tests/field/internal/sphere_reference.h"

#include <Eigen/LU>
#include <cmath>
#include <numbers>

#include "tests/field/internal/neumann_box_green.h"

namespace shoal::field::testing {
namespace {
constexpr double kPi = std::numbers::pi;
// [m] central differences of the box Green's function in its source point (smooth there at
// the scale of the sphere, ~1e-8 relative error).
constexpr double kStep = 1e-4;
}  // namespace

SphereInBox::SphereInBox(const Eigen::Vector3d& box, double sigma0, const Eigen::Vector3d& centre,
                         double a, double sigma1)
    : box_(box), sigma0_(sigma0), sigma1_(sigma1), c_(centre), a_(a) {
  // T: field at the centre of the dipole's wall images per unit moment, from the image part
  // (box dipole minus free dipole) differenced over +-eps about the centre (smooth there).
  const double eps = 0.5 * a;
  Eigen::Matrix3d t;
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) {
      auto image = [&](double s) {
        const Eigen::Vector3d x = c_ + s * Eigen::Vector3d::Unit(i);
        const Eigen::Vector3d d = x - c_;
        return BoxDipole(x, j) - d[j] / std::pow(d.norm(), 3);
      };
      t(i, j) = -(image(eps) - image(-eps)) / (2 * eps);
    }
  }
  const double k = (sigma1 - sigma0) / (sigma1 + 2 * sigma0);
  const double ka3 = k * a * a * a;
  response_ = (Eigen::Matrix3d::Identity() - ka3 * t).inverse() * ka3;
}

double SphereInBox::BoxDipole(const Eigen::Vector3d& x, int j) const {
  // Potential of a free unit dipole: d_j / r^3 = 4 pi d/dc_j [1 / (4 pi |x - c|)]; the box
  // version differentiates sigma0 G_box instead.
  const Eigen::Vector3d dc = kStep * Eigen::Vector3d::Unit(j);
  const double dg = (NeumannBoxGreen(box_, sigma0_, x, c_ + dc) -
                     NeumannBoxGreen(box_, sigma0_, x, c_ - dc)) /
                    (2 * kStep);
  return 4 * kPi * sigma0_ * dg;
}

Eigen::Vector3d SphereInBox::Moment(const Eigen::Vector3d& s) const {
  // Incident field at the centre: the source's full box field, differenced about the centre
  // over +-a/2 (the box field of the source minus its free part is smooth there; the free
  // part's field is exact).
  const Eigen::Vector3d d = c_ - s;
  Eigen::Vector3d e = d / (4 * kPi * sigma0_ * std::pow(d.norm(), 3));
  const double eps = 0.5 * a_;
  for (int i = 0; i < 3; ++i) {
    auto wall = [&](double h) {
      const Eigen::Vector3d x = c_ + h * Eigen::Vector3d::Unit(i);
      return NeumannBoxGreen(box_, sigma0_, x, s) - 1 / (4 * kPi * sigma0_ * (x - s).norm());
    };
    e[i] -= (wall(eps) - wall(-eps)) / (2 * eps);
  }
  // Potential of moment P is P . d / r^3 (dipole normalised as above); the sphere in a
  // uniform field E responds with K a^3 E.
  return response_ * e;
}

double SphereInBox::Perturbation(const Eigen::Vector3d& x, const Eigen::Vector3d& s) const {
  const Eigen::Vector3d rx = x - c_, rs = s - c_;
  const double r = rx.norm(), d = rs.norm();
  const double mu = rx.dot(rs) / (r * d);
  // l >= 2 of the free-space Legendre series (term ratio a^2 / (d r) < 1).
  double sum = 0;
  const double q = a_ * a_ / (d * r);
  double pow_q = q;  // q^l, from l = 1
  for (int l = 2; l <= 400; ++l) {
    pow_q *= q;
    const double beta = l * (sigma0_ - sigma1_) / (l * sigma1_ + (l + 1) * sigma0_);
    const double term = beta * a_ / (d * r) * pow_q * std::legendre(l, mu);
    sum += term;
    if (std::abs(pow_q) < 1e-17) break;
  }
  const Eigen::Vector3d p = Moment(s);
  double dipole = 0;
  for (int j = 0; j < 3; ++j) dipole += p[j] * BoxDipole(x, j);
  return sum / (4 * kPi * sigma0_) + dipole;
}

double SphereInBox::TransferPerturbation(const Eigen::Vector3d& e_plus,
                                         const Eigen::Vector3d& e_minus,
                                         const Eigen::Vector3d& r_plus,
                                         const Eigen::Vector3d& r_minus) const {
  return Perturbation(r_plus, e_plus) - Perturbation(r_plus, e_minus) -
         Perturbation(r_minus, e_plus) + Perturbation(r_minus, e_minus);
}

}  // namespace shoal::field::testing
