#pragma once
/// The assembled cell-centred finite-volume operator of div(sigma grad phi) on a structured
/// grid, in the structured form that every linear solver of field/ consumes (CHOLMOD through
/// a CSC matrix, hypre's Struct interface through stencils).
///
/// Cell (i, j, k) has linear index c = i + nx * (j + ny * k); a 2D sheet has nz = 1.
/// The operator is A phi = b with, for each active cell c,
///   (A phi)_c = sum over faces f of c: g_f (phi_c - phi_neighbour) + [c == ground] g0 phi_c,
/// where g_f [S] is the face conductance (harmonic mean of the two half-cell conductances
/// times the open face area; 0 on walls and on faces closed by insulators). The ground tie
/// g0 removes the pure-Neumann null space and keeps A symmetric positive definite.

#include <cstdint>
#include <vector>

namespace shoal::field {

struct FaceSystem {
  int nx = 0, ny = 0, nz = 1;  ///< cells per axis (nz = 1 for a 2D sheet)
  /// x-faces: (nx + 1) * ny * nz entries, face (i, j, k) sits at the low-x side of cell i,
  /// index i + (nx + 1) * (j + ny * k). Wall faces (i = 0, i = nx) are 0. [S]
  std::vector<double> gx;
  /// y-faces: nx * (ny + 1) * nz entries, index i + nx * (j + (ny + 1) * k). [S]
  std::vector<double> gy;
  /// z-faces: nx * ny * (nz + 1) entries, index i + nx * (j + ny * k). Empty when nz = 1. [S]
  std::vector<double> gz;
  /// 1 if the cell is an unknown; 0 if it lies wholly inside an insulator (dropped).
  std::vector<uint8_t> active;
  int ground_cell = 0;             ///< linear index of the grounded cell (must be active)
  double ground_conductance = 0;   ///< g0 [S] tying ground_cell to 0 V

  int num_cells() const { return nx * ny * nz; }
  int CellIndex(int i, int j, int k) const { return i + nx * (j + ny * k); }
  int XFace(int i, int j, int k) const { return i + (nx + 1) * (j + ny * k); }
  int YFace(int i, int j, int k) const { return i + nx * (j + (ny + 1) * k); }
  int ZFace(int i, int j, int k) const { return i + nx * (j + ny * k); }
};

}  // namespace shoal::field
