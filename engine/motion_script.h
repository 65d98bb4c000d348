#pragma once
/// Motion of a body prescribed by the scene: kinematic paths (waypoints with times, constant
/// velocity, circles) and actuation of dynamic bodies (applied forces, velocity set-points through
/// a proportional controller). Pure functions of time; no Bullet types.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace shoal::engine {

/// A rigid pose: position of the body origin and orientation, both in the world frame.
struct Pose {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();                 ///< [m]
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();      ///< body -> world rotation
};

/// One waypoint of a scripted path.
struct Waypoint {
  double time = 0.0;                               ///< [s] since the start of the run
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();   ///< [m]
};

enum class PathKind {
  kNone,              ///< not scripted (static, or dynamic under forces)
  kWaypoints,         ///< piecewise-linear between waypoints; holds the ends outside their times
  kConstantVelocity,  ///< p(t) = p0 + v (t - t0), q(t) = exp(w (t - t0)) q0 for t >= t0
  kCircle,            ///< horizontal circle about `center_W` (at the centre's height)
};

/// A kinematic path. The body follows it exactly (Bullet kinematic body, pushes others).
struct PathModel {
  PathKind kind = PathKind::kNone;
  std::vector<Waypoint> waypoints;                     ///< kWaypoints: times strictly increasing
  Eigen::Vector3d velocity_W = Eigen::Vector3d::Zero();  ///< kConstantVelocity [m/s]
  Eigen::Vector3d angular_velocity_W = Eigen::Vector3d::Zero();  ///< kConstantVelocity [rad/s]
  double start_time = 0.0;                             ///< kConstantVelocity, kCircle: t0 [s]
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();  ///< kCircle: centre [m]
  double radius = 0.0;                                 ///< kCircle [m]
  double angular_speed = 0.0;                          ///< kCircle [rad/s], + = counter-clockwise
  double phase = 0.0;                                  ///< kCircle: angle at t0 [rad]
  /// Body x axis along the horizontal direction of travel (yaw only; held when at rest). False:
  /// keep the start orientation (constant velocity: rotate at angular_velocity_W).
  bool orient_along_path = false;
};

/// Pose on the path at time `t` [s]; `start` is the body's initial pose (used for the fixed
/// orientation of constant-velocity paths and as p0 there).
Pose EvaluatePath(const PathModel& path, const Pose& start, double t);

/// Linear velocity on the path at time `t` [m/s], world frame (one-sided at waypoint times).
Eigen::Vector3d PathVelocity(const PathModel& path, const Pose& start, double t);

/// Actuation of a dynamic body during [start_time, end_time).
struct ActuationModel {
  enum class Kind { kForce, kVelocitySetpoint };
  Kind kind = Kind::kForce;
  double start_time = 0.0;                               ///< [s]
  double end_time = 1e300;                               ///< [s]
  Eigen::Vector3d force = Eigen::Vector3d::Zero();       ///< kForce [N]
  /// kForce: `force` and `torque` are in the body frame B (they turn with the body), else W.
  bool force_in_body_frame = false;
  Eigen::Vector3d velocity_W = Eigen::Vector3d::Zero();  ///< kVelocitySetpoint target [m/s]
  double gain = 0.0;       ///< kVelocitySetpoint: F = gain (v_target - v) [N s/m]
  double max_force = 0.0;  ///< kVelocitySetpoint: |F| limit [N]; 0 = unlimited
  /// kForce: applied torque about the centre of mass [N m], in the frame of `force`.
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
};

/// Torque [N m, world] of the active kForce actuations at time `t` for a body with orientation
/// `q_WB` (body-frame torques are rotated into W).
Eigen::Vector3d ActuationTorque(const std::vector<ActuationModel>& actuations,
                                double t,
                                const Eigen::Quaterniond& q_WB);

/// Force [N, world] that the active actuations of a body apply at time `t` given its current
/// velocity `v_W` and orientation `q_WB`.
Eigen::Vector3d ActuationForce(const std::vector<ActuationModel>& actuations,
                               double t,
                               const Eigen::Quaterniond& q_WB,
                               const Eigen::Vector3d& v_W);

}  // namespace shoal::engine
