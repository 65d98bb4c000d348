#pragma once
// Triangle meshes of the body shapes and a little 3D math (column-major 4x4 matrices).
#include <array>

#include "render/canvas.h"
#include "render/scene.h"

namespace shoal::render::internal {

using Vec3 = std::array<double, 3>;
using Mat4 = std::array<float, 16>;  // column-major, as glUniformMatrix4fv expects

// Appends the triangulated surface of a body (boxes: 12 triangles; round shapes: `segments`
// around) with the given colour.
void AppendBody(Mesh3D& mesh, const Body3D& body, Color color, int segments = 32);
// Appends one triangle with flat normal.
void AppendTriangle(Mesh3D& mesh, const Vec3& a, const Vec3& b, const Vec3& c, Color color);
// Appends a vertex.
void AppendVertex(Mesh3D& mesh, const Vec3& p, const Vec3& n, Color color);

Mat4 LookAt(const Vec3& eye, const Vec3& target, const Vec3& up);
Mat4 Perspective(double fov_y_rad, double aspect, double z_near, double z_far);
// Screen position [px] of a world point through view and projection into the viewport
// [x0, x1] x [y0, y1]; `depth` receives the eye-space distance along the view direction.
Vec2 Project(const Mat4& view, const Mat4& proj, const Vec3& p, double x0, double y0, double x1,
             double y1, double* depth = nullptr);

}  // namespace shoal::render::internal
