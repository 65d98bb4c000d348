#include "render/scene.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace shoal::render {

bool Contains(const Body3D& b, const std::array<double, 3>& p_W) {
  // p_B = R_WB^T (p_W - c)
  const double d[3] = {p_W[0] - b.p_W[0], p_W[1] - b.p_W[1], p_W[2] - b.p_W[2]};
  double p[3];
  for (int i = 0; i < 3; ++i) {
    p[i] = b.R_WB[0 * 3 + i] * d[0] + b.R_WB[1 * 3 + i] * d[1] + b.R_WB[2 * 3 + i] * d[2];
  }
  switch (b.shape) {
    case ShapeKind::kBox:
      return std::fabs(p[0]) <= b.half_extents[0] && std::fabs(p[1]) <= b.half_extents[1] &&
             std::fabs(p[2]) <= b.half_extents[2];
    case ShapeKind::kSphere:
      return p[0] * p[0] + p[1] * p[1] + p[2] * p[2] <= b.radius * b.radius;
    case ShapeKind::kCylinder:
      return std::fabs(p[0]) <= b.half_length && p[1] * p[1] + p[2] * p[2] <= b.radius * b.radius;
    case ShapeKind::kCapsule: {
      const double x = std::clamp(p[0], -b.half_length, b.half_length);
      const double dx = p[0] - x;
      return dx * dx + p[1] * p[1] + p[2] * p[2] <= b.radius * b.radius;
    }
  }
  return false;
}

void ValidateBody(const Body3D& b) {
  const std::string who = "body '" + b.name + "'";
  auto positive = [&](double v, const char* what) {
    if (!(v > 0 && std::isfinite(v))) {
      throw InputError(who + ": " + what + " = " + std::to_string(v) + " m; must be > 0");
    }
  };
  switch (b.shape) {
    case ShapeKind::kBox:
      positive(b.half_extents[0], "half_extents.x");
      positive(b.half_extents[1], "half_extents.y");
      positive(b.half_extents[2], "half_extents.z");
      break;
    case ShapeKind::kSphere:
      positive(b.radius, "radius");
      break;
    case ShapeKind::kCylinder:
    case ShapeKind::kCapsule:
      positive(b.radius, "radius");
      positive(b.half_length, "half_length");
      break;
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double dot = 0;
      for (int k = 0; k < 3; ++k) dot += b.R_WB[i * 3 + k] * b.R_WB[j * 3 + k];
      if (std::fabs(dot - (i == j ? 1.0 : 0.0)) > 1e-6) {
        throw InputError(who + ": R_WB is not a rotation matrix (rows not orthonormal)");
      }
    }
  }
}

}  // namespace shoal::render
