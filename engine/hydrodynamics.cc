#include "engine/hydrodynamics.h"

#include <cmath>

namespace shoal::engine {

Wrench HydroLoads(const WaterModel& water,
                  const BodyHydroModel& hydro,
                  double mass,
                  const Eigen::Quaterniond& q_WB,
                  const Eigen::Vector3d& v_W,
                  const Eigen::Vector3d& w_W) {
  Wrench out;
  // Weight and buoyancy (Archimedes): (m - rho V) g.
  out.force_W = (mass - water.density * hydro.displaced_volume) * water.gravity_W;

  // Drag per body axis: velocities into the body frame, loads back to the world frame.
  const Eigen::Matrix3d r_WB = q_WB.toRotationMatrix();
  const Eigen::Vector3d v_B = r_WB.transpose() * v_W;
  const Eigen::Vector3d w_B = r_WB.transpose() * w_W;
  Eigen::Vector3d f_B, t_B;
  for (int a = 0; a < 3; ++a) {
    f_B[a] = -(hydro.linear_drag_B[a] * v_B[a] + hydro.quadratic_drag_B[a] * std::abs(v_B[a]) * v_B[a]);
    t_B[a] = -(hydro.angular_linear_drag_B[a] * w_B[a] +
               hydro.angular_quadratic_drag_B[a] * std::abs(w_B[a]) * w_B[a]);
  }
  out.force_W += r_WB * f_B;
  out.torque_W = r_WB * t_B;
  return out;
}

Wrench ApplyAddedMass(const BodyHydroModel& hydro,
                      double mass,
                      const Eigen::Vector3d& inertia_B,
                      const Eigen::Quaterniond& q_WB,
                      const Wrench& wrench) {
  const Eigen::Matrix3d r_WB = q_WB.toRotationMatrix();
  Eigen::Vector3d f_B = r_WB.transpose() * wrench.force_W;
  Eigen::Vector3d t_B = r_WB.transpose() * wrench.torque_W;
  for (int a = 0; a < 3; ++a) {
    f_B[a] *= mass / (mass + hydro.added_mass_B[a]);
    if (inertia_B[a] > 0) t_B[a] *= inertia_B[a] / (inertia_B[a] + hydro.added_inertia_B[a]);
  }
  return Wrench{r_WB * f_B, r_WB * t_B};
}

}  // namespace shoal::engine
