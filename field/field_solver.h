#pragma once
/// The field facade: water + obstacles on a grid -> potentials, fields and the transfer-
/// resistance matrix between electrode pairs.
///
///   FieldSolver solver(spec);            // validated model (grid, water, options)
///   solver.Update(shapes);               // state: conductivity map; workspace: factor
///   TransferResult t = solver.SolveTransfer(emitters, receivers);   // R, no full fields
///
/// Transfer resistance R(r, e) [ohm]: the voltage phi(R+) - phi(R-) at receiver pair r per
/// ampere driven into emitter pair e (in at E+, out at E-).
///
/// TransferMethod::kSplit (singularity subtraction, opt-in; docs/field-accuracy.md section 8): R = R_s + R_r. R_s is the exact transfer resistance of the water-only tank at the
/// electrodes' true positions (field/tank_green.h); R_r is the grid's reading (trilinear
/// stencils of the receivers) of the field phi_r that the bodies scatter, solved from the
/// source b of field/scattering_source.h. Exact in water whatever the electrodes' sub-cell
/// positions; reciprocal to the scattered part's discretisation error (measured). The
/// self-resistance of a driven pair is the exact water-only value of small spheres (2D: line
/// electrodes through the sheet) of the electrodes' radius, plus R_r at the pair, plus the
/// contact resistances. A receiver electrode at the position of an emitter electrode (a pair
/// that drives and is read) couples through that self term, so R(e, e) = self_R - contacts.
/// Between full solves, PredictTransfer re-evaluates R_s at new positions and holds R_r, with an
/// error estimate (its contract below). Warm starts: the iterative solvers start each solve from
/// the previous phi_r, which changes smoothly as emitters move (b lives on the bodies).
///
/// Plain method (TransferMethod::kGrid, the default): sources and readings use the same trilinear weights,
/// so R(r, e) = R(e, r) exactly in the discrete scheme, and the self-resistance of a driven pair
/// is the grid value V(E+) - V(E-) plus, per electrode, the sub-grid correction for its real
/// radius a and its contact resistance Rc:
///   3D: Delta = 1 / (4 pi sigma a) - (sum_ij w_i w_j G3(c_i - c_j)) / (sigma h),
///   2D: Delta = [ln(h / a) - gamma - 1.5 ln 2] / (2 pi sigma d)
///               + (sum_ij w_i w_j D2(c_i - c_j)) / (sigma d),
/// where w are the electrode's trilinear weights on cells c, G3 is the lattice Green's
/// function of the 7-point Laplacian (G3(0) = 0.252731: a point source at a cell centre
/// acts like a sphere of radius h / (4 pi G3(0)) = 0.3149 h), D2(r) = G2(0) - G2(r) of the
/// 5-point Laplacian (D2 = 0, 1/4, 1/pi at offsets 0, 1, diagonal; a cell-centre source acts
/// like a disc of radius 0.1985 h), gamma is Euler's constant, d the sheet depth and sigma
/// the conductivity around the electrode. The correction replaces the grid's regularised
/// self-potential by the continuum one of a sphere (3D) or line electrode (2D) of radius a;
/// it assumes a is small against the distance to walls, obstacles and the other electrode.

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "common/error.h"
#include "field/conductivity_map.h"
#include "field/electrode.h"
#include "field/grid.h"
#include "field/linear_solver.h"
#include "field/shape.h"

