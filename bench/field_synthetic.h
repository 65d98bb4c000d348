#pragma once
/// Synthetic field problems for the field benchmarks and the tolerance study: a rectangular
/// tank of uniform water with one axis-aligned insulating block, assembled straight into a
/// FaceSystem (staircase faces), and point electrode pairs injecting into single cells.

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "field/face_system.h"

namespace shoal::bench {

/// Inclusive cell box [lo, hi] of an insulating block.
struct CellBlock {
  int lo[3] = {0, 0, 0};
  int hi[3] = {-1, -1, -1};  ///< hi < lo on an axis = no block
  bool Contains(int i, int j, int k) const {
    return i >= lo[0] && i <= hi[0] && j >= lo[1] && j <= hi[1] && k >= lo[2] && k <= hi[2];
  }
  /// The same block moved by `di` cells along x.
  CellBlock ShiftedX(int di) const {
    CellBlock b = *this;
    b.lo[0] += di;
    b.hi[0] += di;
    return b;
  }
};

/// Water of conductivity `sigma` [S/m] in cubic cells of edge `h` [m] (2D: nz = 1, a sheet of
/// depth h), faces touching the block closed, ground tie at the last cell with g0 = sigma h.
inline field::FaceSystem TankWithBlock(int nx, int ny, int nz, const CellBlock& block,
                                       double sigma = 0.05, double h = 0.01) {
  const double g = sigma * h;  // sigma * area / distance = sigma h^2 / h
  field::FaceSystem s;
  s.nx = nx;
  s.ny = ny;
  s.nz = nz;
  s.active.assign(s.num_cells(), 1);
  s.gx.assign(size_t(nx + 1) * ny * nz, 0.0);
  s.gy.assign(size_t(nx) * (ny + 1) * nz, 0.0);
  s.gz.assign(nz > 1 ? size_t(nx) * ny * (nz + 1) : 0, 0.0);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        if (block.Contains(i, j, k)) {
          s.active[s.CellIndex(i, j, k)] = 0;
          continue;
        }
        if (i > 0 && !block.Contains(i - 1, j, k)) s.gx[s.XFace(i, j, k)] = g;
        if (j > 0 && !block.Contains(i, j - 1, k)) s.gy[s.YFace(i, j, k)] = g;
        if (k > 0 && !block.Contains(i, j, k - 1)) s.gz[s.ZFace(i, j, k)] = g;
      }
  s.ground_cell = s.num_cells() - 1;
  s.ground_conductance = g;
  return s;
}

/// The block used by every benchmark: the middle fifth of x, middle third of y and z.
inline CellBlock CentralBlock(int nx, int ny, int nz) {
  CellBlock b;
  b.lo[0] = 2 * nx / 5;
  b.hi[0] = 3 * nx / 5 - 1;
  b.lo[1] = ny / 3;
  b.hi[1] = 2 * ny / 3 - 1;
  b.lo[2] = nz > 1 ? nz / 3 : 0;
  b.hi[2] = nz > 1 ? 2 * nz / 3 - 1 : 0;
  return b;
}

/// Cells whose faces differ between two systems of the same grid (the Update hint).
inline std::vector<int> DiffCells(const field::FaceSystem& a, const field::FaceSystem& b) {
  std::vector<int> cells;
  for (int k = 0; k < a.nz; ++k)
    for (int j = 0; j < a.ny; ++j)
      for (int i = 0; i < a.nx; ++i) {
        const bool changed =
            a.active[a.CellIndex(i, j, k)] != b.active[b.CellIndex(i, j, k)] ||
            a.gx[a.XFace(i, j, k)] != b.gx[b.XFace(i, j, k)] ||
            a.gx[a.XFace(i + 1, j, k)] != b.gx[b.XFace(i + 1, j, k)] ||
            a.gy[a.YFace(i, j, k)] != b.gy[b.YFace(i, j, k)] ||
            a.gy[a.YFace(i, j + 1, k)] != b.gy[b.YFace(i, j + 1, k)] ||
            (a.nz > 1 && (a.gz[a.ZFace(i, j, k)] != b.gz[b.ZFace(i, j, k)] ||
                          a.gz[a.ZFace(i, j, k + 1)] != b.gz[b.ZFace(i, j, k + 1)]));
        if (changed) cells.push_back(a.CellIndex(i, j, k));
      }
  return cells;
}

/// A point electrode pair: +1 A into cell `plus`, out of cell `minus`; as a receiver it reads
/// phi(plus) - phi(minus).
struct CellPair {
  int plus = 0, minus = 0;
};

/// `count` pairs of electrodes `spacing` cells apart along x, spread over the tank on a
/// deterministic lattice clear of the central block and the walls.
inline std::vector<CellPair> SpreadPairs(const field::FaceSystem& s, int count, int spacing,
                                         int phase) {
  std::vector<CellPair> pairs;
  const int margin = 2;
  const int span_x = s.nx - 2 * margin - spacing;
  for (int p = 0; p < count; ++p) {
    // Low-discrepancy positions (golden-ratio sequence), so pairs sample near and far.
    const double u = std::fmod(0.618033988749895 * (p + 1 + 7 * phase), 1.0);
    const double v = std::fmod(0.754877666246693 * (p + 1 + 7 * phase), 1.0);
    const double w = std::fmod(0.569840290998053 * (p + 1 + 7 * phase), 1.0);
    const int i = margin + static_cast<int>(u * span_x);
    int j = margin + static_cast<int>(v * (s.ny - 2 * margin));
    const int k = s.nz > 1 ? margin + static_cast<int>(w * (s.nz - 2 * margin)) : 0;
    // Keep both electrodes in water (skip rows that cross the block).
    for (int tries = 0; tries < s.ny; ++tries) {
      if (s.active[s.CellIndex(i, j, k)] && s.active[s.CellIndex(i + spacing, j, k)]) break;
      j = margin + (j - margin + 1) % (s.ny - 2 * margin);
    }
    pairs.push_back({s.CellIndex(i, j, k), s.CellIndex(i + spacing, j, k)});
  }
  return pairs;
}

/// Right-hand sides of the emitters: column e is +1 A at plus, -1 A at minus.
inline Eigen::MatrixXd EmitterCurrents(const field::FaceSystem& s,
                                       const std::vector<CellPair>& emitters) {
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(s.num_cells(), emitters.size());
  for (size_t e = 0; e < emitters.size(); ++e) {
    b(emitters[e].plus, e) = 1.0;
    b(emitters[e].minus, e) = -1.0;
  }
  return b;
}

/// Transfer resistances [ohm]: R(r, e) = phi_e(plus_r) - phi_e(minus_r) per ampere.
inline Eigen::MatrixXd TransferFrom(const Eigen::MatrixXd& phi,
                                    const std::vector<CellPair>& receivers) {
  Eigen::MatrixXd r(receivers.size(), phi.cols());
  for (size_t i = 0; i < receivers.size(); ++i)
    r.row(i) = phi.row(receivers[i].plus) - phi.row(receivers[i].minus);
  return r;
}

}  // namespace shoal::bench
