#pragma once
/// Devices for the perception tests with the engine's default chain (docs/scene-format.md:
/// 16 Hz high-pass, amplifier gain 10, offset -7 mV, 12-bit ADC over +-10 V, 5 mV noise,
/// 2 ms ticks read 0.1 ms after the tick), alpha = 3.1, x0 = 0.1.

#include <Eigen/Core>
#include <vector>

#include "tests/oscillators/perception/testbed.h"

namespace shoal::testbed {

/// k_dac as the engine's "auto" picks it for alpha = 3.1 from x0 = 0.1: 0.95 x 2^11 / max |x|
/// of the calibration, whose first emission f(0.1) = -0.141 is the largest.
inline constexpr double kDefaultKDac = 0.95 * 2048.0 / 0.141;

inline TestbedDevice DefaultDevice(double k2 = 0.0) {
  TestbedDevice d;
  d.map.alpha = 3.1;
  d.map.k2 = k2;
  d.x0 = 0.1;
  d.hw.dac.k_dac = kDefaultKDac;
  return d;
}

/// The same device with an ideal chain: no high-pass, no offset, no noise, ideal ADC.
inline TestbedDevice IdealDevice(double k2 = 0.0) {
  TestbedDevice d = DefaultDevice(k2);
  d.hw.receiver.highpass_cutoff = 0.0;
  d.hw.receiver.offset = 0.0;
  d.hw.receiver.adc_bits = 0;
  d.noise_sigma = 0.0;
  return d;
}

/// Gains of parallel dipoles (all along x) in a 2D sheet: the far field of a dipole in a sheet
/// falls as 1/r and a receiving pair of length L reads its gradient, so
///   g_ij = g_near (r_near / r_ij)^2 cos(2 theta_ij),   g_ii = self_gain,
/// theta the angle of p_j - p_i to the dipole axis. The testbed only needs *some* matrix with
/// mixed signs and unequal row sums as a field solve gives; this one has the sheet's falloff.
inline Eigen::MatrixXd DipoleSheetGains(const std::vector<Eigen::Vector2d>& p,
                                        double self_gain,
                                        double g_near,
                                        double r_near) {
  const int m = static_cast<int>(p.size());
  Eigen::MatrixXd g(m, m);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) {
      if (i == j) {
        g(i, j) = self_gain;
        continue;
      }
      const Eigen::Vector2d d = p[j] - p[i];
      const double r = d.norm();
      const double c2 = (d.x() * d.x() - d.y() * d.y()) / (r * r);  // cos(2 theta)
      g(i, j) = g_near * (r_near / r) * (r_near / r) * c2;
    }
  }
  return g;
}

/// m positions on a grid of `columns` columns, `spacing` apart along x and `row_spacing`
/// (default: the same) along y [m], centred.
inline std::vector<Eigen::Vector2d> GridPositions(int m,
                                                  int columns,
                                                  double spacing,
                                                  double row_spacing = 0.0) {
  if (row_spacing <= 0.0) row_spacing = spacing;
  std::vector<Eigen::Vector2d> p;
  const int rows = (m + columns - 1) / columns;
  for (int k = 0; k < m; ++k) {
    p.emplace_back((k % columns - 0.5 * (columns - 1)) * spacing,
                   (k / columns - 0.5 * (rows - 1)) * row_spacing);
  }
  return p;
}

}  // namespace shoal::testbed
