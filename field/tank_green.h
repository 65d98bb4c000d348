#pragma once
/// The homogeneous insulating tank's Green's function prepared for many evaluations: the
/// singular part of the transfer-resistance split (field/scattering_source.h). Same function
/// and conventions as BoxGreen (field/box_green.h): the box [0, L] of conductivity sigma with
/// insulating walls, G(x, s) [ohm] the potential at x per ampere injected at s, zero mean,
/// with the uniform sink -1/V that cancels in every zero-net-current pair; 2D: the sheet of
/// depth d with in-plane current (z ignored).
///
/// Split. Per axis, a source s has three "near" wall images, s, -s and 2 L - s (3D: 27 points,
/// 2D: 9); every other image lies at least L_min (the shortest side) outside the tank. So
///   G(x, s) = sum_near S(x - p_i) + G_rem(x, s),
/// where S is the free-space singularity (1 / (4 pi sigma r); 2D: -ln r / (2 pi sigma d)) and
/// G_rem is smooth in the tank on the scale L_min. G_rem is summed by Ewald (Gaussian
/// screening alpha, P. P. Ewald, Ann. Phys. 369 (1921) 253): the near images enter the
/// real-space sum as their screened remainders -erf(alpha r) / r (2D: Ein(alpha^2 r^2) - gamma
/// - 2 ln alpha), the far images within the cutoff kCut / alpha as erfc(alpha r) / r (2D:
/// E1(alpha^2 r^2)), and the reciprocal sum is a cosine series whose per-source coefficients
/// are computed once (Prepare). Both sums are cut at exp(-kCut^2) = 1.4e-11; alpha is the
/// largest value <= kCut / L_min (no far image in real space) with at most kMaxModes modes.
///
/// Uses: exact potentials (Green: erfc(alpha r) / r per near image plus the series; ~1e-11
/// relative), and the current of a source through a cell face (FaceCurrent): the near images
/// exactly (solid angle of the rectangle, 2D: angle of the segment) or by Gauss quadrature
/// when far from the face, plus G_rem's gradient from a tricubic table of spacing
/// L_min / kTableDivisions filled once per source over the region asked for (SmoothTable).

#include <Eigen/Core>
#include <array>
#include <vector>

namespace shoal::field {

class TankGreen {
 public:
  /// Ewald cut: exp(-kCut^2) = 1.4e-11 relative truncation of both sums.
  static constexpr double kCut = 5.0;
  /// Reciprocal modes per source at most (alpha is lowered until the count fits; the far images
  /// within the real-space cutoff then enter that sum): balances the two sums' cost.
  static constexpr long kMaxModes = 4096;
  /// Smooth-table spacing L_min / kTableDivisions: tricubic error of G_rem's gradient
  /// ~(1 / kTableDivisions)^3 / 4 ~ 1e-3 relative (nearest far image at L_min; measured
  /// 1.7e-3 in tests/field/tank_green_test.cc). G_rem is the far images' field, a few % of a
  /// body's incident field, so this is ~1e-4 of the scattering source.
  static constexpr int kTableDivisions = 6;

  /// 3D box of `size` [m] (sheet_depth = 0) or 2D sheet size.x() x size.y() of depth
  /// `sheet_depth` [m] (> 0); sigma [S/m]. Throws InputError for a size, depth or sigma that is
  /// not positive and finite.
  TankGreen(const Eigen::Vector3d& size, double sigma, double sheet_depth = 0);

  /// A source prepared for evaluation: its near images and reciprocal coefficients.
  struct Source {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();  ///< position, relative to the low corner [m]
    std::array<Eigen::Vector3d, 27> images;       ///< near images (index 0: the source)
    int num_images = 0;                           ///< 27 (3D) or 9 (2D)
    std::vector<double> coeff;  ///< reciprocal coefficients, mode (m, n, p) at m + Mx (n + My p)
  };
  /// Prepares a source at p (relative to the low corner, inside the closed box; InputError
  /// otherwise). Cost: one pass over the modes.
  Source Prepare(const Eigen::Vector3d& p) const;

