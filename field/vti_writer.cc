#include "field/vti_writer.h"

#include <fmt/format.h>

#include <cstdint>
#include <cstring>

#include "common/atomic_file.h"
#include "common/error.h"
#include "common/number_format.h"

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
  auto num = [](double v) { return FormatShortest(v); };
  std::string out;
  out += "<?xml version=\"1.0\"?>\n";
  out += "<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n";
  const std::string extent = fmt::format("0 {} 0 {} 0 {}", grid.nx, grid.ny, grid.nz);
  out += fmt::format("  <ImageData WholeExtent=\"{}\" Origin=\"{} {} {}\" Spacing=\"{} {} {}\">\n",
                     extent, num(grid.origin_W.x()), num(grid.origin_W.y()),
                     num(grid.origin_W.z()), num(grid.h), num(grid.h), num(dz));
  out += fmt::format("    <Piece Extent=\"{}\">\n      <CellData>\n", extent);
  uint64_t offset = 0;
  for (const VtiCellArray& a : arrays) {
    out += fmt::format(
        "        <DataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"{}\""
        " format=\"appended\" offset=\"{}\"/>\n",
        a.name, a.components, offset);
    offset += sizeof(uint64_t) + a.values.size() * sizeof(double);
  }
  out += "      </CellData>\n    </Piece>\n  </ImageData>\n  <AppendedData encoding=\"raw\">\n   _";
  static_assert(sizeof(double) == 8);
  for (const VtiCellArray& a : arrays) {
    const uint64_t bytes = a.values.size() * sizeof(double);
    char head[8];
    std::memcpy(head, &bytes, 8);  // x86-64 and every target we build for are little endian
    out.append(head, 8);
    out.append(reinterpret_cast<const char*>(a.values.data()), bytes);
  }
  out += "\n  </AppendedData>\n</VTKFile>\n";
  WriteFileAtomic(path, out);
}

std::vector<VtiCellArray> FieldArrays(const Grid& grid,
                                      const CellFields& fields,
                                      const ConductivityMap& map) {
  const size_t n = static_cast<size_t>(grid.num_cells());
  std::vector<VtiCellArray> arrays(5);
  arrays[0] = {"potential", 1,
               std::vector<double>(fields.phi.data(), fields.phi.data() + fields.phi.size())};
  arrays[1] = {"field", 3, std::vector<double>(fields.E.data(), fields.E.data() + fields.E.size())};
  arrays[2] = {"current_density", 3,
               std::vector<double>(fields.J.data(), fields.J.data() + fields.J.size())};
  arrays[3] = {"conductivity", 1, map.cell_sigma};
  arrays[3].values.resize(n, 0.0);
  arrays[4].name = "active";
  arrays[4].values.assign(n, 0.0);
  for (size_t c = 0; c < n && c < map.system.active.size(); ++c) {
    arrays[4].values[c] = map.system.active[c];
  }
  return arrays;
}

void WriteFieldsVti(const std::filesystem::path& path,
                    const Grid& grid,
                    const CellFields& fields,
                    const ConductivityMap& map,
                    const std::vector<VtiCellArray>& extra) {
  std::vector<VtiCellArray> arrays = FieldArrays(grid, fields, map);
  arrays.insert(arrays.end(), extra.begin(), extra.end());
  WriteVti(path, grid, arrays);
}

}  // namespace shoal::field
