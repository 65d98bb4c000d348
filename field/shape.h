#pragma once
/// Obstacles in the water: spheres, boxes, capsules and cylinders of any conductivity at any
/// pose, with an exact signed distance function (negative inside) used by the rasteriser.
///
/// Body frame B: the shape is centred at the origin of B; the capsule and cylinder axis is
/// B's z axis. The pose is p_W (position of B's origin in the world) and R_WB (rotation taking
/// body-frame vectors to the world; from a quaternion use q_WB.toRotationMatrix()).
/// In a 2D grid a shape acts through its cross-section with the mid-depth plane (a prism
/// through the whole sheet).

#include <Eigen/Core>
#include <string>
#include <string_view>

#include "common/error.h"

namespace shoal::field {

enum class ShapeKind { kSphere, kBox, kCapsule, kCylinder };

/// "sphere", "box", "capsule", "cylinder".
std::string ToString(ShapeKind kind);
/// Inverse of ToString; throws InputError (prefixed by `where`) listing the allowed names.
ShapeKind ParseShapeKind(std::string_view name, const SourceLocation& where = {});

struct Shape {
  std::string name;  ///< for messages
  ShapeKind kind = ShapeKind::kSphere;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();           ///< centre, world [m]
  Eigen::Matrix3d R_WB = Eigen::Matrix3d::Identity();      ///< body -> world rotation
  double radius = 0;                                       ///< sphere, capsule, cylinder [m]
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  ///< box half sizes, body frame [m]
  /// Capsule: half length of the axis segment (total length 2 (half_length + radius));
  /// cylinder: half height [m].
  double half_length = 0;
  /// [S/m]; 0 = perfect insulator. Conductors above FieldOptions::max_conductivity_contrast
  /// times the water conductivity are treated as that cap (see conductivity_map.h).
  double conductivity = 0;
  SourceLocation where;  ///< where the shape was defined (for messages)
};

/// Throws InputError (prefixed by shape.where, naming the shape and key) when a dimension is
/// not positive and finite, the conductivity is negative or not finite, or R_WB is not a
/// rotation (|R^T R - I| > 1e-6 or det < 0).
void ValidateShape(const Shape& shape);

/// Exact Euclidean signed distance from p_W to the shape's surface [m]; < 0 inside.
double SignedDistance(const Shape& shape, const Eigen::Vector3d& p_W);

/// World-frame axis-aligned bounding box of the shape: {low, high} [m].
std::pair<Eigen::Vector3d, Eigen::Vector3d> BoundingBox_W(const Shape& shape);

/// Exact volume of the shape [m^3] (for tests and statistics).
double Volume(const Shape& shape);

}  // namespace shoal::field
