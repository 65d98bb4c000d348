#include "field/shape.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace shoal::field {

std::string ToString(ShapeKind kind) {
  switch (kind) {
    case ShapeKind::kSphere:
      return "sphere";
    case ShapeKind::kBox:
      return "box";
    case ShapeKind::kCapsule:
      return "capsule";
    case ShapeKind::kCylinder:
      return "cylinder";
  }
  return "?";
}

ShapeKind ParseShapeKind(std::string_view name, const SourceLocation& where) {
  for (ShapeKind k :
       {ShapeKind::kSphere, ShapeKind::kBox, ShapeKind::kCapsule, ShapeKind::kCylinder}) {
    if (name == ToString(k)) return k;
  }
  throw InputError(
      where, fmt::format("shape = '{}'; must be one of sphere, box, capsule, cylinder", name));
}

namespace {
void RequirePositive(const Shape& s, const char* key, double value) {
  if (!std::isfinite(value) || value <= 0) {
    throw InputError(
        s.where, fmt::format("shape '{}': {} = {} m; must be > 0 and finite", s.name, key, value));
  }
}
}  // namespace

void ValidateShape(const Shape& s) {
  if (!s.p_W.allFinite()) {
    throw InputError(s.where, fmt::format("shape '{}': position must be finite", s.name));
  }
  const double orth = (s.R_WB.transpose() * s.R_WB - Eigen::Matrix3d::Identity()).norm();
  if (!s.R_WB.allFinite() || !(orth <= 1e-6) || s.R_WB.determinant() < 0) {
    throw InputError(s.where, fmt::format("shape '{}': orientation is not a rotation matrix"
                                          " (|R^T R - I| = {:.3g}, det = {:.3g})",
                                          s.name, orth, s.R_WB.determinant()));
  }
  if (!std::isfinite(s.conductivity) || s.conductivity < 0) {
    throw InputError(s.where, fmt::format("shape '{}': conductivity = {} S/m; must be >= 0 and"
                                          " finite (0 = insulator)",
                                          s.name, s.conductivity));
  }
  switch (s.kind) {
    case ShapeKind::kSphere:
      RequirePositive(s, "radius", s.radius);
      break;
    case ShapeKind::kBox:
      RequirePositive(s, "half_extents.x", s.half_extents.x());
      RequirePositive(s, "half_extents.y", s.half_extents.y());
      RequirePositive(s, "half_extents.z", s.half_extents.z());
      break;
    case ShapeKind::kCapsule:
    case ShapeKind::kCylinder:
      RequirePositive(s, "radius", s.radius);
      RequirePositive(s, "half_length", s.half_length);
      break;
  }
}

double SignedDistance(const Shape& s, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d p = s.R_WB.transpose() * (p_W - s.p_W);  // body frame
  switch (s.kind) {
    case ShapeKind::kSphere:
      return p.norm() - s.radius;
    case ShapeKind::kBox: {
      const Eigen::Vector3d q = p.cwiseAbs() - s.half_extents;
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case ShapeKind::kCapsule: {
      const double z = std::clamp(p.z(), -s.half_length, s.half_length);
      return (p - Eigen::Vector3d(0, 0, z)).norm() - s.radius;
    }
    case ShapeKind::kCylinder: {
      const double dr = std::hypot(p.x(), p.y()) - s.radius;
      const double dz = std::abs(p.z()) - s.half_length;
      return std::hypot(std::max(dr, 0.0), std::max(dz, 0.0)) + std::min(std::max(dr, dz), 0.0);
    }
  }
  return 0;
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> BoundingBox_W(const Shape& s) {
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  switch (s.kind) {
    case ShapeKind::kSphere:
      half.setConstant(s.radius);
      break;
    case ShapeKind::kBox:
      half = s.R_WB.cwiseAbs() * s.half_extents;
      break;
    case ShapeKind::kCapsule:
      // Segment along body z, swept by a sphere.
      half = s.R_WB.col(2).cwiseAbs() * s.half_length + Eigen::Vector3d::Constant(s.radius);
      break;
    case ShapeKind::kCylinder: {
      // Disc of radius r in the body xy plane: extent along world axis a is
      // r * sqrt(1 - axis_a^2); plus the half height along the axis.
      const Eigen::Vector3d axis = s.R_WB.col(2);
      for (int a = 0; a < 3; ++a) {
        half[a] = std::abs(axis[a]) * s.half_length +
                  s.radius * std::sqrt(std::max(0.0, 1.0 - axis[a] * axis[a]));
      }
      break;
    }
  }
  return {s.p_W - half, s.p_W + half};
}

double Volume(const Shape& s) {
  constexpr double kPi = std::numbers::pi;
  switch (s.kind) {
    case ShapeKind::kSphere:
      return 4.0 / 3.0 * kPi * std::pow(s.radius, 3);
    case ShapeKind::kBox:
      return 8.0 * s.half_extents.prod();
    case ShapeKind::kCapsule:
      return kPi * s.radius * s.radius * (2 * s.half_length + 4.0 / 3.0 * s.radius);
    case ShapeKind::kCylinder:
      return kPi * s.radius * s.radius * 2 * s.half_length;
  }
  return 0;
}

}  // namespace shoal::field
