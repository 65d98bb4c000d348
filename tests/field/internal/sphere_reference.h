#pragma once
/// Exact reference for the tests: the potential a sphere (radius a, conductivity sigma1) adds
/// to the field of a point source in the insulating box (conductivity sigma0), independent of
/// the solver.
///
/// Method. The sphere's free-space response to a unit point source at distance d from its
/// centre is the Legendre series sum_l beta_l a^(2l+1) / (d r)^(l+1) P_l(cos gamma) / (4 pi
/// sigma0), beta_l = l (sigma0 - sigma1) / (l sigma1 + (l + 1) sigma0) (Jackson, Classical
/// Electrodynamics, sec. 3.9, with the Neumann / interface conditions). The walls enter at
/// dipole order: the dipole moment P solves P = K a^3 (E_direct + E_walls + T P), K = -beta_1,
/// with E_walls the field of the source's wall images at the centre and T the field of the
/// dipole's own wall images per unit moment, and P radiates with the walls' images (the box
/// Green's function differentiated in its source point). Orders l >= 2 stay free-space. What
/// is left out is O((a / (2 D))^3) of the walls' share, D the centre's distance to the nearest
/// wall: < 1e-4 of the perturbation for D >= 6 a. Box Green's function: the cosine series of
/// tests/field/internal/neumann_box_green.h.

#include <Eigen/Core>
#include <vector>

namespace shoal::field::testing {

class SphereInBox {
 public:
  SphereInBox(const Eigen::Vector3d& box, double sigma0, const Eigen::Vector3d& centre, double a,
              double sigma1);
  /// Perturbation potential [V] at x per ampere injected at s (both outside the sphere,
  /// relative to the box's low corner): phi_with(x) - phi_without(x).
  double Perturbation(const Eigen::Vector3d& x, const Eigen::Vector3d& s) const;
  /// Perturbation of the transfer resistance of a receiver pair (r+, r-) from an emitter
  /// pair (e+, e-) [ohm].
  double TransferPerturbation(const Eigen::Vector3d& e_plus, const Eigen::Vector3d& e_minus,
                              const Eigen::Vector3d& r_plus, const Eigen::Vector3d& r_minus) const;

 private:
  // Potential at x of a unit dipole along axis j at the centre, with the walls' images.
  double BoxDipole(const Eigen::Vector3d& x, int j) const;
  Eigen::Vector3d Moment(const Eigen::Vector3d& s) const;

  Eigen::Vector3d box_;
  double sigma0_, sigma1_;
  Eigen::Vector3d c_;
  double a_;
  Eigen::Matrix3d response_;  // (I - K a^3 T)^-1 K a^3
};

}  // namespace shoal::field::testing