  /// G(x, s) [ohm]; x inside the closed box and not at s or one of its wall images (InputError).
  double Green(const Eigen::Vector3d& x, const Source& s) const;
  /// lim_{x -> s} G(x, s) - S(|x - s|) [ohm] (BoxGreen::RegularPart). A wall image closer to
  /// s than `min_image_distance` [m] counts at that distance (an electrode of radius a within
  /// a / 2 of a wall: its image then acts like the other half of a hemispherical electrode on
  /// the wall); with 0 an image on s (s on a wall) is an InputError.
  double RegularPart(const Source& s, double min_image_distance = 0) const;
  /// Gradient of G_rem(x, s) [ohm / m] (exact series, no table): for tests and tables.
  Eigen::Vector3d SmoothGradient(const Eigen::Vector3d& x, const Source& s) const;
  /// G_rem(x, s) [ohm] (exact series).
  double SmoothValue(const Eigen::Vector3d& x, const Source& s) const;

  /// G_rem(., s) tabulated on a lattice of spacing table_spacing() covering a box of the tank.
  struct SmoothTable {
    Eigen::Vector3d lo = Eigen::Vector3d::Zero();  ///< position of node (0, 0, 0) [m]
    std::array<int, 3> n = {0, 0, 0};              ///< nodes per axis (1 on an unused axis)
    std::array<double, 3> step = {1, 1, 1};        ///< node spacing per axis [m]
    std::vector<double> value;                     ///< [ohm], node (i, j, k) at i + n0 (j + n1 k)
  };
  /// Tabulates G_rem(., s) over the box [lo, hi] (relative to the low corner; clipped to the
  /// tank, widened so that every point has a full 4-node stencil per axis where the tank allows).
  SmoothTable Tabulate(const Source& s, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const;
  /// Tricubic gradient of a table at x [ohm / m] (x inside the table's box).
  Eigen::Vector3d TableGradient(const SmoothTable& t, const Eigen::Vector3d& x) const;
  /// Tricubic value of a table at x [ohm].
  double TableValue(const SmoothTable& t, const Eigen::Vector3d& x) const;
  /// G(x, s) with G_rem from `table` (relative error ~1e-5 of G_rem): for many points. x must
  /// not coincide with s or a wall image of it (not checked).
  double GreenFromTable(const Eigen::Vector3d& x, const Source& s, const SmoothTable& table) const;

  /// Current [A] through an axis-aligned cell face in the +axis direction, per ampere injected
  /// at s: the face is {x_axis = lo[axis]} x [lo, lo + extent] along the other axes (2D: a
  /// segment along the other in-plane axis, through the sheet depth). Near images exactly or by
  /// quadrature (see the file comment), G_rem from `table` (which must cover the face centre).
  double FaceCurrent(const Source& s,
                     const SmoothTable& table,
                     int axis,
                     const Eigen::Vector3d& lo,
                     double extent) const;

  /// Current through the same face of the near images alone (no G_rem), exact solid angles /
  /// angles: for tests.
  double NearFaceCurrentExact(const Source& s, int axis, const Eigen::Vector3d& lo,
                              double extent) const;

  bool is_2d() const { return depth_ > 0; }
  double alpha() const { return alpha_; }
  double table_spacing() const { return table_h_; }
  const Eigen::Vector3d& size() const { return size_; }
  double sigma() const { return sigma_; }
  /// Reciprocal modes per source.
  long num_modes() const { return static_cast<long>(modes_[0]) * modes_[1] * modes_[2]; }

 private:
  // sigma * G (3D) or sigma * d * G (2D) of the smooth remainder and its gradient at x
  // (gradient only if grad != nullptr).
  double SmoothSum(const Eigen::Vector3d& x, const Source& s, Eigen::Vector3d* grad) const;
  // Real-space screened sum over the far images within the cutoff (alpha lowered only).
  double FarRealSum(const Eigen::Vector3d& x, const Eigen::Vector3d& p, Eigen::Vector3d* grad) const;
  void CheckInside(const Eigen::Vector3d& x, const char* what) const;
  double Scale() const { return is_2d() ? sigma_ * depth_ : sigma_; }

  Eigen::Vector3d size_;
  double sigma_;
  double depth_;
  int dims_;
  double alpha_;
  double r_cut_;
  double l_min_;
  double measure_;
  double table_h_;
  std::array<int, 3> modes_ = {1, 1, 1};
  std::array<std::vector<double>, 3> k_;  // per axis: pi m / L
  std::vector<double> damp_;              // per mode: weights * exp(-k^2/4a^2) / k^2 (0 at k=0 or > cut)
};

}  // namespace shoal::field
