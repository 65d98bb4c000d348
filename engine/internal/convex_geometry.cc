#include "engine/internal/convex_geometry.h"

#include <algorithm>
#include <cmath>

namespace shoal::engine::internal {

std::vector<PlacedPrimitive> PlaceShape(const ShapeSpec& shape,
                                        const Eigen::Vector3d& position_W,
                                        const Eigen::Vector3d& orientation_deg) {
  const Eigen::Matrix3d R_WB = BodyRotation(orientation_deg);
  std::vector<PlacedPrimitive> placed;
  for (const PrimitiveSpec& part : shape.parts) {
    PlacedPrimitive p;
    p.type = part.kind;
    p.radius = part.radius;
    p.length = part.length;
    p.half = 0.5 * part.size;
    p.R_WP = R_WB * BodyRotation(part.orientation_deg);
    p.p_W = position_W + R_WB * part.offset_B;
    placed.push_back(p);
  }
  return placed;
}

Eigen::Vector3d Support(const PlacedPrimitive& p, const Eigen::Vector3d& d_W) {
  const Eigen::Vector3d d = p.R_WP.transpose() * d_W;  // direction in the primitive frame
  auto sign = [](double v) { return v >= 0.0 ? 1.0 : -1.0; };
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
  switch (p.type) {
    case ShapeType::kSphere:
      q = p.radius * d.normalized();
      break;
    case ShapeType::kBox:
      q = Eigen::Vector3d(sign(d.x()) * p.half.x(), sign(d.y()) * p.half.y(),
                          sign(d.z()) * p.half.z());
      break;
    case ShapeType::kCapsule:
      q = Eigen::Vector3d(sign(d.x()) * 0.5 * p.length, 0.0, 0.0) + p.radius * d.normalized();
      break;
    case ShapeType::kCylinder: {
      // Flat end caps normal to x; the rim point farthest along the radial part of d.
      const double radial = std::hypot(d.y(), d.z());
      q.x() = sign(d.x()) * 0.5 * p.length;
      if (radial > 0.0) {
        q.y() = p.radius * d.y() / radial;
        q.z() = p.radius * d.z() / radial;
      }
      break;
    }
    case ShapeType::kCompound:
      break;  // never placed
  }
  return p.p_W + p.R_WP * q;
}

double BoundingRadius(const PlacedPrimitive& p) {
  switch (p.type) {
    case ShapeType::kSphere: return p.radius;
    case ShapeType::kBox: return p.half.norm();
    case ShapeType::kCapsule: return 0.5 * p.length + p.radius;
    case ShapeType::kCylinder: return std::hypot(0.5 * p.length, p.radius);
    case ShapeType::kCompound: break;
  }
  return 0.0;
}

double SignedDistance(const PlacedPrimitive& p, const Eigen::Vector3d& q_W) {
  const Eigen::Vector3d q = p.R_WP.transpose() * (q_W - p.p_W);
  switch (p.type) {
    case ShapeType::kSphere:
      return q.norm() - p.radius;
    case ShapeType::kBox: {
      // Exact box SDF: outside part plus (negative) inside part.
      const Eigen::Vector3d e = q.cwiseAbs() - p.half;
      return e.cwiseMax(0.0).norm() + std::min(e.maxCoeff(), 0.0);
    }
    case ShapeType::kCapsule: {
      const double h = 0.5 * p.length;
      const Eigen::Vector3d axis_point(std::clamp(q.x(), -h, h), 0.0, 0.0);
      return (q - axis_point).norm() - p.radius;
    }
    case ShapeType::kCylinder: {
      // Exact capped-cylinder SDF in (axial, radial) coordinates.
      const double ea = std::abs(q.x()) - 0.5 * p.length;
      const double er = std::hypot(q.y(), q.z()) - p.radius;
      return std::hypot(std::max(ea, 0.0), std::max(er, 0.0)) + std::min(std::max(ea, er), 0.0);
    }
    case ShapeType::kCompound:
      break;
  }
  return 0.0;
}

namespace {

using Vec = Eigen::Vector3d;

// Support of the Minkowski difference A - B.
Vec SupportDiff(const PlacedPrimitive& a, const PlacedPrimitive& b, const Vec& d) {
  return Support(a, d) - Support(b, -d);
}

Vec TripleCross(const Vec& a, const Vec& b, const Vec& c) { return a.cross(b).cross(c); }

constexpr double kTiny = 1e-30;  // squared length below which a search direction has vanished

// GJK simplex update. `s` holds 1..4 points, newest last. Returns true when the origin is
// inside (or on) the simplex; otherwise shrinks `s` to the feature nearest the origin and sets
// the next search direction `d` towards the origin.
bool DoSimplex(std::vector<Vec>& s, Vec& d) {
  const Vec a = s.back();
  const Vec ao = -a;
  if (s.size() == 2) {
    const Vec b = s[0];
    const Vec ab = b - a;
    if (ab.dot(ao) > 0.0) {
      d = TripleCross(ab, ao, ab);
      if (d.squaredNorm() < kTiny * std::max(1.0, ab.squaredNorm())) return true;  // on segment
    } else {
      s = {a};
      d = ao;
    }
    return false;
  }
  if (s.size() == 3) {
    const Vec b = s[1], c = s[0];
    const Vec ab = b - a, ac = c - a;
    const Vec abc = ab.cross(ac);
    if (abc.cross(ac).dot(ao) > 0.0) {
      if (ac.dot(ao) > 0.0) {
        s = {c, a};
        d = TripleCross(ac, ao, ac);
        if (d.squaredNorm() < kTiny) return true;
      } else {
        s = {b, a};
        return DoSimplex(s, d);
      }
      return false;
    }
    if (ab.cross(abc).dot(ao) > 0.0) {
      s = {b, a};
      return DoSimplex(s, d);
    }
    const double side = abc.dot(ao);
    if (side == 0.0) return true;  // origin inside the triangle
    if (side > 0.0) {
      d = abc;
    } else {
      s = {b, c, a};
      d = -abc;
    }
    return false;
  }
  // Tetrahedron {d, c, b, a}: test the three faces that contain the newest point a, each
  // normal oriented away from the opposite vertex (so no winding convention is needed).
  const Vec b = s[2], c = s[1], e = s[0];
  const Vec faces[3][3] = {{b, c, e}, {c, e, b}, {e, b, c}};  // edge p, q; opposite vertex
  for (const auto& f : faces) {
    Vec n = (f[0] - a).cross(f[1] - a);
    if (n.dot(f[2] - a) > 0.0) n = -n;
    if (n.dot(ao) > 0.0) {
      s = {f[1], f[0], a};
      return DoSimplex(s, d);
    }
  }
  return true;
}

}  // namespace

bool Intersect(const PlacedPrimitive& a, const PlacedPrimitive& b) {
  // Quick reject by bounding spheres.
  const double reach = BoundingRadius(a) + BoundingRadius(b);
  if ((a.p_W - b.p_W).squaredNorm() > reach * reach) return false;

  Vec d = b.p_W - a.p_W;
  if (d.squaredNorm() < kTiny) d = Vec::UnitX();
  std::vector<Vec> s = {SupportDiff(a, b, d)};
  d = -s[0];
  if (d.squaredNorm() < kTiny) return true;  // the support point is the origin
  constexpr int kMaxIterations = 128;  // GJK converges in a handful; this bounds rounding loops
  for (int it = 0; it < kMaxIterations; ++it) {
    const Vec p = SupportDiff(a, b, d);
    if (p.dot(d) < 0.0) return false;  // a separating direction exists
    s.push_back(p);
    if (DoSimplex(s, d)) return true;
    if (d.squaredNorm() < kTiny) return true;
  }
  return true;  // no separating axis found: treat as touching (conservative)
}

}  // namespace shoal::engine::internal
