#include "field/scattering_source.h"

#include <algorithm>
#include <cmath>

namespace shoal::field {

BodyFaces FindBodyFaces(const Grid& grid, const FaceSystem& s, double water_conductance) {
  BodyFaces out;
  const int nx = s.nx, ny = s.ny, nz = s.nz;
  const int axes = grid.is_2d() ? 2 : 3;
  const int dims[3] = {nx, ny, nz};
  auto face_g = [&](int a, int i, int j, int k) {
    return a == 0 ? s.gx[s.XFace(i, j, k)] : a == 1 ? s.gy[s.YFace(i, j, k)] : s.gz[s.ZFace(i, j, k)];
  };
  const double h = grid.h;
  std::vector<int> point_of(s.num_cells(), -1);
  auto point = [&](int c) {
    if (point_of[c] < 0) {
      point_of[c] = static_cast<int>(out.potential_cells.size());
      out.potential_cells.push_back(c);
      const auto ijk = grid.CellIjk(c);
      out.potential_centres.emplace_back((ijk[0] + 0.5) * h, (ijk[1] + 0.5) * h,
                                         grid.is_2d() ? 0.0 : (ijk[2] + 0.5) * h);
    }
    return point_of[c];
  };
  bool any = false;
  for (int a = 0; a < axes; ++a) {
    const int fx = nx + (a == 0), fy = ny + (a == 1), fz = nz + (a == 2);
    for (int k = 0; k < fz; ++k)
      for (int j = 0; j < fy; ++j)
        for (int i = 0; i < fx; ++i) {
          const int f[3] = {i, j, k};
          if (f[a] == 0 || f[a] == dims[a]) continue;  // walls: J = 0
          const double g = face_g(a, i, j, k);
          if (g == water_conductance) continue;
          int lo[3] = {i, j, k};
          lo[a] -= 1;
          const int cl = s.CellIndex(lo[0], lo[1], lo[2]), ch = s.CellIndex(i, j, k);
          if (!s.active[cl] && !s.active[ch]) continue;
          BodyFaces::Face face;
          face.axis = a;
          face.lo = Eigen::Vector3d(i * h, j * h, grid.is_2d() ? 0.0 : k * h);
          face.weight = 1 - g / water_conductance;
          face.low_cell = s.active[cl] ? cl : -1;
          face.high_cell = s.active[ch] ? ch : -1;
          if (g > water_conductance) {  // conductor: both cells are active (g > 0)
            face.low_point = point(cl);
            face.high_point = point(ch);
          }
          out.faces.push_back(face);
          Eigen::Vector3d centre = face.lo;
          for (int b = 0; b < axes; ++b) {
            if (b != a) centre[b] += 0.5 * h;
          }
          if (!any) {
            out.lo = out.hi = centre;
            any = true;
          } else {
            out.lo = out.lo.cwiseMin(centre);
            out.hi = out.hi.cwiseMax(centre);
          }
        }
  }
  // The potential form needs the cell centres inside the table too.
  for (const Eigen::Vector3d& c : out.potential_centres) {
    out.lo = out.lo.cwiseMin(c);
    out.hi = out.hi.cwiseMax(c);
  }
  return out;
}

SparseCells ScatteringSource(const TankGreen& green,
                             const Grid& grid,
                             const BodyFaces& faces,
                             const std::vector<const TankGreen::Source*>& sources,
                             const std::vector<double>& signs,
                             double face_extent) {
  SparseCells b;
  if (faces.empty() || sources.empty()) return b;
  const int ns = static_cast<int>(sources.size());
  std::vector<TankGreen::SmoothTable> tables(ns);
  for (int i = 0; i < ns; ++i) tables[i] = green.Tabulate(*sources[i], faces.lo, faces.hi);
  // Cells that contain a source (their faces keep exact currents).
  std::vector<int> source_cell(ns);
  for (int i = 0; i < ns; ++i) {
    int ijk[3] = {0, 0, 0};
    const int dims[3] = {grid.nx, grid.ny, grid.nz};
    for (int a = 0; a < (grid.is_2d() ? 2 : 3); ++a) {
      ijk[a] = std::clamp(static_cast<int>(std::floor(sources[i]->p[a] / grid.h)), 0, dims[a] - 1);
    }
    source_cell[i] = grid.CellIndex(ijk[0], ijk[1], ijk[2]);
  }
  auto holds_source = [&](int c) {
    return std::find(source_cell.begin(), source_cell.end(), c) != source_cell.end();
  };
  // phi_s at the conductor faces' cell centres (superposed sources) [V per A].
  const long np = static_cast<long>(faces.potential_cells.size());
  std::vector<double> phi(np, 0.0);
#pragma omp parallel for schedule(static)
  for (long p = 0; p < np; ++p) {
    if (holds_source(faces.potential_cells[p])) continue;  // unused (exact currents there)
    double v = 0;
    for (int i = 0; i < ns; ++i) {
      v += signs[i] * green.GreenFromTable(faces.potential_centres[p], *sources[i], tables[i]);
    }
    phi[p] = v;
  }
  const double g_over_sigma = grid.is_2d() ? grid.sheet_depth : grid.h;  // g_water / sigma
  const double g_water = green.sigma() * g_over_sigma;
  const long nf = static_cast<long>(faces.faces.size());
  std::vector<double> current(nf);
#pragma omp parallel for schedule(static)
  for (long f = 0; f < nf; ++f) {
    const BodyFaces::Face& face = faces.faces[f];
    double j = 0;
    if (face.low_point >= 0 && !holds_source(face.low_cell) && !holds_source(face.high_cell)) {
      j = g_water * (phi[face.low_point] - phi[face.high_point]);
    } else {
      for (int i = 0; i < ns; ++i) {
        j += signs[i] * green.FaceCurrent(*sources[i], tables[i], face.axis, face.lo, face_extent);
      }
    }
    current[f] = face.weight * j;
  }
  // Outward currents: + for the cell below the face, - for the cell above. Faces with one
  // active cell (an insulator's boundary) leave a net current: collect it.
  b.reserve(2 * nf);
  double one_sided = 0;
  std::vector<int> boundary;
  for (long f = 0; f < nf; ++f) {
    const BodyFaces::Face& face = faces.faces[f];
    if (face.low_cell >= 0) b.emplace_back(face.low_cell, current[f]);
    if (face.high_cell >= 0) b.emplace_back(face.high_cell, -current[f]);
    if (face.low_cell < 0 || face.high_cell < 0) {
      one_sided += face.low_cell >= 0 ? current[f] : -current[f];
      boundary.push_back(face.low_cell >= 0 ? face.low_cell : face.high_cell);
    }
  }
  std::sort(boundary.begin(), boundary.end());
  boundary.erase(std::unique(boundary.begin(), boundary.end()), boundary.end());
  // The exact currents into a closed insulator add up to 0 for a pair; spread what quadrature
  // leaves over the insulator's boundary cells (zero-sum b: no ground dependence).
  if (!boundary.empty()) {
    const double share = one_sided / static_cast<double>(boundary.size());
    for (int c : boundary) b.emplace_back(c, -share);
  }
  // One term per cell, in cell order (stable: the sum per cell runs in face order).
  std::stable_sort(b.begin(), b.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  SparseCells merged;
  merged.reserve(b.size());
  for (const auto& [c, w] : b) {
    if (!merged.empty() && merged.back().first == c) {
      merged.back().second += w;
    } else {
      merged.emplace_back(c, w);
    }
  }
  return merged;
}

}  // namespace shoal::field
