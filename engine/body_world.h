#pragma once
/// The rigid-body world: AUVs, obstacles and the tank's walls, stepped by Bullet (hidden behind a
/// pimpl; no Bullet type appears here). Hydrodynamics (engine/hydrodynamics.h), kinematic paths
/// and actuation (engine/motion_script.h) are applied at every internal substep.
///
/// Frames: world W has +z up (gravity along -z by default); each body's frame B has its origin at
/// the centre of mass; capsules and cylinders lie along body x (an AUV's long axis).

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "engine/hydrodynamics.h"
#include "engine/motion_script.h"

namespace shoal::engine {

enum class ShapeKind { kSphere, kBox, kCapsule, kCylinder, kCompound };

/// A collision shape in its own frame.
struct ShapeModel {
  ShapeKind kind = ShapeKind::kSphere;
  double radius = 0.0;  ///< kSphere, kCapsule, kCylinder [m]
  double length = 0.0;  ///< kCapsule: cylindrical part; kCylinder: full length; along x [m]
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  ///< kBox [m]
  /// kCompound: children with their poses in the parent frame (children are not compounds).
  std::vector<std::pair<Pose, ShapeModel>> children;
};

/// Volume of a shape [m^3] (compound: sum of children, overlaps counted twice).
double ShapeVolume(const ShapeModel& shape);

enum class MotionKind {
  kStatic,     ///< never moves (walls, fixed obstacles)
  kKinematic,  ///< follows its PathModel exactly; pushes dynamic bodies, is not pushed
  kDynamic,    ///< integrated under hydrodynamics, actuation and contacts
};

/// One body of the world.
struct BodyModel {
  std::string name;
  ShapeModel shape;
  MotionKind motion = MotionKind::kStatic;
  double mass = 0.0;  ///< [kg], > 0 for dynamic bodies
  /// Principal inertia about body axes [kg m^2]; all zero = computed from the shape and mass.
  Eigen::Vector3d inertia_B = Eigen::Vector3d::Zero();
  Pose start;                                            ///< pose at t = 0
  Eigen::Vector3d velocity_W = Eigen::Vector3d::Zero();  ///< initial [m/s] (dynamic)
  BodyHydroModel hydro;          ///< dynamic bodies only
  PathModel path;                ///< kinematic bodies
  std::vector<ActuationModel> actuations;  ///< dynamic bodies
  double friction = 0.5;         ///< Coulomb coefficient
  double restitution = 0.1;      ///< bounce
};

/// The tank: an axis-aligned box whose six faces are static walls facing inward.
struct TankModel {
  Eigen::Vector3d min_W = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Vector3d max_W = Eigen::Vector3d::Zero();  ///< [m]
};

/// Settings of the rigid-body integration.
struct WorldModel {
  WaterModel water;
  TankModel tank;
  double max_substep = 1.0 / 500.0;  ///< internal Bullet step bound [s]
  double max_speed = 20.0;           ///< speeds above this are a numerical failure [m/s]
};

/// Kinematic state of one body.
struct BodyState {
  Pose pose;
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  ///< [m/s]
  Eigen::Vector3d w_W = Eigen::Vector3d::Zero();  ///< [rad/s]
};

/// The Bullet world. Not copyable; deterministic for identical call sequences.
class BodyWorld {
 public:
  /// Builds the tank walls. Throws InputError if the tank is empty or inverted.
  explicit BodyWorld(const WorldModel& model);
  ~BodyWorld();
  BodyWorld(const BodyWorld&) = delete;
  BodyWorld& operator=(const BodyWorld&) = delete;

  /// Adds a body at its start pose (or, for kinematic bodies, at its path pose at the current
  /// time) and returns its id (ids are never reused). Throws InputError for a bad model (naming
  /// the body): non-positive mass of a dynamic body, degenerate shape, or a hydrodynamic time
  /// constant (m + m_a) / c1 shorter than two substeps (explicit drag would be unstable).
  int AddBody(const BodyModel& body);
  /// Removes a body from the simulation; its id stays invalid afterwards.
  void RemoveBody(int id);
  /// Replaces the hydrodynamic coefficients of body `id` (a `set` event on buoyancy or drag).
  void SetHydro(int id, const BodyHydroModel& hydro);
  /// Commands body `id` to move at `v_W` [m/s] (and `w_W` [rad/s]) from now on, world frame
  /// (a controller between steps): a kinematic body leaves its script and moves at constant
  /// velocity from its current pose (yaw along the velocity if its path did); a dynamic body's
  /// velocity set-point becomes `v_W` (a set-point controller of rate 5 1/s is added when it
  /// had none; `w_W` is ignored: its rotation stays under the hydrodynamics). A static body
  /// cannot move: InputError.
  void CommandVelocity(int id, const Eigen::Vector3d& v_W, const Eigen::Vector3d& w_W);
  /// True while `id` is in the world.
  bool Contains(int id) const;

  /// Advances by `dt` [s] in equal substeps no longer than `max_substep`. Throws NumericalError
  /// naming the body if a velocity becomes non-finite or exceeds `max_speed`.
  void Step(double dt);

  double time() const;           ///< [s]
  BodyState state(int id) const; ///< current pose and velocities
  const BodyModel& model(int id) const;
  /// Number of body pairs in contact after the last substep (walls included).
  int num_contacts() const;
  /// Number of substeps taken so far.
  long num_substeps() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace shoal::engine
