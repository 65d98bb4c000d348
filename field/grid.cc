#include "field/grid.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <string>

namespace shoal::field {

Eigen::Vector3d Grid::size() const { return {nx * h, ny * h, is_2d() ? sheet_depth : nz * h}; }

Eigen::Vector3d Grid::CellCentre_W(int i, int j, int k) const {
  const double z = is_2d() ? 0.5 * sheet_depth : (k + 0.5) * h;
  return origin_W + Eigen::Vector3d((i + 0.5) * h, (j + 0.5) * h, z);
}

bool Grid::Contains_W(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d local = p_W - origin_W;
  const Eigen::Vector3d extent = size();
  for (int a = 0; a < 3; ++a) {
    if (!(local[a] >= 0 && local[a] <= extent[a])) return false;
  }
  return true;
}

Grid MakeTankGrid(const Eigen::Vector3d& origin_W,
                  const Eigen::Vector3d& size,
                  double h,
                  bool two_d,
                  const SourceLocation& where) {
  if (!std::isfinite(h) || h <= 0) {
    throw InputError(where, fmt::format("cell_size = {} m; must be > 0 and finite", h));
  }
  if (!origin_W.allFinite()) throw InputError(where, "tank origin must be finite");
  static const char* kAxis[3] = {"x", "y", "z"};
  int n[3] = {1, 1, 1};
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(size[a]) || size[a] <= 0) {
      throw InputError(
          where, fmt::format("tank size {} = {} m; must be > 0 and finite", kAxis[a], size[a]));
    }
    if (two_d && a == 2) break;
    const double cells = size[a] / h;
    const double rounded = std::round(cells);
    if (rounded < 1 || std::abs(cells - rounded) > 1e-6) {
      throw InputError(where, fmt::format("tank size {} = {} m is {:.6g} cells of cell_size {} m;"
                                          " it must be a whole number >= 1 of cells",
                                          kAxis[a], size[a], cells, h));
    }
    if (rounded > std::numeric_limits<int>::max()) {
      throw InputError(where, fmt::format("tank size {} = {} m is {:.3g} cells; too many", kAxis[a],
                                          size[a], cells));
    }
    n[a] = static_cast<int>(rounded);
  }
  Grid grid;
  grid.nx = n[0];
  grid.ny = n[1];
  grid.nz = two_d ? 1 : n[2];
  grid.h = h;
  grid.origin_W = origin_W;
  grid.sheet_depth = two_d ? size[2] : 0.0;
  if (grid.num_cells() > std::numeric_limits<int>::max()) {
    throw InputError(where, fmt::format("grid {} x {} x {} = {} cells exceeds the limit of"
                                        " 2^31 - 1 cells; use a larger cell_size",
                                        grid.nx, grid.ny, grid.nz, grid.num_cells()));
  }
  return grid;
}

}  // namespace shoal::field
