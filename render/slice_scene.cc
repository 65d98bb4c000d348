#include "render/slice_scene.h"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "common/error.h"

namespace shoal::render {
namespace {

// Axis indices of the plane normal and of its (u, v) coordinates (as in ExtractSlice).
struct PlaneAxes {
  int a, u, v;
};
PlaneAxes AxesOf(SliceAxis axis) {
  const int a = static_cast<int>(axis);
  return {a, a == 0 ? 1 : 0, a == 2 ? 1 : 2};
}

double BoundingRadius(const Body3D& b) {
  switch (b.shape) {
    case ShapeKind::kBox:
      return std::sqrt(b.half_extents[0] * b.half_extents[0] +
                       b.half_extents[1] * b.half_extents[1] +
                       b.half_extents[2] * b.half_extents[2]);
    case ShapeKind::kSphere:
      return b.radius;
    case ShapeKind::kCylinder:
      return std::hypot(b.radius, b.half_length);
    case ShapeKind::kCapsule:
      return b.radius + b.half_length;
  }
  return 0;
}

}  // namespace

std::optional<BodySection> CrossSection(const Body3D& body, SliceAxis axis, double c,
                                        int segments) {
  ValidateBody(body);
  if (segments < 8) throw InputError("cross-section segments = " + std::to_string(segments) + "; must be >= 8");
  const PlaneAxes ax = AxesOf(axis);
  const double dist = c - body.p_W[static_cast<size_t>(ax.a)];
  const double R = BoundingRadius(body);
  if (std::fabs(dist) > R) return std::nullopt;
  auto world = [&](double u, double v) {
    std::array<double, 3> p{};
    p[static_cast<size_t>(ax.a)] = c;
    p[static_cast<size_t>(ax.u)] = u;
    p[static_cast<size_t>(ax.v)] = v;
    return p;
  };
  const double cu = body.p_W[static_cast<size_t>(ax.u)], cv = body.p_W[static_cast<size_t>(ax.v)];
  // An interior point of the (convex) section: centroid of inside samples on a grid over the
  // bounding disc of the section.
  const double r = std::sqrt(std::max(R * R - dist * dist, 0.0));
  constexpr int kGrid = 48;
  double su = 0, sv = 0;
  int count = 0;
  for (int j = 0; j <= kGrid; ++j) {
    for (int i = 0; i <= kGrid; ++i) {
      const double u = cu - r + 2 * r * i / kGrid, v = cv - r + 2 * r * j / kGrid;
      if (Contains(body, world(u, v))) {
        su += u;
        sv += v;
        ++count;
      }
    }
  }
  if (count == 0) return std::nullopt;
  const double ou = su / count, ov = sv / count;
  BodySection s{body.name, body.kind, {}};
  s.outline.reserve(static_cast<size_t>(segments));
  for (int k = 0; k < segments; ++k) {
    const double th = 2 * std::numbers::pi * k / segments;
    const double du = std::cos(th), dv = std::sin(th);
    // Bisection on the inside/outside boundary along the ray (convex: one crossing).
    double lo = 0, hi = 2 * R;
    for (int it = 0; it < 40; ++it) {
      const double mid = 0.5 * (lo + hi);
      (Contains(body, world(ou + mid * du, ov + mid * dv)) ? lo : hi) = mid;
    }
    s.outline.push_back({ou + lo * du, ov + lo * dv});
  }
  return s;
}

SliceScene MakeSliceScene(const Scene3D& scene, SliceAxis axis, double c,
                          double electrode_distance) {
  const PlaneAxes ax = AxesOf(axis);
  const double lo = scene.tank_lo[static_cast<size_t>(ax.a)], hi = scene.tank_hi[static_cast<size_t>(ax.a)];
  if (!(c >= lo && c <= hi)) {
    char buf[160];
    std::snprintf(buf, sizeof(buf), "slice %s = %g m is outside the tank: %s must be in [%g, %g] m",
                  ToString(axis).c_str(), c, ToString(axis).c_str(), lo, hi);
    throw InputError(buf);
  }
  SliceScene s;
  s.name = scene.name;
  s.time = scene.time;
  s.tank_lo = {scene.tank_lo[static_cast<size_t>(ax.u)], scene.tank_lo[static_cast<size_t>(ax.v)]};
  s.tank_hi = {scene.tank_hi[static_cast<size_t>(ax.u)], scene.tank_hi[static_cast<size_t>(ax.v)]};
  for (const Body3D& b : scene.bodies) {
    if (auto sec = CrossSection(b, axis, c)) s.bodies.push_back(std::move(*sec));
  }
  for (const Electrode3D& e : scene.electrodes) {
    if (std::fabs(e.p_W[static_cast<size_t>(ax.a)] - c) <= electrode_distance) {
      s.electrodes.push_back({{e.p_W[static_cast<size_t>(ax.u)], e.p_W[static_cast<size_t>(ax.v)]}, e.sign, e.device, e.role});
    }
  }
  return s;
}

}  // namespace shoal::render
