#pragma once
/// From the scene's bodies to the rigid-body world (engine/body_world.h) and to the field's
/// obstacle shapes (field/shape.h).
///
/// Hydrodynamic coefficients derived from a BodySpec:
/// - mass: given, or neutrally buoyant rho V (V = the shape's volume);
/// - displaced volume for buoyancy: buoyancy * m / rho (so buoyancy = 1 is neutral);
/// - quadratic drag per body axis a: c2_a = 1/2 rho Cd A_a, with A_a the projected area of the
///   shape across axis a (exact for spheres, capsules and cylinders along x, boxes; compounds:
///   the sum over parts, an overestimate where parts shadow each other);
/// - linear drag c1 = linear_damping on every axis; rotational drag d1 = angular_damping;
/// - added mass m_a = C_a rho V per axis with the RunOptions coefficients.

#include <vector>

#include "engine/body_world.h"
#include "engine/run_options.h"
#include "engine/scene_spec.h"
#include "field/shape.h"

namespace shoal::engine {

/// The tank (walls at +-size/2), water density, substep and speed limit.
WorldModel MakeWorldModel(const SceneSpec& scene, const RunOptions& options);

/// The rigid body of `body` (see file comment). Kinematic for the scripted motion kinds,
/// dynamic otherwise. Throws InputError citing the body's location for unusable values.
BodyModel MakeBodyModel(const SceneSpec& scene, const BodySpec& body, const RunOptions& options);

/// Initial pose of a body (position, roll/pitch/yaw).
Pose InitialPose(const BodySpec& body);

/// Appends the field shapes of `body` at `pose` (one per primitive part) to `shapes`.
void AppendFieldShapes(const BodySpec& body, const Pose& pose, std::vector<field::Shape>* shapes);

/// Radius of a sphere about the body origin that contains the whole shape [m].
double BoundingRadius(const ShapeSpec& shape);

}  // namespace shoal::engine
