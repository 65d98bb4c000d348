#pragma once
/// Geometric validation of a SceneSpec: the setup must be physically possible at t = 0.
///
/// Checked (each failure is an InputError citing the offending key's file:line:col):
/// - the ground point lies in the water;
/// - every body lies inside the tank (kinematic path points included);
/// - no two bodies present at t = 0 overlap (exact convex tests on the primitives);
/// - every electrode centre lies in the water at least its radius from the walls (2D: in x
///   and y), outside every insulating body present at t = 0 (its own hull included), and
///   no two electrodes touch;
/// - each dipole spans at least two grid cells (the field could not resolve it otherwise);
/// - when the scene has devices, at least one of them emits.

#include "engine/scene_spec.h"

namespace shoal::engine {

/// Throws InputError for the first impossible setup found (see above); returns when valid.
void ValidateSceneGeometry(const SceneSpec& scene);

/// World position [m] at t = 0 of a device electrode given in the device frame: the body
/// frame at the body's initial pose when the device rides on a body, else the world.
Eigen::Vector3d ElectrodeWorldPosition(const SceneSpec& scene,
                                       const DeviceSpec& device,
                                       const Eigen::Vector3d& p_device);

}  // namespace shoal::engine
