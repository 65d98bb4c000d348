#pragma once
/// Homogeneous-tank calibration of transfer resistances (issue #3, accuracy item 3):
///   R_cal = R_num(sigma) + Correction,   Correction = R_exact,hom - R_num,hom,
/// where R_exact,hom is the continuum transfer resistance of point electrodes in the tank
/// filled with water only (field/box_green.h, Ewald) and R_num,hom the same grid scheme's
/// exact response to the same stencils in that homogeneous tank (field/lattice_box_green.h,
/// mode sum). Both are computed without any linear solve.
///
/// What it removes: the finite-volume scheme's error near the electrodes (the regularised
/// point source and its wall images), which dominates R at h = 1 cm and is amplified by the
/// cancellation of large couplings in collinear pairs. For the homogeneous tank the calibrated
/// R equals the exact one (to rounding); with obstacles, the error left is the grid's error in
/// the obstacles' perturbation (tests/field/tank_calibration_test.cc measures it).
///
/// Assumptions: the electrodes sit in water of conductivity sigma_water; obstacles are far
/// from the electrodes compared with h (then R_num - R_num,hom, the obstacles' perturbation,
/// carries no electrode singularity); stencils are those the solver used (FieldSolver::Stencil;
/// cells dropped near an insulator change R_num,hom consistently). The correction is additive:
/// it subtracts the electrode error as the homogeneous tank propagates it. With an obstacle,
/// the calibrated R is off by the grid's error in the obstacle's perturbation R - R_hom
/// (second order in h; measured 0.8-6.4% of the perturbation for an insulating sphere of
/// radius 2 h, 2 h from the electrodes: tests/field/tank_calibration_test.cc).
///
/// Coinciding electrodes (a receiver electrode at the position of an emitter electrode, e.g. a
/// pair that both drives and measures): the singular couplings G(x, x) are replaced by their
/// regular parts, continuum (BoxGreen::RegularPart) minus discrete (the homogeneous tank's
/// w^T G w minus the infinite lattice's, field/internal/lattice_green.h). Added to a
/// self-resistance that already has FieldSolver's sub-grid correction, the diagonal of
/// Correction(E, E) gives the exact self-resistance of small spheres of radius a in the
/// homogeneous tank: 1 / (4 pi sigma a) + regular parts - 2 G(E+, E-) (3D; 2D analogue).

#include <Eigen/Core>
#include <vector>

#include "field/box_green.h"
#include "field/grid.h"
#include "field/lattice_box_green.h"

namespace shoal::field {

/// An electrode as the calibration sees it.
struct CalibrationPoint {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< point position, world [m]
  StencilTerms stencil;  ///< (cell, weight) terms, e.g. FieldSolver::Stencil(e).terms
};

/// A dipole: current in at `plus`, out at `minus`; as a receiver, phi(plus) - phi(minus).
struct CalibrationPair {
  CalibrationPoint plus, minus;
};

class TankCalibration {
 public:
  /// The tank of `grid` filled with water of conductivity sigma_water [S/m]. Precomputes the
  /// grid's cosine tables (O(n^2) per axis). Throws InputError for a bad sigma or grid.
  TankCalibration(const Grid& grid, double sigma_water);

  /// R_exact,hom - R_num,hom [ohm], receivers x emitters, to add to the solver's R (same
  /// stencils, same order). Cost per electrode pair: one Ewald sum and an O(n_b n_c) mode sum
  /// (n_b, n_c the two shorter grid dimensions). Throws InputError if an electrode is outside
  /// the tank, or on a wall when it coincides with another.
  Eigen::MatrixXd Correction(const std::vector<CalibrationPair>& emitters,
                             const std::vector<CalibrationPair>& receivers) const;

  /// The diagonal of Correction(pairs, pairs) [ohm], one per pair, at O(pairs) cost: add it to
  /// the self-resistances (TransferResult::self_R, which has the sub-grid correction).
  Eigen::VectorXd SelfCorrection(const std::vector<CalibrationPair>& pairs) const;

  /// Correction of one electrode coupling [ohm]: G_exact(a, b) - w_a^T G_num w_b (regular
  /// parts if a and b coincide; see the file comment). `ma`, `mb` from lattice().Transform.
  double CouplingCorrection(const CalibrationPoint& a,
                            const LatticeBoxGreen::Modes& ma,
                            const CalibrationPoint& b,
                            const LatticeBoxGreen::Modes& mb) const;

  const BoxGreen& continuum() const { return continuum_; }
  const LatticeBoxGreen& lattice() const { return lattice_; }

 private:
  // Infinite-lattice self coupling sum_ij w_i w_j G_lat(c_i - c_j) [ohm] of two coinciding
  // stencils, in the convention that matches the continuum singularity far away.
  double FreeLatticeCoupling(const StencilTerms& a, const StencilTerms& b) const;

  Grid grid_;
  double sigma_;
  BoxGreen continuum_;
  LatticeBoxGreen lattice_;
};

}  // namespace shoal::field
