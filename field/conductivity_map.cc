#include "field/conductivity_map.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

namespace shoal::field {

void RasterOptions::Validate() const {
  if (subsamples < 2 || subsamples > 16) {
    throw InputError(fmt::format("raster.subsamples = {}; must be in [2, 16]", subsamples));
  }
  if (!(max_conductivity_contrast >= 10 && max_conductivity_contrast <= 1e8)) {
    throw InputError(fmt::format("raster.max_conductivity_contrast = {}; must be in [10, 1e8]",
                                 max_conductivity_contrast));
  }
  if (ground_point_W && !ground_point_W->allFinite()) {
    throw InputError("raster.ground_point must be finite");
  }
}

namespace {

constexpr int kMaxSubsamples = 16;  // RasterOptions::subsamples range, upper end

// A shape as the rasteriser sees it: conductivity after the contrast cap, insulator flag.
struct Material {
  const Shape* shape;
  double sigma;  // [S/m], 0 for insulators
  bool insulator;
};

// Where an entity (a face or a cell) lies and what to sample.
struct EntityGeometry {
  Eigen::Vector3d centre_W;
  std::array<bool, 3> box_axes;   // axes spanned by the dual box / cell (extent h)
  std::array<bool, 3> face_axes;  // axes spanned by the face (extent h); unused for cells
};

// Fractions of one sampled region.
struct Fractions {
  double insulator = 0;           // volume (or area) fraction inside insulators
  std::vector<double> conductor;  // per candidate conductor
};

class Sampler {
 public:
  Sampler(const std::vector<Material>& materials, double h, int s)
      : materials_(materials), h_(h), s_(s), delta_(h / s) {}

  // Occupancy of a point at signed distance d: the integral of a hat of half-width delta
  // (the sample spacing), a C1 step from 1 (d <= -delta) to 0 (d >= delta). Shifted copies
  // on the sample lattice sum to a linear function, so plane fractions are exact.
  double Occupancy(double d) const {
    const double u = d / delta_;
    if (u <= -1) return 1.0;
    if (u >= 1) return 0.0;
    return u < 0 ? 1.0 - 0.5 * (u + 1) * (u + 1) : 0.5 * (1 - u) * (1 - u);
  }

  // Samples the region spanned by `axes` around `centre`: a regular lattice with spacing
  // h / s. Candidates are material indices; `conductor_slots[m]` maps a candidate to its
  // slot in Fractions::conductor (or -1 for insulators).
  Fractions Sample(const Eigen::Vector3d& centre,
                   const std::array<bool, 3>& axes,
                   const std::vector<int>& candidates,
                   bool need_conductors) const {
    Fractions f;
    f.conductor.assign(candidates.size(), 0.0);
    // Quick classification with the circumradius of the region.
    double reach2 = 0;
    for (int a = 0; a < 3; ++a) reach2 += axes[a] ? 0.25 * h_ * h_ : 0.0;
    const double reach = std::sqrt(reach2) + delta_;
    std::vector<int> partial;
    std::vector<double> full(candidates.size(), 0.0);
    for (size_t c = 0; c < candidates.size(); ++c) {
      const Material& m = materials_[candidates[c]];
      if (!m.insulator && !need_conductors) continue;
      const double d = SignedDistance(*m.shape, centre);
      if (d >= reach) continue;
      if (d <= -reach) {
        full[c] = 1.0;
      } else {
        partial.push_back(static_cast<int>(c));
      }
    }
    // Fully covered by an insulator: nothing else matters.
    for (size_t c = 0; c < candidates.size(); ++c) {
      if (full[c] > 0 && materials_[candidates[c]].insulator) {
        f.insulator = 1.0;
        return f;
      }
    }
    if (partial.empty()) {
      // Whole region in (at most) one conductor, first in order.
      for (size_t c = 0; c < candidates.size(); ++c) {
        if (full[c] > 0) {
          f.conductor[c] = 1.0;
          break;
        }
      }
      return f;
    }
    const int n0 = axes[0] ? s_ : 1, n1 = axes[1] ? s_ : 1, n2 = axes[2] ? s_ : 1;
    std::vector<double> occ(candidates.size());
    double total = 0;
    for (int i2 = 0; i2 < n2; ++i2) {
      for (int i1 = 0; i1 < n1; ++i1) {
        for (int i0 = 0; i0 < n0; ++i0) {
          const int idx[3] = {i0, i1, i2};
          Eigen::Vector3d p = centre;
          for (int a = 0; a < 3; ++a) {
            if (axes[a]) p[a] += ((idx[a] + 0.5) / s_ - 0.5) * h_;
          }
          std::copy(full.begin(), full.end(), occ.begin());
          for (int c : partial)
            occ[c] = Occupancy(SignedDistance(*materials_[candidates[c]].shape, p));
          // Union of insulators first, then conductors in order fill what is left.
          double ins = 0;
          for (size_t c = 0; c < candidates.size(); ++c) {
            if (materials_[candidates[c]].insulator) ins = std::max(ins, occ[c]);
          }
          double remaining = 1.0 - ins;
          f.insulator += ins;
          for (size_t c = 0; c < candidates.size(); ++c) {
            if (materials_[candidates[c]].insulator || !need_conductors) continue;
            const double take = std::min(occ[c], remaining);
            remaining -= take;
            f.conductor[c] += take;
          }
          total += 1.0;
        }
      }
    }
    f.insulator /= total;
    for (double& v : f.conductor) v /= total;
    return f;
  }

