#include "field/tank_calibration.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <numbers>

#include "common/error.h"
#include "field/internal/lattice_green.h"

namespace shoal::field {
namespace {
constexpr double kPi = std::numbers::pi;
// Electrodes closer than this fraction of h are the same point (their couplings singular).
constexpr double kCoincidentCells = 1e-6;
}  // namespace

TankCalibration::TankCalibration(const Grid& grid, double sigma_water)
    : grid_(grid),
      sigma_(sigma_water),
      continuum_(grid.size(), sigma_water, grid.is_2d() ? grid.sheet_depth : 0.0),
      lattice_(grid, sigma_water) {}

double TankCalibration::FreeLatticeCoupling(const StencilTerms& a, const StencilTerms& b) const {
  double sum = 0;  // sum_ij w_i w_j G3(c_i - c_j) (3D) or D2(c_i - c_j) (2D), unit lattice
  for (const auto& [ca, wa] : a) {
    const auto p = grid_.CellIjk(ca);
    for (const auto& [cb, wb] : b) {
      const auto q = grid_.CellIjk(cb);
      const int l = p[0] - q[0], m = p[1] - q[1], n = p[2] - q[2];
      if (std::abs(l) > 1 || std::abs(m) > 1 || std::abs(n) > 1) {
        throw InputError(
            fmt::format("TankCalibration: coinciding electrodes with stencils more "
                        "than one cell apart (cells {} and {})",
                        ca, cb));
      }
      sum += wa * wb *
             (grid_.is_2d() ? internal::LatticeGreenDifference2(l, m)
                            : internal::LatticeGreen3(l, m, n));
    }
  }
  if (grid_.is_2d()) {
    // G_lat(r) = G2(0) - D2(r) with G2(0) = (offset - ln h) / (2 pi), which makes G_lat(r) ->
    // -ln(r h) / (2 pi) (the continuum -ln(|x|) / (2 pi)) far away; over sigma d.
    const double g0 = (internal::kLattice2Offset - std::log(grid_.h)) / (2 * kPi);
    return (g0 - sum) / (sigma_ * grid_.sheet_depth);
  }
  return sum / (sigma_ * grid_.h);  // G3 -> 1 / (4 pi r) far away; over sigma h
}

double TankCalibration::CouplingCorrection(const CalibrationPoint& a,
                                           const LatticeBoxGreen::Modes& ma,
                                           const CalibrationPoint& b,
                                           const LatticeBoxGreen::Modes& mb) const {
  const Eigen::Vector3d xa = a.p_W - grid_.origin_W, xb = b.p_W - grid_.origin_W;
  const double discrete = lattice_.Coupling(ma, mb);
  const double dist = grid_.is_2d() ? (xa - xb).head<2>().norm() : (xa - xb).norm();
  if (dist < kCoincidentCells * grid_.h) {
    // Regular parts: the continuum's G - S and the grid's w^T G w minus the infinite lattice's.
    return continuum_.RegularPart(xa) - (discrete - FreeLatticeCoupling(a.stencil, b.stencil));
  }
  return continuum_.Green(xa, xb) - discrete;
}

Eigen::MatrixXd TankCalibration::Correction(const std::vector<CalibrationPair>& emitters,
                                            const std::vector<CalibrationPair>& receivers) const {
  const int ne = static_cast<int>(emitters.size()), nr = static_cast<int>(receivers.size());
  // Per-electrode mode transforms, once each: [2 e] = plus, [2 e + 1] = minus.
  std::vector<LatticeBoxGreen::Modes> me(2 * ne), mr(2 * nr);
  for (int e = 0; e < ne; ++e) {
    me[2 * e] = lattice_.Transform(emitters[e].plus.stencil);
    me[2 * e + 1] = lattice_.Transform(emitters[e].minus.stencil);
  }
  for (int r = 0; r < nr; ++r) {
    mr[2 * r] = lattice_.Transform(receivers[r].plus.stencil);
    mr[2 * r + 1] = lattice_.Transform(receivers[r].minus.stencil);
  }
  Eigen::MatrixXd out(nr, ne);
  for (int r = 0; r < nr; ++r) {
    const CalibrationPoint* rp[2] = {&receivers[r].plus, &receivers[r].minus};
    for (int e = 0; e < ne; ++e) {
      const CalibrationPoint* ep[2] = {&emitters[e].plus, &emitters[e].minus};
      double sum = 0;
      for (int i = 0; i < 2; ++i) {
        for (int j = 0; j < 2; ++j) {
          const double sign = (i == j) ? 1.0 : -1.0;
          sum += sign * CouplingCorrection(*rp[i], mr[2 * r + i], *ep[j], me[2 * e + j]);
        }
      }
      out(r, e) = sum;
    }
  }
  return out;
}

Eigen::VectorXd TankCalibration::SelfCorrection(const std::vector<CalibrationPair>& pairs) const {
  Eigen::VectorXd out(pairs.size());
  for (size_t k = 0; k < pairs.size(); ++k) {
    const CalibrationPoint& a = pairs[k].plus;
    const CalibrationPoint& b = pairs[k].minus;
    const auto ma = lattice_.Transform(a.stencil), mb = lattice_.Transform(b.stencil);
    out[k] = CouplingCorrection(a, ma, a, ma) + CouplingCorrection(b, mb, b, mb) -
             2 * CouplingCorrection(a, ma, b, mb);
  }
  return out;
}

}  // namespace shoal::field
