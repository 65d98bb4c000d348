#pragma once
/// Hydrodynamic loads on a rigid body in still water, good enough for slow tank experiments.
///
/// Modelled (all per body axis, in the body frame B, water at rest):
/// - weight and buoyancy: F = (m - rho_water V) g, applied at the centre of mass (the centre of
///   buoyancy is assumed to coincide with it, so there is no righting moment);
/// - linear and quadratic drag on translation: F_a = -(c1_a v_a + c2_a |v_a| v_a), a = x, y, z;
/// - linear and quadratic drag on rotation: T_a = -(d1_a w_a + d2_a |w_a| w_a);
/// - added mass and added inertia as a per-axis effective mass: the net hydrodynamic + applied
///   force along body axis a is scaled by m / (m + m_a,a) before it is handed to the rigid-body
///   integrator, so that (m + m_a) dv_a/dt = F_a holds along each body axis (torques likewise with
///   I_a / (I_a + I_added,a)).
/// Not modelled: Munk moments and Coriolis/centripetal added-mass terms (off-diagonal added mass),
/// wave and free-surface effects, currents, vortex shedding, wall (ground) effect on drag, and
/// added mass during contacts (collision impulses see the rigid mass only).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace shoal::engine {

/// Properties of the water and gravity shared by all bodies.
struct WaterModel {
  double density = 1000.0;                        ///< rho_water [kg/m^3]
  Eigen::Vector3d gravity_W{0.0, 0.0, -9.81};     ///< gravitational acceleration [m/s^2], world
};

/// Per-body hydrodynamic coefficients (body frame axes).
struct BodyHydroModel {
  double displaced_volume = 0.0;                        ///< V [m^3]; 0 = no buoyancy
  Eigen::Vector3d linear_drag_B = Eigen::Vector3d::Zero();     ///< c1 [N s/m] per axis
  Eigen::Vector3d quadratic_drag_B = Eigen::Vector3d::Zero();  ///< c2 [N s^2/m^2] per axis
  Eigen::Vector3d added_mass_B = Eigen::Vector3d::Zero();      ///< m_a [kg] per axis
  Eigen::Vector3d angular_linear_drag_B = Eigen::Vector3d::Zero();     ///< d1 [N m s/rad]
  Eigen::Vector3d angular_quadratic_drag_B = Eigen::Vector3d::Zero();  ///< d2 [N m s^2/rad^2]
  Eigen::Vector3d added_inertia_B = Eigen::Vector3d::Zero();   ///< [kg m^2] per axis
};

/// A force and a torque about the centre of mass, both in the world frame.
struct Wrench {
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();   ///< [N]
  Eigen::Vector3d torque_W = Eigen::Vector3d::Zero();  ///< [N m]
};

/// Weight minus buoyancy plus drag for a body of mass `mass` [kg] with orientation `q_WB`, linear
/// velocity `v_W` [m/s] and angular velocity `w_W` [rad/s]. Not yet corrected for added mass.
Wrench HydroLoads(const WaterModel& water,
                  const BodyHydroModel& hydro,
                  double mass,
                  const Eigen::Quaterniond& q_WB,
                  const Eigen::Vector3d& v_W,
                  const Eigen::Vector3d& w_W);

/// Scales `wrench` (world frame) so that a rigid-body integrator with mass `mass` and principal
/// inertia `inertia_B` [kg m^2] reproduces the effective masses m + m_a along each body axis:
/// body-frame force component a is multiplied by m / (m + m_a,a), torque by I_a / (I_a + I_add,a).
Wrench ApplyAddedMass(const BodyHydroModel& hydro,
                      double mass,
                      const Eigen::Vector3d& inertia_B,
                      const Eigen::Quaterniond& q_WB,
                      const Wrench& wrench);

}  // namespace shoal::engine