  // Effective conductivity [S/m] of the dual box of a face normal to `axis` (the h^3 box
  // centred on the face; a prism of the sheet depth in 2D), from its s^3 (s^2) samples: the
  // dissipation-matched scalar of the file comment,
  //   sigma = ((1 - <n_a^2>) M + D^2 <n_a^2> H) / ((1 - <n_a^2>) + D^2 <n_a^2>),
  //   D = sigma_c / H,
  // with M the arithmetic mean of the samples, H their harmonic mean across the face
  // (extrapolated to a zero transverse footprint), sigma_c the conductors' mean conductivity
  // in the box and <n_a^2> the mean squared axis component of the interface normal. Exact
  // for interfaces normal (H) or parallel (M) to the axis. Each sample mixes by occupancy o:
  // o sigma_c + (1 - o) sigma_w into M, o / sigma_c + (1 - o) / sigma_w into H. Insulators
  // count as water here (the open-area fraction handles them).
  double FaceConductivity(const Eigen::Vector3d& centre,
                          int axis,
                          const std::vector<int>& candidates,
                          double sigma_water,
                          bool two_d) const {
    const int b = (axis + 1) % 3, c = (axis + 2) % 3;
    const int n_b = (two_d && b == 2) ? 1 : s_, n_c = (two_d && c == 2) ? 1 : s_;
    const int dirs[3] = {axis, b, c};  // lattice index d runs along world axis dirs[d]
    const int counts[3] = {s_, n_b, n_c};
    double sum_sigma = 0, sum_rho = 0;  // of the samples' mixed conductivity, resistivity
    // Column resistivities (mean along the axis) against the squared transverse offset q of
    // the column, for the zero-footprint extrapolation of H (see the file comment).
    double sum_r = 0, sum_rq = 0, sum_q = 0, sum_qq = 0;
    double r_min = std::numeric_limits<double>::infinity(), r_max = 0;
    double conductor_occupancy = 0, conductor_sigma = 0;  // sum of o, sum of o sigma_c
    // The samples' mixed conductivities, for the interface orientation below.
    std::array<double, kMaxSubsamples * kMaxSubsamples * kMaxSubsamples> samples;
    for (int ic = 0; ic < n_c; ++ic) {
      for (int ib = 0; ib < n_b; ++ib) {
        double column_rho = 0;
        for (int ia = 0; ia < s_; ++ia) {
          const int idx[3] = {ia, ib, ic};
          Eigen::Vector3d p = centre;
          double offset[3] = {0, 0, 0};  // in units of h
          for (int d = 0; d < 3; ++d) {
            if (counts[d] > 1) offset[d] = (idx[d] + 0.5) / s_ - 0.5;
            p[dirs[d]] += offset[d] * h_;
          }
          double remaining = 1.0, sigma = 0, rho = 0;
          for (int m : candidates) {
            const Material& mat = materials_[m];
            if (mat.insulator) continue;
            const double take = std::min(remaining, Occupancy(SignedDistance(*mat.shape, p)));
            sigma += take * mat.sigma;
            rho += take / mat.sigma;
            remaining -= take;
            conductor_occupancy += take;
            conductor_sigma += take * mat.sigma;
          }
          sigma += remaining * sigma_water;
          rho += remaining / sigma_water;
          sum_sigma += sigma;
          sum_rho += rho;
          column_rho += rho / s_;
          samples[ia + s_ * (ib + n_b * ic)] = sigma;
        }
        const double ob = n_b > 1 ? (ib + 0.5) / s_ - 0.5 : 0.0;
        const double oc = n_c > 1 ? (ic + 0.5) / s_ - 0.5 : 0.0;
        const double q = ob * ob + oc * oc;
        sum_r += column_rho;
        sum_rq += column_rho * q;
        sum_q += q;
        sum_qq += q * q;
        r_min = std::min(r_min, column_rho);
        r_max = std::max(r_max, column_rho);
      }
    }
    if (conductor_occupancy <= 0) return sigma_water;
    const double count = static_cast<double>(s_) * n_b * n_c;
    const double mean = sum_sigma / count;  // M [S/m]
    // H [S/m]: the columns' mean resistivity fitted as r0 + k q (least squares; linear terms
    // in the offsets drop out on the symmetric lattice) and taken at q = 0, clamped to the
    // columns' range. Removes the O(h^2 / R) bias of the box mean at a surface of curvature
    // radius R. With s = 2 every column has the same q and this is the plain mean.
    const double columns = static_cast<double>(n_b) * n_c;
    const double var_q = sum_qq / columns - (sum_q / columns) * (sum_q / columns);
    double rho0 = sum_r / columns;
    if (var_q > 1e-12) {
      const double k = (sum_rq / columns - rho0 * sum_q / columns) / var_q;
      rho0 = std::clamp(rho0 - k * sum_q / columns, r_min, r_max);
    }
    const double harmonic = 1.0 / rho0;
    const double sigma_c = conductor_sigma / conductor_occupancy;
    // <n_a^2> over the interface in the box: the share of the axis in the sum of squared
    // sample differences (sum over the box of (d sigma / dx_d)^2 per direction d). Exact for a
    // plane; for a curved interface the mean over its normals in the box (the least-squares
    // scalar of a box holding several orientations), which keeps the rule smooth where a
    // curved surface turns parallel to the axis.
    double squares[3] = {0, 0, 0};
    const int strides[3] = {1, s_, s_ * n_b};
    for (int ic = 0; ic < n_c; ++ic)
      for (int ib = 0; ib < n_b; ++ib)
        for (int ia = 0; ia < s_; ++ia) {
          const int idx[3] = {ia, ib, ic};
          const int i = ia + s_ * (ib + n_b * ic);
          for (int d = 0; d < 3; ++d) {
            if (idx[d] + 1 >= counts[d]) continue;
            const double diff = samples[i + strides[d]] - samples[i];
            squares[d] += diff * diff;
          }
        }
    const double total_squares = squares[0] + squares[1] + squares[2];
    const double na2 = total_squares > 0 ? squares[0] / total_squares : 1.0;
    const double d = sigma_c / harmonic;
    const double w_h = d * d * na2, w_m = 1.0 - na2;
    return (w_m * mean + w_h * harmonic) / (w_m + w_h);
  }

