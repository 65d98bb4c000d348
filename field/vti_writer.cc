#include "field/vti_writer.h"

#include <fmt/format.h>

#include "common/atomic_file.h"
#include "common/error.h"

namespace shoal::field {

void WriteVti(const std::filesystem::path& path,
              const Grid& grid,
              const std::vector<VtiCellArray>& arrays) {
  const size_t n = static_cast<size_t>(grid.num_cells());
  for (const VtiCellArray& a : arrays) {
    if (a.name.empty()) throw InputError(fmt::format("{}: a VTK array has no name", path.string()));
    if ((a.components != 1 && a.components != 3) || a.values.size() != a.components * n) {
      throw InputError(fmt::format("{}: VTK array '{}' has {} values for {} cells x {} components",
                                   path.string(), a.name, a.values.size(), n, a.components));
    }
  }
  const double dz = grid.is_2d() ? grid.sheet_depth : grid.h;
  std::string out;
  out += "<?xml version=\"1.0\"?>\n";
  out += "<VTKFile type=\"ImageData\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
  const std::string extent = fmt::format("0 {} 0 {} 0 {}", grid.nx, grid.ny, grid.nz);
  out += fmt::format(
      "  <ImageData WholeExtent=\"{}\" Origin=\"{:.17g} {:.17g} {:.17g}\""
      " Spacing=\"{:.17g} {:.17g} {:.17g}\">\n",
      extent, grid.origin_W.x(), grid.origin_W.y(), grid.origin_W.z(), grid.h, grid.h, dz);
  out += fmt::format("    <Piece Extent=\"{}\">\n      <CellData>\n", extent);
  for (const VtiCellArray& a : arrays) {
    out += fmt::format(
        "        <DataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"{}\""
        " format=\"ascii\">\n",
        a.name, a.components);
    for (size_t i = 0; i < a.values.size(); ++i) {
      out += fmt::format("{:.17g}", a.values[i]);
      out += (i + 1) % 6 == 0 || i + 1 == a.values.size() ? '\n' : ' ';
    }
    out += "        </DataArray>\n";
  }
  out += "      </CellData>\n    </Piece>\n  </ImageData>\n</VTKFile>\n";
  WriteFileAtomic(path, out);
}

void WriteFieldsVti(const std::filesystem::path& path,
                    const Grid& grid,
                    const CellFields& fields,
                    const ConductivityMap& map) {
  const size_t n = static_cast<size_t>(grid.num_cells());
  std::vector<VtiCellArray> arrays(5);
  arrays[0] = {"phi", 1,
               std::vector<double>(fields.phi.data(), fields.phi.data() + fields.phi.size())};
  arrays[1] = {"E", 3, std::vector<double>(fields.E.data(), fields.E.data() + fields.E.size())};
  arrays[2] = {"J", 3, std::vector<double>(fields.J.data(), fields.J.data() + fields.J.size())};
  arrays[3] = {"sigma", 1, map.cell_sigma};
  arrays[4].name = "cell_state";
  arrays[4].values.resize(n);
  for (size_t c = 0; c < n && c < map.cell_state.size(); ++c) {
    arrays[4].values[c] = static_cast<double>(map.cell_state[c]);
  }
  WriteVti(path, grid, arrays);
}

}  // namespace shoal::field
