#pragma once
/// The exact continuum Green's function of the homogeneous insulating tank, by Ewald summation
/// over its image lattice. It is the "R_exact,hom" of the homogeneous-tank calibration
/// (field/tank_calibration.h).
///
/// 3D: the box [0, Lx] x [0, Ly] x [0, Lz] of conductivity sigma, every wall insulating.
/// G(x, x') [ohm per ampere] solves -sigma lap G = delta(x - x') - 1 / V with dG/dn = 0 on the
/// walls and has zero mean over the box (the uniform sink makes the pure-Neumann problem
/// solvable; it cancels in every zero-net-current transfer resistance).
/// 2D: the sheet [0, Lx] x [0, Ly] of depth d with in-plane current:
/// -sigma d lap G = delta - 1 / A, zero mean; only x and y of the points are used.
///
/// Method. Reflecting the source in the walls gives 8 (2D: 4) images per period cell of the
/// torus of periods 2 L; G is the sum over those images of the periodic Green's function, and
/// each is split by Ewald (Gaussian screening parameter alpha):
///   3D: G_per(r) = sum_n erfc(alpha |r_n|) / (4 pi |r_n|)
///                  + (1 / V_T) sum_{k != 0} exp(-k^2 / (4 alpha^2)) / k^2 cos(k . r)
///                  - 1 / (4 alpha^2 V_T),
///   2D: the same with E1(alpha^2 |r_n|^2) / (4 pi) in place of erfc(alpha r) / (4 pi r),
/// where r_n runs over the periodic images, k over the reciprocal lattice pi (m/Lx, n/Ly, p/Lz)
/// and V_T = 8 V (2D: A_T = 4 A) is the torus volume (P. P. Ewald, Ann. Phys. 369 (1921)
/// 253; the constant is the mean of the real-space part, making G zero-mean). Summed over the
/// reflections, the reciprocal part becomes the cosine-mode series of the box with Gaussian
/// damping. Both sums are cut where their terms fall below 1e-18 of the leading one, so G is
/// accurate to about 1e-13 relative. This is independent of the cosine-series reference of the
/// tests (tests/field/internal/neumann_box_green.h), which sums the exact 1D Green's function
/// along one axis.

#include <Eigen/Core>

namespace shoal::field {

class BoxGreen {
 public:
  /// 3D box of `size` [m] (sheet_depth = 0) or 2D sheet of size.x() x size.y() and depth
  /// `sheet_depth` [m] (> 0). sigma [S/m]. Throws InputError if a size, the depth or sigma is
  /// not positive and finite.
  BoxGreen(const Eigen::Vector3d& size, double sigma, double sheet_depth = 0);

  /// G(x, x_source) [ohm]: potential at x per ampere injected at x_source (both relative to the
  /// box's low corner [m], inside the closed box). Throws InputError if a point is outside the
  /// box or the two points (or a point and a wall image of the other) coincide.
  double Green(const Eigen::Vector3d& x, const Eigen::Vector3d& x_source) const;

  /// The regular part of G at x: lim_{x' -> x} [G(x, x') - S(|x - x'|)] [ohm], where S is the
  /// free-space singularity, 1 / (4 pi sigma r) in 3D and -ln(r [m]) / (2 pi sigma d) in 2D.
  /// Throws InputError if x is outside the box or on a wall (where its image coincides).
  double RegularPart(const Eigen::Vector3d& x) const;

  /// Transfer resistance [ohm]: phi(r_plus) - phi(r_minus) per ampere in at e_plus and out at
  /// e_minus. The four points must be distinct.
  double Transfer(const Eigen::Vector3d& e_plus,
                  const Eigen::Vector3d& e_minus,
                  const Eigen::Vector3d& r_plus,
                  const Eigen::Vector3d& r_minus) const;

  bool is_2d() const { return depth_ > 0; }

 private:
  // Sum over images and modes of sigma * G (3D) or sigma * d * G (2D), leaving out the direct
  // image's singular term when `regular` is set (then x == x_source).
  double Sum(const Eigen::Vector3d& x, const Eigen::Vector3d& xs, bool regular) const;
  void CheckInside(const Eigen::Vector3d& x, const char* what) const;

  Eigen::Vector3d size_;
  double sigma_;
  double depth_;    // 2D sheet depth [m]; 0 in 3D
  int dims_;        // 3 or 2
  double alpha_;    // Ewald screening [1/m]
  double r_cut_;    // real-space cutoff [m]
  double k_cut_;    // reciprocal cutoff [1/m]
  double measure_;  // V (3D) or A (2D) [m^3 or m^2]
};

}  // namespace shoal::field