 private:
  const std::vector<Material>& materials_;
  double h_;
  int s_;
  double delta_;
};

// Index range [lo, hi) of entities along one axis whose centres x = origin + (i + offset) h
// lie within [low, high].
std::pair<int, int> IndexRange(
    double low, double high, double origin, double h, double offset, int count) {
  const int lo = static_cast<int>(std::floor((low - origin) / h - offset));
  const int hi = static_cast<int>(std::ceil((high - origin) / h - offset)) + 1;
  return {std::clamp(lo, 0, count), std::clamp(hi, 0, count)};
}

// Candidate pairs (entity index, material index) for one entity family, grouped by entity.
struct Candidates {
  std::vector<int> entity;                  // unique entity indices, ascending
  std::vector<std::vector<int>> materials;  // per entity, ascending material indices
};

}  // namespace

ConductivityMap RasteriseConductivity(const Grid& grid,
                                      double sigma_water,
                                      const std::vector<Shape>& shapes,
                                      const RasterOptions& options) {
  options.Validate();
  const int nx = grid.nx, ny = grid.ny, nz = grid.nz;
  const bool two_d = grid.is_2d();
  const double h = grid.h;
  const int n = static_cast<int>(grid.num_cells());
  const double thickness = two_d ? grid.sheet_depth : h;  // face conductance = sigma * this
  const double z_mid = grid.origin_W.z() + 0.5 * grid.sheet_depth;

  ConductivityMap map;
  FaceSystem& sys = map.system;
  sys.nx = nx;
  sys.ny = ny;
  sys.nz = nz;
  sys.gx.assign(static_cast<size_t>(nx + 1) * ny * nz, 0.0);
  sys.gy.assign(static_cast<size_t>(nx) * (ny + 1) * nz, 0.0);
  if (!two_d) sys.gz.assign(static_cast<size_t>(nx) * ny * (nz + 1), 0.0);
  map.cell_sigma.assign(n, sigma_water);
  map.insulator_fraction.assign(n, 0.0f);
  map.cell_state.assign(n, CellState::kWater);

  // Materials after the contrast cap (both ends: below water / cap it is an insulator).
  std::vector<Material> materials;
  const double cap = options.max_conductivity_contrast;
  for (const Shape& s : shapes) {
    Material m{&s, s.conductivity, s.conductivity == 0};
    if (!m.insulator && s.conductivity > cap * sigma_water) {
      m.sigma = cap * sigma_water;
      ++map.clamped_shapes;
    } else if (!m.insulator && s.conductivity < sigma_water / cap) {
      m.sigma = 0;
      m.insulator = true;
      ++map.clamped_shapes;
    }
    materials.push_back(m);
  }

  // Interior faces start as plain water.
  const int num_axes = two_d ? 2 : 3;
  std::vector<double>* g[3] = {&sys.gx, &sys.gy, &sys.gz};
  const int fdims[3][3] = {{nx + 1, ny, nz}, {nx, ny + 1, nz}, {nx, ny, nz + 1}};
  for (int a = 0; a < num_axes; ++a) {
    const int d0 = fdims[a][0], d1 = fdims[a][1], d2 = fdims[a][2];
    for (int k = 0; k < d2; ++k)
      for (int j = 0; j < d1; ++j)
        for (int i = 0; i < d0; ++i) {
          const int idx[3] = {i, j, k};
          const bool wall = idx[a] == 0 || idx[a] == fdims[a][a] - 1;
          (*g[a])[i + d0 * (j + d1 * k)] = wall ? 0.0 : sigma_water * thickness;
        }
  }

  // Entity centres: faces of axis a sit at integer positions along a, cells at half.
  auto centre_of = [&](int family, int i, int j, int k) -> Eigen::Vector3d {
    double off[3] = {0.5, 0.5, 0.5};
    if (family < 3) off[family] = 0.0;
    Eigen::Vector3d p =
        grid.origin_W + Eigen::Vector3d((i + off[0]) * h, (j + off[1]) * h, (k + off[2]) * h);
    if (two_d) p.z() = z_mid;
    return p;
  };

  // Candidate lists per family (0..2 faces, 3 cells).
  std::array<Candidates, 4> cand;
  for (int family = 0; family < 4; ++family) {
    if (family < 3 && family >= num_axes) continue;
    const int d[3] = {family < 3 ? fdims[family][0] : nx, family < 3 ? fdims[family][1] : ny,
                      family < 3 ? fdims[family][2] : nz};
    std::vector<std::pair<int, int>> pairs;
    for (size_t m = 0; m < materials.size(); ++m) {
      auto [lo, hi] = BoundingBox_W(*materials[m].shape);
      int r[3][2];
      for (int a = 0; a < 3; ++a) {
        if (two_d && a == 2) {
          if (z_mid < lo.z() - h || z_mid > hi.z() + h)
            r[a][0] = r[a][1] = 0;
          else
            r[a][0] = 0, r[a][1] = 1;
          continue;
        }
        const double off = (family == a) ? 0.0 : 0.5;
        auto range = IndexRange(lo[a] - h, hi[a] + h, grid.origin_W[a], h, off, d[a]);
        r[a][0] = range.first;
        r[a][1] = range.second;
      }
      for (int k = r[2][0]; k < r[2][1]; ++k)
        for (int j = r[1][0]; j < r[1][1]; ++j)
          for (int i = r[0][0]; i < r[0][1]; ++i)
            pairs.emplace_back(i + d[0] * (j + d[1] * k), static_cast<int>(m));
    }
    std::sort(pairs.begin(), pairs.end());
    for (auto [e, m] : pairs) {
      if (cand[family].entity.empty() || cand[family].entity.back() != e) {
        cand[family].entity.push_back(e);
        cand[family].materials.emplace_back();
      }
      cand[family].materials.back().push_back(m);
    }
  }

  const Sampler sampler(materials, h, options.subsamples);
  const bool staircase = options.method == RasterMethod::kStaircase;

  // Staircase: the material at a point (sharp).
  auto sharp_sigma = [&](const Eigen::Vector3d& p, const std::vector<int>& list) {
    double best = sigma_water;
    for (int m : list) {
      if (SignedDistance(*materials[m].shape, p) < 0) {
        if (materials[m].insulator) return 0.0;
        best = materials[m].sigma;  // last conductor in order wins; insulators win over all
      }
    }
    return best;
  };

  // Cells: volume fractions (for drawing) and, in staircase mode, the sharp conductivity.
  std::vector<double> sharp_cell(staircase ? n : 0, sigma_water);
  {
    const Candidates& c = cand[3];
#pragma omp parallel for schedule(dynamic, 64)
    for (long e = 0; e < static_cast<long>(c.entity.size()); ++e) {
      const int cell = c.entity[e];
      const auto ijk = grid.CellIjk(cell);
      const Eigen::Vector3d p = centre_of(3, ijk[0], ijk[1], ijk[2]);
      if (staircase) {
        const double s = sharp_sigma(p, c.materials[e]);
        sharp_cell[cell] = s;
        map.cell_sigma[cell] = s;
        map.insulator_fraction[cell] = s == 0 ? 1.0f : 0.0f;
        continue;
      }
      const Fractions f = sampler.Sample(p, {true, true, !two_d}, c.materials[e], true);
      double sigma = (1.0 - f.insulator) * sigma_water;
      for (size_t k = 0; k < f.conductor.size(); ++k) {
        sigma += f.conductor[k] * (materials[c.materials[e][k]].sigma - sigma_water);
      }
      map.cell_sigma[cell] = sigma;
      map.insulator_fraction[cell] = static_cast<float>(f.insulator);
    }
  }

  // Faces.
  for (int a = 0; a < num_axes; ++a) {
    const Candidates& c = cand[a];
    const int d0 = fdims[a][0], d1 = fdims[a][1];
#pragma omp parallel for schedule(dynamic, 64)
    for (long e = 0; e < static_cast<long>(c.entity.size()); ++e) {
      const int face = c.entity[e];
      const int idx[3] = {face % d0, (face / d0) % d1, face / (d0 * d1)};
      if (idx[a] == 0 || idx[a] == fdims[a][a] - 1) continue;  // wall
      const Eigen::Vector3d p = centre_of(a, idx[0], idx[1], idx[2]);
      const std::vector<int>& list = c.materials[e];
      double conductance;
      if (staircase) {
        int lo[3] = {idx[0], idx[1], idx[2]};
        lo[a] -= 1;
        const double s0 = sharp_cell[grid.CellIndex(lo[0], lo[1], lo[2])];
        const double s1 = sharp_cell[grid.CellIndex(idx[0], idx[1], idx[2])];
        conductance = (s0 > 0 && s1 > 0) ? 2 * s0 * s1 / (s0 + s1) * thickness : 0.0;
      } else {
        std::array<bool, 3> face_axes = {true, true, !two_d};
        face_axes[a] = false;
        const Fractions fa = sampler.Sample(p, face_axes, list, false);
        const double open = 1.0 - fa.insulator;
        double sigma_eff = sigma_water;
        bool any_conductor = false;
        for (int m : list) any_conductor |= !materials[m].insulator;
        if (any_conductor && open > 0) {
          sigma_eff = sampler.FaceConductivity(p, a, list, sigma_water, two_d);
        }
        conductance = sigma_eff * open * thickness;
      }
      (*g[a])[face] = conductance;
    }
  }

  // Active cells: those whose faces carry more than kWeakCellFraction of a full water cell's
  // total conductance (see conductivity_map.h). Dropping a cell closes its faces, which may
  // weaken a neighbour below the threshold in turn, so repeat until nothing changes (a weak
  // cell lowers a neighbour's total by less than the threshold: this settles in a few passes).
  sys.active.assign(n, 1);
  auto face_of = [&](int a, int i, int j, int k) -> double& {
    if (a == 0) return sys.gx[sys.XFace(i, j, k)];
    if (a == 1) return sys.gy[sys.YFace(i, j, k)];
    return sys.gz[sys.ZFace(i, j, k)];
  };
  const double weak_limit = kWeakCellFraction * 2 * num_axes * sigma_water * thickness;
  for (bool changed = true; changed;) {
    changed = false;
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const int c = grid.CellIndex(i, j, k);
          if (!sys.active[c]) continue;
          double total = 0;
          for (int a = 0; a < num_axes; ++a) {
            int hi[3] = {i, j, k};
            hi[a] += 1;
            total += face_of(a, i, j, k) + face_of(a, hi[0], hi[1], hi[2]);
          }
          if (total > weak_limit) continue;
          sys.active[c] = 0;
          map.cell_state[c] = CellState::kInsulator;
          changed = true;
          for (int a = 0; a < num_axes; ++a) {
            int hi[3] = {i, j, k};
            hi[a] += 1;
            face_of(a, i, j, k) = 0;
            face_of(a, hi[0], hi[1], hi[2]) = 0;
          }
        }
  }

