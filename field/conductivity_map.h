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
/// - Conductors (conductivity > 0): each face gets the effective conductivity of its dual box
///   (h^3 centred on the face, spanning the two half cells; in 2D the prism of the sheet
///   depth) from s^3 samples of the ramp occupancy o, each mixed as o sigma_c + (1 - o) sigma_w
///   (conductivity) and o / sigma_c + (1 - o) / sigma_w (resistivity):
///     sigma_face = ((1 - <n_a^2>) M + D^2 <n_a^2> H) / ((1 - <n_a^2>) + D^2 <n_a^2>),
///     D = sigma_c / H,
///   M the arithmetic mean of the samples (exact along an interface), H the harmonic mean
///   across the face (exact through it), sigma_c the conductors' conductivity in the box,
///   <n_a^2> the mean squared face-axis component of the interface normal (from the squared
///   sample differences per direction: exact for a plane, averaged over a curved patch).
///   Derivation: for a locally flat interface and a uniform field E_in in the conductor
///   (whose water-side normal field is D times larger), this is the scalar that minimises
///   the mean squared error of the face flux (equivalently: matches the mean dissipation)
///   over all directions of E_in. At low contrast (D -> 1) it is the projected anisotropic
///   rule n_a^2 H + (1 - n_a^2) M; at high contrast it is H except for faces exactly along
///   a flat interface. H is taken from the columns' mean resistivities fitted as r0 + k q
///   (q = squared transverse offset of the column) at q = 0: the plain box mean would see a
///   convex surface O(h^2 / R) too far away (a -1% dipole at radius/h = 6).
///   Root cause of the former model's error (columns of series samples in parallel): for a
///   face cut obliquely by a high-contrast interface, the columns that run almost wholly in
///   the conductor dominate (their mean conductance grows like ln(contrast)), and a curved
///   surface's partial cells were tied to the conductor by their tangential faces, so the
///   body acted too large: error +4.5% in the dipole at radius/h = 6 and contrast 100, +7% at
///   1e4, growing with s (it converged to that bias, not to 0: s = 2/4/8/16 gave 2.5/5.5/
///   6.3/6.8%), order only ~0.7 in h. The projected anisotropic rule alone (off-diagonal
///   terms dropped by the 7-point stencil) was worse (+30%), plain H was -1.5..-4%.
///   Exact for layers normal or parallel to the face axis (tests/field/bar_resistor_test.cc;
///   the column model was 8% off for the parallel one). Measured error of the perturbation
///   at radius/h = 6 (tests/field/sphere_test.cc; uniform field, r >= 1.5 a / at 1.25 a; source
///   and sink at 2a, r >= 1.5 a; s = 4):
///       contrast   uniform r>=1.5a   uniform 1.25a   source r>=1.5a   (column model, uniform)
///       10         0.84%             2.7%            0.33%            0.94% (2.9% at 1.25a)
///       100        0.68%             1.9%            0.27%            5.5%
///       1e4        0.64%             1.7%            0.27%            7.6%
///       (insulators, unchanged: 0.54%, 1.6%, 0.31%)
///   Staircase: 3.9% at contrast 100. The dipole moment (r = 3 a) converges at second order:
///   contrast 100, radius/h = 4/6/8/12: -0.64/-0.35/-0.17/-0.09% (1e4: -0.59/-0.29/-0.13/
///   -0.05%); results are independent of s for s >= 3 (s = 2 has no transverse fit: 1.6% at
///   contrast 10). Motion stays continuous; conductors show a
///   cell-periodic cogging of at most 0.72 mean first difference per h/10 step
///   (tests/field/smooth_motion_test.cc). Assembly cost is unchanged (same samples).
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
