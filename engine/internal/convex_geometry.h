#pragma once
/// Exact geometric predicates on the scene's convex primitives (sphere, box, capsule,
/// cylinder), used to validate scenes before any Bullet world exists: shape extents, point
/// containment (signed distance), and intersection of two primitives by GJK (Gilbert,
/// Johnson, Keerthi 1988) over their support functions.

#include <vector>

#include <Eigen/Core>

#include "engine/scene_spec.h"

namespace shoal::engine::internal {

/// One primitive placed in the world: p_W(q_P) = p_W + R_WP * q_P.
struct PlacedPrimitive {
  ShapeType type = ShapeType::kSphere;  ///< never kCompound
  double radius = 0.0;                  ///< [m] sphere, capsule, cylinder
  double length = 0.0;                  ///< [m] capsule: straight part; cylinder: full; along x
  Eigen::Vector3d half = Eigen::Vector3d::Zero();  ///< [m] box half extents
  Eigen::Matrix3d R_WP = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< [m] primitive centre
};

/// The primitives of `shape` for a body at `position_W` with `orientation_deg`.
std::vector<PlacedPrimitive> PlaceShape(const ShapeSpec& shape,
                                        const Eigen::Vector3d& position_W,
                                        const Eigen::Vector3d& orientation_deg);

/// The point of `p` farthest along direction `d_W` (need not be unit; nonzero).
Eigen::Vector3d Support(const PlacedPrimitive& p, const Eigen::Vector3d& d_W);

/// Radius of the smallest sphere about p.p_W that holds the primitive [m].
double BoundingRadius(const PlacedPrimitive& p);

/// Signed distance [m] from q_W to the primitive's surface (negative inside).
double SignedDistance(const PlacedPrimitive& p, const Eigen::Vector3d& q_W);

/// True when the two primitives share a point (touching counts). Exact up to rounding.
bool Intersect(const PlacedPrimitive& a, const PlacedPrimitive& b);

}  // namespace shoal::engine::internal