  // Connected components of active cells through open faces (deterministic BFS).
  std::vector<int> label(n, -1);
  std::vector<int> sizes;
  std::vector<int> first_cell;
  std::vector<int> queue;
  for (int start = 0; start < n; ++start) {
    if (!sys.active[start] || label[start] >= 0) continue;
    const int id = static_cast<int>(sizes.size());
    sizes.push_back(0);
    first_cell.push_back(start);
    queue.assign(1, start);
    label[start] = id;
    for (size_t q = 0; q < queue.size(); ++q) {
      const int c = queue[q];
      ++sizes[id];
      const auto ijk = grid.CellIjk(c);
      for (int a = 0; a < num_axes; ++a) {
        for (int side = 0; side < 2; ++side) {
          int nb[3] = {ijk[0], ijk[1], ijk[2]};
          nb[a] += side == 0 ? -1 : 1;
          if (nb[a] < 0 || nb[a] >= (a == 0 ? nx : a == 1 ? ny : nz)) continue;
          int f[3] = {ijk[0], ijk[1], ijk[2]};
          if (side == 1) f[a] += 1;
          if (!(face_of(a, f[0], f[1], f[2]) > 0)) continue;
          const int nc = grid.CellIndex(nb[0], nb[1], nb[2]);
          if (!sys.active[nc] || label[nc] >= 0) continue;
          label[nc] = id;
          queue.push_back(nc);
        }
      }
    }
  }
  if (sizes.empty()) {
    throw NumericalError("the conductivity map has no water cell: the obstacles fill the tank");
  }

