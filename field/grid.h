#pragma once
/// The structured grid of a rectangular tank: cubic cells of edge h (square cells in 2D).
///
/// A 3D grid covers the tank [origin, origin + size] with nx * ny * nz cells. A 2D grid is a
/// sheet of water of depth `sheet_depth` (the tank's z extent): nz = 1, cell centres lie at
/// mid-depth, and every face conductance is scaled by the depth (current flows in-plane only).
/// Cell (i, j, k) has the linear index i + nx * (j + ny * k), as in FaceSystem.

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "common/error.h"

namespace shoal::field {

struct Grid {
  int nx = 0, ny = 0, nz = 1;                          ///< cells per axis (nz = 1 in 2D)
  double h = 0;                                        ///< cell edge [m]
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();  ///< low corner of the tank, world [m]
  double sheet_depth = 0;                              ///< 2D: water depth [m] (> 0); 3D: 0

  bool is_2d() const { return sheet_depth > 0; }
  /// nx * ny * nz, computed in 64 bits (a grid may be too large for an int index).
  int64_t num_cells() const { return int64_t{nx} * ny * nz; }
  int CellIndex(int i, int j, int k) const { return i + nx * (j + ny * k); }
  /// Inverse of CellIndex: {i, j, k}.
  std::array<int, 3> CellIjk(int c) const { return {c % nx, (c / nx) % ny, c / (nx * ny)}; }
  /// Tank size along x, y, z [m] (z = sheet_depth in 2D).
  Eigen::Vector3d size() const;
  /// World position of the centre of cell (i, j, k) [m] (mid-depth in 2D).
  Eigen::Vector3d CellCentre_W(int i, int j, int k) const;
  /// True if p_W lies inside the tank (closed box).
  bool Contains_W(const Eigen::Vector3d& p_W) const;
};

/// Builds the grid of the tank [origin_W, origin_W + size] with cell edge h. `two_d` makes a
/// sheet of depth size.z(). Throws InputError (prefixed by `where`) when h or a size is not
/// positive and finite, when a size is not a whole number of cells (within 1e-6 of a cell),
/// or when the grid has more than 2^31 - 1 cells.
Grid MakeTankGrid(const Eigen::Vector3d& origin_W,
                  const Eigen::Vector3d& size,
                  double h,
                  bool two_d,
                  const SourceLocation& where = {});

}  // namespace shoal::field
