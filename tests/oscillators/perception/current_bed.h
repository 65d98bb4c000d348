#pragma once
/// Forward model for the current-mode monitor: dipoles in a 2D tank (the field solver,
/// field/field_solver.h) each driving a sine at its own frequency, the port currents
/// I = R_CC^-1 V (engine/coupling.h with current ports only: Y_CC = R_CC^-1, R_CC with the
/// self-resistances, contact included, on the diagonal), sampled with Gaussian current noise.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <vector>

#include "field/field_solver.h"
#include "field/shape.h"

namespace shoal::testbed {

struct CurrentPort {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< [m], tank centred at 0
  double half_length = 0.0375;  ///< electrodes at centre +- half_length along x [m]
  double frequency = 100.0;     ///< [Hz]
  double amplitude = 1.0;       ///< [V]
  double phase = 0.0;           ///< [rad]
};

struct CurrentBedSpec {
  Eigen::Vector3d tank = {0.6, 0.3, 0.3};  ///< 2D sheet 0.6 x 0.3 m, depth 0.3 m
  double cell = 0.005;                     ///< [m]
  double conductivity = 0.05;              ///< [S/m]
  double electrode_radius = 0.002;         ///< [m]
  double contact_resistance = 100.0;       ///< per electrode [ohm]
};

class CurrentBed {
 public:
  explicit CurrentBed(const CurrentBedSpec& spec);
  /// R_CC [ohm] of the ports with the obstacles in the water.
  Eigen::MatrixXd Resistance(const std::vector<CurrentPort>& ports,
                             const std::vector<field::Shape>& obstacles);

 private:
  CurrentBedSpec spec_;
  field::FieldSolver solver_;
};

/// An insulating disc (a 2D prism) of radius r at c [m, tank centred at 0].
field::Shape Disc(const Eigen::Vector2d& c, double r);

/// Samples port `port`'s drive voltage and current from t0 for `count` samples at `rate` [Hz]
/// with R_CC fixed, calling sample(t, v, i); current noise `noise` [A] rms from `rng_seed`.
void SamplePort(const std::vector<CurrentPort>& ports,
                const Eigen::MatrixXd& r_cc,
                int port,
                double t0,
                int64_t count,
                double rate,
                double noise,
                uint64_t rng_seed,
                const std::function<void(double, double, double)>& sample);

}  // namespace shoal::testbed
