#pragma once
/// Cell-centred fields as VTK XML image data (.vti, ASCII), readable by ParaView, written
/// atomically (temp file + rename).
///
/// The image has (nx + 1) x (ny + 1) x (nz + 1) points with spacing h (z spacing = sheet
/// depth in 2D) and origin at the tank's low corner; every array is CellData in the grid's
/// cell order (x fastest), which is also VTK's order.

#include <filesystem>
#include <string>
#include <vector>

#include "field/conductivity_map.h"
#include "field/field_solver.h"
#include "field/grid.h"

namespace shoal::field {

/// One named cell array: `components` values per cell, cell-major (value c * components + k).
struct VtiCellArray {
  std::string name;
  int components = 1;  ///< 1 (scalar) or 3 (vector)
  std::vector<double> values;
};

/// Writes the arrays. Throws InputError naming the path if it cannot be written, and
/// InputError if an array's size is not components * num_cells or a name is empty.
void WriteVti(const std::filesystem::path& path,
              const Grid& grid,
              const std::vector<VtiCellArray>& arrays);

/// Writes phi [V], E [V/m], J [A/m^2], sigma [S/m] and cell_state of a solve.
void WriteFieldsVti(const std::filesystem::path& path,
                    const Grid& grid,
                    const CellFields& fields,
                    const ConductivityMap& map);

}  // namespace shoal::field
