#include "render/internal/mesh.h"

#include <cmath>
#include <numbers>

namespace shoal::render::internal {
namespace {

Vec3 Add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3 Sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 Scale(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double Dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 Normalize(const Vec3& a) {
  const double n = std::sqrt(Dot(a, a));
  return n > 0 ? Scale(a, 1 / n) : Vec3{0, 0, 1};
}

// Body frame -> world.
struct Pose {
  const Body3D& b;
  Vec3 Dir(const Vec3& v) const {  // R_WB v
    return {b.R_WB[0] * v[0] + b.R_WB[1] * v[1] + b.R_WB[2] * v[2],
            b.R_WB[3] * v[0] + b.R_WB[4] * v[1] + b.R_WB[5] * v[2],
            b.R_WB[6] * v[0] + b.R_WB[7] * v[1] + b.R_WB[8] * v[2]};
  }
  Vec3 Point(const Vec3& v) const { return Add(b.p_W, Dir(v)); }
};

// Surface of revolution about the body x axis: profile points (x, r) with normals (nx, nr).
struct ProfilePoint {
  double x, r, nx, nr;
};

void AppendRevolution(Mesh3D& m, const Pose& pose, const std::vector<ProfilePoint>& prof,
                      int segments, Color color) {
  auto at = [&](const ProfilePoint& q, double th, Vec3* p, Vec3* n) {
    const double c = std::cos(th), s = std::sin(th);
    *p = pose.Point({q.x, q.r * c, q.r * s});
    *n = pose.Dir({q.nx, q.nr * c, q.nr * s});
  };
  for (size_t i = 0; i + 1 < prof.size(); ++i) {
    for (int k = 0; k < segments; ++k) {
      const double t0 = 2 * std::numbers::pi * k / segments;
      const double t1 = 2 * std::numbers::pi * (k + 1) / segments;
      Vec3 p00, p01, p10, p11, n00, n01, n10, n11;
      at(prof[i], t0, &p00, &n00);
      at(prof[i], t1, &p01, &n01);
      at(prof[i + 1], t0, &p10, &n10);
      at(prof[i + 1], t1, &p11, &n11);
      AppendVertex(m, p00, n00, color);
      AppendVertex(m, p10, n10, color);
      AppendVertex(m, p11, n11, color);
      AppendVertex(m, p00, n00, color);
      AppendVertex(m, p11, n11, color);
      AppendVertex(m, p01, n01, color);
    }
  }
}

}  // namespace

void AppendVertex(Mesh3D& m, const Vec3& p, const Vec3& n, Color c) {
  m.positions.insert(m.positions.end(), {static_cast<float>(p[0]), static_cast<float>(p[1]),
                                         static_cast<float>(p[2])});
  m.normals.insert(m.normals.end(), {static_cast<float>(n[0]), static_cast<float>(n[1]),
                                     static_cast<float>(n[2])});
  m.colors.insert(m.colors.end(), {c.r, c.g, c.b, c.a});
}

void AppendTriangle(Mesh3D& m, const Vec3& a, const Vec3& b, const Vec3& c, Color color) {
  const Vec3 n = Normalize(Cross(Sub(b, a), Sub(c, a)));
  AppendVertex(m, a, n, color);
  AppendVertex(m, b, n, color);
  AppendVertex(m, c, n, color);
}

void AppendBody(Mesh3D& m, const Body3D& b, Color color, int segments) {
  const Pose pose{b};
  switch (b.shape) {
    case ShapeKind::kBox: {
      const Vec3 h = {b.half_extents[0], b.half_extents[1], b.half_extents[2]};
      for (int axis = 0; axis < 3; ++axis) {
        for (int sign : {-1, 1}) {
          const int u = (axis + 1) % 3, v = (axis + 2) % 3;
          auto corner = [&](double su, double sv) {
            Vec3 p{0, 0, 0};
            p[static_cast<size_t>(axis)] = sign * h[static_cast<size_t>(axis)];
            p[static_cast<size_t>(u)] = su * h[static_cast<size_t>(u)];
            p[static_cast<size_t>(v)] = sv * h[static_cast<size_t>(v)];
            return pose.Point(p);
          };
          Vec3 a = corner(-1, -1), bb = corner(1, -1), c = corner(1, 1), d = corner(-1, 1);
          if (sign < 0) std::swap(bb, d);
          AppendTriangle(m, a, bb, c, color);
          AppendTriangle(m, a, c, d, color);
        }
      }
      break;
    }
    case ShapeKind::kSphere: {
      std::vector<ProfilePoint> prof;
      const int rings = segments / 2;
      for (int i = 0; i <= rings; ++i) {
        const double th = std::numbers::pi * (1.0 - static_cast<double>(i) / rings);  // pi -> 0
        prof.push_back({b.radius * std::cos(th), b.radius * std::sin(th), std::cos(th), std::sin(th)});
      }
      AppendRevolution(m, pose, prof, segments, color);
      break;
    }
    case ShapeKind::kCylinder: {
      const double L = b.half_length, r = b.radius;
      AppendRevolution(m, pose, {{-L, 0, -1, 0}, {-L, r, -1, 0}}, segments, color);
      AppendRevolution(m, pose, {{-L, r, 0, 1}, {L, r, 0, 1}}, segments, color);
      AppendRevolution(m, pose, {{L, r, 1, 0}, {L, 0, 1, 0}}, segments, color);
      break;
    }
    case ShapeKind::kCapsule: {
      std::vector<ProfilePoint> prof;
      const int q = segments / 4;
      for (int i = 0; i <= q; ++i) {  // back hemisphere
        const double th = std::numbers::pi * (1.0 - 0.5 * i / q);
        prof.push_back({-b.half_length + b.radius * std::cos(th), b.radius * std::sin(th),
                        std::cos(th), std::sin(th)});
      }
      for (int i = 0; i <= q; ++i) {  // front hemisphere
        const double th = std::numbers::pi * 0.5 * (1.0 - static_cast<double>(i) / q);
        prof.push_back({b.half_length + b.radius * std::cos(th), b.radius * std::sin(th),
                        std::cos(th), std::sin(th)});
      }
      AppendRevolution(m, pose, prof, segments, color);
      break;
    }
  }
}

Mat4 LookAt(const Vec3& eye, const Vec3& target, const Vec3& up) {
  const Vec3 f = Normalize(Sub(target, eye));
  const Vec3 s = Normalize(Cross(f, up));
  const Vec3 u = Cross(s, f);
  Mat4 m{};
  m[0] = static_cast<float>(s[0]);
  m[4] = static_cast<float>(s[1]);
  m[8] = static_cast<float>(s[2]);
  m[1] = static_cast<float>(u[0]);
  m[5] = static_cast<float>(u[1]);
  m[9] = static_cast<float>(u[2]);
  m[2] = static_cast<float>(-f[0]);
  m[6] = static_cast<float>(-f[1]);
  m[10] = static_cast<float>(-f[2]);
  m[12] = static_cast<float>(-Dot(s, eye));
  m[13] = static_cast<float>(-Dot(u, eye));
  m[14] = static_cast<float>(Dot(f, eye));
  m[15] = 1;
  return m;
}

Mat4 Perspective(double fov, double aspect, double n, double f) {
  const double t = 1.0 / std::tan(fov / 2);
  Mat4 m{};
  m[0] = static_cast<float>(t / aspect);
  m[5] = static_cast<float>(t);
  m[10] = static_cast<float>((f + n) / (n - f));
  m[11] = -1;
  m[14] = static_cast<float>(2 * f * n / (n - f));
  return m;
}

Vec2 Project(const Mat4& view, const Mat4& proj, const Vec3& p, double x0, double y0, double x1,
             double y1, double* depth) {
  double e[4], c[4];
  for (int r = 0; r < 4; ++r) {
    e[r] = view[static_cast<size_t>(r)] * p[0] + view[static_cast<size_t>(4 + r)] * p[1] +
           view[static_cast<size_t>(8 + r)] * p[2] + view[static_cast<size_t>(12 + r)];
  }
  for (int r = 0; r < 4; ++r) {
    c[r] = proj[static_cast<size_t>(r)] * e[0] + proj[static_cast<size_t>(4 + r)] * e[1] +
           proj[static_cast<size_t>(8 + r)] * e[2] + proj[static_cast<size_t>(12 + r)] * e[3];
  }
  if (depth != nullptr) *depth = -e[2];
  const double nx = c[0] / c[3], ny = c[1] / c[3];
  return {x0 + (nx + 1) * 0.5 * (x1 - x0), y1 - (ny + 1) * 0.5 * (y1 - y0)};
}

}  // namespace shoal::render::internal
