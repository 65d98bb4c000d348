#pragma once
/// Cell-centred fields as VTK XML image data (.vti), readable by ParaView and VTK's
/// vtkXMLImageDataReader, written atomically (temp file + rename).
///
/// The image has (nx + 1) x (ny + 1) x (nz + 1) points with spacing h (z spacing = the sheet
/// depth in 2D, one layer of cells) and origin at the tank's low corner; every array is
/// CellData in the grid's cell order (x fastest), which is also VTK's order. The values are
/// stored exactly: Float64, little endian, raw binary in one appended block (each array a
/// UInt64 byte count then its values), so a reader gets back the solver's own doubles.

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

/// The arrays of one solve, named as the scene format names the quantities:
///   potential [V], field = -grad phi [V/m] (3 components), current_density [A/m^2] (3),
///   conductivity [S/m] (the cell's sigma; 0 in insulators), active (1 = an unknown of the
///   system, 0 = dropped: insulator or sealed pocket).
std::vector<VtiCellArray> FieldArrays(const Grid& grid,
                                      const CellFields& fields,
                                      const ConductivityMap& map);

/// Writes FieldArrays plus `extra` arrays.
void WriteFieldsVti(const std::filesystem::path& path,
                    const Grid& grid,
                    const CellFields& fields,
                    const ConductivityMap& map,
                    const std::vector<VtiCellArray>& extra = {});

}  // namespace shoal::field