  // Ground: the given point's cell, or the lowest cell of the largest component.
  int ground_component;
  if (options.ground_point_W) {
    const Eigen::Vector3d p = *options.ground_point_W;
    if (!grid.Contains_W(p)) {
      throw InputError(
          fmt::format("raster.ground_point ({:.4g}, {:.4g}, {:.4g}) m is outside the"
                      " tank",
                      p.x(), p.y(), p.z()));
    }
    const Eigen::Vector3d local = (p - grid.origin_W) / h;
    const int i = std::clamp(static_cast<int>(std::floor(local.x())), 0, nx - 1);
    const int j = std::clamp(static_cast<int>(std::floor(local.y())), 0, ny - 1);
    const int k = two_d ? 0 : std::clamp(static_cast<int>(std::floor(local.z())), 0, nz - 1);
    const int c = grid.CellIndex(i, j, k);
    if (!sys.active[c]) {
      throw InputError(
          fmt::format("raster.ground_point ({:.4g}, {:.4g}, {:.4g}) m lies inside an"
                      " insulator; it must be in water",
                      p.x(), p.y(), p.z()));
    }
    sys.ground_cell = c;
    ground_component = label[c];
  } else {
    ground_component =
        static_cast<int>(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
    sys.ground_cell = first_cell[ground_component];
  }
  sys.ground_conductance = sigma_water * thickness;

  // Sealed pockets: every other component is dropped.
  map.sealed_pockets = static_cast<int>(sizes.size()) - 1;
  if (map.sealed_pockets > 0) {
    for (int c = 0; c < n; ++c) {
      if (sys.active[c] && label[c] != ground_component) {
        sys.active[c] = 0;
        map.cell_state[c] = CellState::kSealedPocket;
      }
    }
  }
  // Faces next to dropped cells carry nothing.
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const int c = grid.CellIndex(i, j, k);
        if (sys.active[c]) continue;
        for (int a = 0; a < num_axes; ++a) {
          int hi[3] = {i, j, k};
          hi[a] += 1;
          face_of(a, i, j, k) = 0;
          face_of(a, hi[0], hi[1], hi[2]) = 0;
        }
      }
  return map;
}

