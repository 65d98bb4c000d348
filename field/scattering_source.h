#pragma once
/// The right-hand side of the scattered field in the singularity-subtracted transfer problem
/// (FieldSolver, TransferMethod::kSplit).
///
/// Split. The potential of an emitter pair is phi = phi_s + phi_r: phi_s is the exact field of
/// the pair in the water-only tank (field/tank_green.h), carrying the electrodes'
/// singularities; phi_r is what the bodies scatter, solved on the grid. The finite-volume model
/// of the total current through face f is rho_f J_f + g_f (phi_r(c-) - phi_r(c+)), where J_f is
/// phi_s's exact current through the face (in +axis), g_f the face conductance and rho_f =
/// g_f / g_water its ratio to a water face. The cell balances then give
///   A phi_r = b,   b_c = sum over the faces f of cell c of (1 - rho_f) J_f (outward),
/// because the exact currents of phi_s through a cell's faces add up to the sources inside it.
/// b vanishes in water (rho = 1) and on the walls (J = 0), so it lives on the bodies: cells
/// with a face that is partly closed by an insulator or conducts differently from water.
/// For a bar of layers normal to the current this reproduces the plain scheme exactly
/// (tests/field/bar_resistor_test.cc); for a homogeneous tank b = 0 and R is exact. The
/// electrode's position inside its cell enters only through exact currents, so the error no
/// longer depends on where an electrode falls in a cell.
///
/// Face currents J_f:
/// - faces with rho <= 1 (water partly closed by insulators): exact currents (near images by
///   solid angles, field/tank_green.h); 1 - rho <= 1 does not amplify their quadrature error;
/// - faces with rho > 1 (conductors): J_f = g_water (phi_s(c-) - phi_s(c+)) from phi_s's exact
///   values at the two cell centres. Here 1 - rho reaches -1e4 (the contrast cap), which would
///   turn a 1e-6 quadrature error into a net current of 1e-2 A out of the conductor; the
///   potential form telescopes, so the conductor's cells (interior ones included) get an
///   exactly zero-sum source, and its accuracy is the grid's for the smooth incident field. A
///   face of a cell that contains a source keeps the exact current.
/// The insulators' small net current left by quadrature (~1e-9 A per ampere) is spread over
/// their boundary cells, so b is exactly zero-sum and R does not depend on the ground cell.

#include <Eigen/Core>
#include <vector>

#include "field/face_system.h"
#include "field/grid.h"
#include "field/linear_solver.h"
#include "field/tank_green.h"

namespace shoal::field {

/// The faces that carry the bodies' scattering source, from a FaceSystem.
struct BodyFaces {
  struct Face {
    int axis = 0;                                   ///< 0, 1, 2
    Eigen::Vector3d lo = Eigen::Vector3d::Zero();   ///< low corner, relative to the tank [m]
    double weight = 0;                              ///< 1 - rho_f
    int low_cell = -1;   ///< active cell below the face, or -1
    int high_cell = -1;  ///< active cell above, or -1
    /// Potential form (rho > 1): indices into `potential_cells` of the two cells, else -1.
    int low_point = -1, high_point = -1;
  };
  std::vector<Face> faces;
  /// Cells whose centre potential the conductor faces use, and the centres (relative) [m].
  std::vector<int> potential_cells;
  std::vector<Eigen::Vector3d> potential_centres;
  /// Bounding box of the faces (relative to the tank) [m]; empty when there are no faces.
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
  bool empty() const { return faces.empty(); }
};

/// Finds the interior faces with rho_f != 1 next to an active cell. water_conductance =
/// sigma_water h (3D) or sigma_water d (2D).
BodyFaces FindBodyFaces(const Grid& grid, const FaceSystem& system, double water_conductance);

/// b [A] for `sources`: unit currents of the given signs (+1 into E+, -1 out at E-) at the
/// prepared sources (TankGreen::Prepare), over `faces`. Each source's smooth remainder is
/// tabulated over the faces' box. `grid` gives the cells (a face of a cell containing a source
/// keeps its exact current). Terms sorted by cell, one per cell, summing to exactly 0. The face
/// currents are computed in parallel, the sums in face order: bitwise the same for any thread
/// count.
SparseCells ScatteringSource(const TankGreen& green,
                             const Grid& grid,
                             const BodyFaces& faces,
                             const std::vector<const TankGreen::Source*>& sources,
                             const std::vector<double>& signs,
                             double face_extent);

}  // namespace shoal::field
