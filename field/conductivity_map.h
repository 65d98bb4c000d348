#pragma once
/// Rasterises water + obstacles onto the grid with sub-cell accuracy, producing the
/// FaceSystem (face conductances, active cells, ground tie) that the linear solvers consume.
///
/// Method (smooth in motion: every conductance is a continuous, piecewise-smooth function of
/// the shape poses, so a body moving by a fraction of a cell changes the field smoothly):
/// - Occupancy of a sample point at signed distance d from a shape is the ramp
///   clamp(1/2 - d / delta, 0, 1) with delta = h / subsamples (the sample spacing). Averaged
///   over a regular lattice of samples this is the exact area/volume fraction for a plane
///   boundary and a continuous function of the pose in general.
/// - Insulators (conductivity 0): the open-area fraction of each face (s x s samples on the
///   face; s samples along the edge in 2D) multiplies its conductance. Cells whose faces are
///   all closed drop out (active = 0, cell_state = kInsulator).
/// - Weak cells: so do cells whose face conductances sum to no more than kWeakCellFraction of
///   a full water cell's (2 * dims faces of sigma_water * h or sigma_water * depth). Such a
///   cell lies almost wholly inside an insulator with only a sliver of a face open (the ramp
///   makes the open fraction arbitrarily small, ~ (1 + d / delta)^2 / 2, as an edge or corner
///   passes a sample line); it carries at most that fraction of one cell's current, but its
///   near-empty row makes a near-zero pivot. Dropping it changes transfer resistances by
///   O(kWeakCellFraction) relative (far below a motion step's change), so motion stays
///   smooth (tests/field/moving_box_test.cc). Neighbours weakened by a dropped cell are
///   checked again until none is left.
/// - Conductors (conductivity > 0): the dual box of each face (h^3 centred on the face,
///   spanning the two half cells) is cut into s x s columns along the face normal; each
///   column is the series resistance of its s samples (resistivities mixed by occupancy),
///   the columns are in parallel. Exact for interfaces normal or parallel to the face
///   (tests/field/bar_resistor_test.cc). Measured at radius/h = 6 for a 100x conducting
///   sphere: 2-5% error in the perturbation (insulators: < 0.6%), see sphere_test.cc.
/// - Contrast cap: conductor conductivities above max_contrast * sigma_water are used as
///   max_contrast * sigma_water (default 1e4). This keeps the matrix well conditioned; the
///   cost is a relative error of about 3/max_contrast in the polarisation of a perfectly
///   conducting body (sphere: (c - 1)/(c + 2) instead of 1, i.e. 3e-4 at 1e4). Shapes so
///   treated are counted in `clamped_shapes`. Likewise a conductivity below
///   sigma_water / max_contrast is treated as an insulator (and counted).
/// - Water pockets sealed off by insulators (connected components of active cells that do
///   not contain the ground cell) are removed (active = 0, cell_state = kSealedPocket):
///   no current can enter them. An electrode in such a pocket is an InputError.
/// - Ground: FaceSystem::ground_cell is the cell containing `ground_point_W` if given (must
///   be water), else the lowest-index cell of the largest component; the tie conductance is
///   sigma_water * h (3D) or sigma_water * depth (2D), the size of one face conductance.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "field/face_system.h"
#include "field/grid.h"
#include "field/shape.h"

namespace shoal::field {

/// Weak-cell threshold: a cell whose face conductances sum to at most this fraction of a
/// full water cell's is dropped (see the file comment).
inline constexpr double kWeakCellFraction = 1e-6;

enum class RasterMethod {
  kSmooth,     ///< sub-cell fractions as described above (default)
  kStaircase,  ///< a cell/face belongs to a shape iff its centre does (for comparisons only)
};

struct RasterOptions {
  RasterMethod method = RasterMethod::kSmooth;
  /// Samples per cell edge (s); s^3 (3D) or s^2 (2D) samples per dual box. Range 2..16.
  int subsamples = 4;
  /// Conductor conductivity cap relative to water. Range [10, 1e8].
  double max_conductivity_contrast = 1e4;
  /// Optional ground position, world [m]; must lie in water.
  std::optional<Eigen::Vector3d> ground_point_W;

  /// Throws InputError naming the field, its value and the allowed range.
  void Validate() const;
};

/// What a cell is, for messages and drawing.
enum class CellState : uint8_t {
  kWater = 0,         ///< an unknown (may be partly covered by obstacles)
  kInsulator = 1,     ///< wholly (or all but a weak sliver, see above) inside insulators (dropped)
  kSealedPocket = 2,  ///< water cut off from the ground's component by insulators (dropped)
};

struct ConductivityMap {
  /// The assembled operator: face conductances [S], active mask, ground tie.
  FaceSystem system;
  /// Effective conductivity of each cell [S/m] (volume-weighted mean of water and obstacles;
  /// for drawing and statistics; the solver uses the face conductances). One per cell.
  std::vector<double> cell_sigma;
  /// Fraction of each cell's volume inside insulators, in [0, 1]. One per cell.
  std::vector<float> insulator_fraction;
  std::vector<CellState> cell_state;  ///< one per cell
  int clamped_shapes = 0;             ///< conductors capped at the contrast limit
  int sealed_pockets = 0;             ///< pockets removed
};

/// Rasterises `shapes` into water of conductivity sigma_water [S/m] on `grid`. Throws
/// InputError if the ground point is outside the water, and NumericalError if no water cell
/// is left. Shapes must be valid (ValidateShape). Deterministic for any thread count.
ConductivityMap RasteriseConductivity(const Grid& grid,
                                      double sigma_water,
                                      const std::vector<Shape>& shapes,
                                      const RasterOptions& options);

/// Cells whose own faces, active flag or ground tie differ between two systems of the same
/// grid (sorted, unique): the `changed_cells` hint for LinearSolver::Update.
std::vector<int> ChangedCells(const FaceSystem& before, const FaceSystem& after);

}  // namespace shoal::field