namespace shoal::field {

/// How SolveTransfer computes transfer resistances.
enum class TransferMethod {
  /// Singularity subtraction (field/scattering_source.h): R = R_s + R_r, R_s the exact
  /// transfer resistance of the water-only tank (field/tank_green.h, evaluated at the electrodes'
  /// true positions), R_r the grid's reading of the field the bodies scatter, driven by the
  /// exact currents of the water-only field through the bodies' faces. Exact in water at any
  /// electrode position; with bodies the error is the grid's error in the scattered field
  /// (measured in docs/field-accuracy.md). Self-resistances: the exact water-only self-resistance
  /// of small spheres (line electrodes in 2D) of the electrodes' radius plus R_r at the pair.
  /// TransferCalibration has no effect. Not the default yet: with electrodes a few mm off a
  /// hull at 1 cm cells the hull's local response lands on the grid and R_r varies unevenly
  /// as the hull crosses cells (docs/field-accuracy.md section 8).
  kSplit,
  /// The plain finite-volume scheme (default): trilinear source and reading stencils on the grid's
  /// potential, the sub-grid radius correction for self-resistances, and the optional
  /// TransferCalibration. Second order in h at fixed sub-cell positions, but its error depends
  /// on where an electrode falls in its cell (docs/field-accuracy.md).
  kGrid,
};

/// What SolveTransfer adds to the grid's transfer resistances (TransferMethod::kGrid only).
enum class TransferCalibration {
  /// The grid's R as solved (second-order error, amplified in pairs whose R is a small
  /// difference of large couplings: tests/field/tank_exact_test.cc).
  kNone,
  /// R + (R_exact,hom - R_num,hom) (field/tank_calibration.h): removes the scheme's error near
  /// the electrodes as the water-only tank carries it; exact for the homogeneous tank,
  /// self-resistances become those of small spheres in the tank. Assumes the electrodes sit in
  /// water of `water_conductivity` with obstacles a few cells away; with an obstacle next to
  /// an electrode it can be worse than kNone (measured in tests/field/tank_calibration_test.cc).
  kHomogeneousTank,
};

/// Everything that defines a field problem except the moving parts (shapes, electrodes).
struct FieldSpec {
  Grid grid;                         ///< from MakeTankGrid
  double water_conductivity = 0.05;  ///< [S/m], range [0.005, 5]
  RasterOptions raster;
  /// Makes the linear solver; empty = CHOLMOD (MakeCholmodFactory()).
  LinearSolverFactory solver_factory;
  /// Memory budget for the grid arrays [bytes]; 0 = half of the physical memory. A grid whose
  /// estimate (EstimateGridMemoryBytes) exceeds it is refused before anything is allocated.
  double memory_limit_bytes = 0;
  TransferMethod method = TransferMethod::kGrid;
  /// kGrid only (kSplit is exact in the water-only tank and ignores it).
  TransferCalibration calibration = TransferCalibration::kNone;
  SourceLocation where;  ///< prefix for messages about the spec
};

/// Estimated bytes of the conductivity map, operator and solve vectors of `grid` with
/// `num_rhs` right-hand sides (not counting a direct solver's factor, which CholmodSolver
/// checks itself after its symbolic analysis).
double EstimateGridMemoryBytes(const Grid& grid, int num_rhs);

/// A sparse sampling stencil: cells and weights summing to 1.
struct CellStencil {
  std::vector<std::pair<int, double>> terms;  ///< (cell index, weight)
};

/// Cell-centred fields of one solve.
struct CellFields {
  Eigen::VectorXd phi;  ///< potential [V], one per cell (0 in dropped cells)
  /// Electric field -grad phi [V/m], 3 x num_cells: per axis the mean of the two face
  /// gradients, over the faces open to current (z row 0 in 2D).
  Eigen::Matrix3Xd E;
  /// Current density [A/m^2], 3 x num_cells: per axis the mean of the two face current
  /// densities (face current / face area; closed faces carry 0).
  Eigen::Matrix3Xd J;
};

struct TransferResult {
  /// receivers x emitters [ohm]: phi(R+) - phi(R-) per ampere into E+ and out of E-.
  Eigen::MatrixXd R;
  /// Per emitter: V(E+) - V(E-) per ampere including the sub-grid and contact corrections
  /// (and the calibration's, if on).
  Eigen::VectorXd self_R;
  /// Per emitter, the grid's share of self_R: kGrid: the grid value V(E+) - V(E-) per ampere,
  /// uncorrected; kSplit: the scattered part R_r at the pair (0 in water only).
  Eigen::VectorXd self_R_grid;
  /// receivers x emitters [ohm]: kSplit: the scattered part R_r of R (what the grid solved; R -
  /// R_r is the exact water-only value); kGrid: R itself.
  Eigen::MatrixXd R_scattered;
  SolverStats stats;  ///< the linear solver's counters after this solve
};

/// SolveTransfer's R at the current electrode positions between full solves (kSplit):
/// PredictTransfer.
struct TransferPrediction {
  /// receivers x emitters [ohm]: the exact water-only part at the given positions plus the
  /// scattered part R_r of the last SolveTransfer (held).
  Eigen::MatrixXd R;
  Eigen::VectorXd self_R;  ///< per emitter [ohm], likewise (contact resistances included)
  /// Estimated |R - R_solve| [ohm] per entry, R_solve what SolveTransfer would give now (see
  /// PredictTransfer); same shape as R.
  Eigen::MatrixXd R_error;
  Eigen::VectorXd self_R_error;  ///< the same for self_R
  /// [m] largest displacement of an electrode or shape since the last solve.
  double motion = 0;
};

class FieldSolver {
 public:
  /// Validates `spec` (InputError naming key, value and range, prefixed by spec.where) and
  /// checks the memory estimate; nothing is rasterised or factorised yet.
  explicit FieldSolver(const FieldSpec& spec);
  ~FieldSolver();
  FieldSolver(FieldSolver&&) noexcept;
  FieldSolver& operator=(FieldSolver&&) noexcept;