std::vector<int> ChangedCells(const FaceSystem& before, const FaceSystem& after) {
  SHOAL_CHECK(before.nx == after.nx && before.ny == after.ny && before.nz == after.nz)
      << "ChangedCells needs systems of the same grid";
  std::vector<int> cells;
  const int nx = after.nx, ny = after.ny, nz = after.nz;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        const int f = after.XFace(i, j, k);
        if (before.gx[f] == after.gx[f]) continue;
        if (i > 0) cells.push_back(after.CellIndex(i - 1, j, k));
        if (i < nx) cells.push_back(after.CellIndex(i, j, k));
      }
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const int f = after.YFace(i, j, k);
        if (before.gy[f] == after.gy[f]) continue;
        if (j > 0) cells.push_back(after.CellIndex(i, j - 1, k));
        if (j < ny) cells.push_back(after.CellIndex(i, j, k));
      }
  if (!after.gz.empty()) {
    for (int k = 0; k <= nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const int f = after.ZFace(i, j, k);
          if (before.gz[f] == after.gz[f]) continue;
          if (k > 0) cells.push_back(after.CellIndex(i, j, k - 1));
          if (k < nz) cells.push_back(after.CellIndex(i, j, k));
        }
  }
  for (int c = 0; c < after.num_cells(); ++c) {
    if (before.active[c] != after.active[c]) cells.push_back(c);
  }
  if (before.ground_cell != after.ground_cell ||
      before.ground_conductance != after.ground_conductance) {
    cells.push_back(before.ground_cell);
    cells.push_back(after.ground_cell);
  }
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  return cells;
}

}  // namespace shoal::field