  /// Re-rasterises the conductivity map for `shapes` (world poses) and updates the solver
  /// (Setup the first time; Update with the changed cells after). Returns the number of
  /// changed cells. Throws InputError for an invalid shape, NumericalError if the solver fails.
  int Update(const std::vector<Shape>& shapes);

  /// The full solve: transfer resistances between every emitter and every receiver pair, and
  /// the emitters' self-resistances, from LinearSolver::SolveBilinear with one source per
  /// emitter pair (kSplit: the bodies' scattering source; kGrid: the electrode stencils) and one
  /// reading per receiver pair and per emitter pair (CHOLMOD: sparse forward solves, no full
  /// potential; iterative solvers: one multi-RHS solve warm-started from the previous call's
  /// potentials, read). kSplit: without bodies nothing is solved. kGrid: adds the calibration if
  /// spec.calibration asks for it. Requires Update(). Results are bitwise the same for any
  /// thread count.
  /// Throws InputError if an electrode is outside the water, inside an insulator or in a
  /// sealed-off pocket (naming it), NumericalError if the solve fails.
  TransferResult SolveTransfer(const std::vector<ElectrodePair>& emitters,
                               const std::vector<ElectrodePair>& receivers);

  /// Cheap R between full solves (TransferMethod::kSplit only). Contract:
  /// - Requires a previous SolveTransfer with the same numbers of emitters and receivers, in
  ///   the same order (pairs matched by index), and `shapes` with as many shapes as the map of
  ///   that solve (InputError otherwise). Does not call the linear solver, rasterise or change
  ///   any state; cost: the exact water-only part (an Ewald evaluation per electrode coupling,
  ///   ~3 us each).
  /// - R = R_s(current positions) + R_r(last solve): the water-only part is exact at the given
  ///   positions, the part the bodies scatter is held.
  /// - R_error estimates |R - R_solve| by the change of R_r between the last two solves with
  ///   this layout, scaled by the motion since the last solve over the motion between them
  ///   (motion: the largest displacement of an electrode or a shape point, rotations as angle x
  ///   bounding half-diagonal). Without such a pair of solves it is |R_r| x motion / h (R_r
  ///   assumed to change by its own size per cell of motion). It is an estimate for steady
  ///   motion, not a bound: measured against full solves in tests/field/prediction_test.cc.
  /// The engine re-solves when R_error, carried through its gain chain, exceeds its tolerance
  /// (issue 12: 1e-3 of the largest gain into a receiver).
  TransferPrediction PredictTransfer(const std::vector<ElectrodePair>& emitters,
                                     const std::vector<ElectrodePair>& receivers,
                                     const std::vector<Shape>& shapes) const;

  /// Fields of the superposed drive: currents[e] amperes through emitters[e].
  CellFields ComputeFields(const std::vector<ElectrodePair>& emitters,
                           const Eigen::VectorXd& currents);

  /// Low level: potentials [V] (num_cells x k) for cell current injections q [A]
  /// (num_cells x k; entries in dropped cells are ignored). Columns with a nonzero sum send
  /// the net current to the ground cell.
  Eigen::MatrixXd SolveCellCurrents(const Eigen::MatrixXd& q);

  /// Fields from a potential vector (one column of SolveCellCurrents).
  CellFields FieldsFromPotential(const Eigen::VectorXd& phi) const;

  /// Trilinear stencil of a point in water (the electrode weights). Throws InputError as
  /// SolveTransfer does for a bad position.
  CellStencil Stencil(const Electrode& electrode) const;

  /// Sub-grid self-resistance correction Delta [ohm] of one electrode (see file comment),
  /// without its contact resistance.
  double SubgridSelfCorrection(const Electrode& electrode) const;

  const FieldSpec& model() const;
  /// The current conductivity map (state). Requires Update().
  const ConductivityMap& map() const;
  /// The linear solver's counters.
  const SolverStats& solver_stats() const;

 private:
  // The exact water-only transfer and self-resistances (kSplit; contact resistances included).
  void WaterTransfer(const std::vector<ElectrodePair>& emitters,
                     const std::vector<ElectrodePair>& receivers,
                     Eigen::MatrixXd* R,
                     Eigen::VectorXd* self) const;
  TransferResult SolveTransferSplit(const std::vector<ElectrodePair>& emitters,
                                    const std::vector<ElectrodePair>& receivers,
                                    const std::vector<CellStencil>& ep,
                                    const std::vector<CellStencil>& em,
                                    const std::vector<CellStencil>& rp,
                                    const std::vector<CellStencil>& rm);

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace shoal::field
