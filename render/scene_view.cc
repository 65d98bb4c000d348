#include "render/scene_view.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/error.h"
#include "render/canvas.h"
#include "render/internal/axes.h"
#include "render/internal/colorbar.h"
#include "render/internal/mesh.h"

namespace shoal::render {
namespace {

using internal::Vec3;

Color ToColor(Rgba8 c, float alpha) {
  return {c.r / 255.0f, c.g / 255.0f, c.b / 255.0f, alpha};
}

// World point of slice-plane coordinates (u, v).
Vec3 SlicePoint(SliceAxis axis, double c, double u, double v) {
  switch (axis) {
    case SliceAxis::kX:
      return {c, u, v};
    case SliceAxis::kY:
      return {u, c, v};
    case SliceAxis::kZ:
      return {u, v, c};
  }
  return {u, v, c};
}

}  // namespace

Image RenderSceneView(Renderer& renderer, const Scene3D& scene,
                      const std::vector<PlacedSlice>& slices, const SceneViewOptions& o) {
  ValidatePlotFrame(o.frame);
  if (!(o.slice_alpha > 0 && o.slice_alpha <= 1)) {
    throw InputError("scene view slice_alpha = " + std::to_string(o.slice_alpha) + "; must be in (0, 1]");
  }
  if (!(o.elevation_deg > -90 && o.elevation_deg < 90)) {
    throw InputError("scene view elevation_deg = " + std::to_string(o.elevation_deg) +
                     "; must be in (-90, 90)");
  }
  for (int a = 0; a < 3; ++a) {
    if (!(scene.tank_hi[static_cast<size_t>(a)] > scene.tank_lo[static_cast<size_t>(a)])) {
      throw InputError("scene view: tank_hi must exceed tank_lo on every axis");
    }
  }
  for (const Body3D& b : scene.bodies) ValidateBody(b);
  std::vector<double> all;
  for (const PlacedSlice& s : slices) {
    ValidateField(s.field, "scene view slice");
    all.insert(all.end(), s.field.values.begin(), s.field.values.end());
  }
  const QuantityInfo& q = Info(o.quantity);
  const ColorScale scale = ColorScale::Fit(o.scale.value_or(q.default_scale), all, q.is_signed);

  const internal::Style st = internal::Style::ForSize(o.frame.width, o.frame.height);
  Canvas c(renderer, o.frame.width, o.frame.height, Color::Hex(0xffffff));
  const double top = st.title_px * (o.frame.subtitle.empty() ? 2.4 : 3.4);
  const double bar_space = slices.empty() ? 0 : st.tick_px * 9.5;
  const double vx0 = 0, vy0 = top, vx1 = o.frame.width - bar_space, vy1 = o.frame.height;

  // Camera orbiting the tank centre.
  const Vec3 lo{scene.tank_lo[0], scene.tank_lo[1], scene.tank_lo[2]};
  const Vec3 hi{scene.tank_hi[0], scene.tank_hi[1], scene.tank_hi[2]};
  const Vec3 centre{0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
  const double radius = 0.5 * std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) +
                                        (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                        (hi[2] - lo[2]) * (hi[2] - lo[2]));
  const double fov = o.fov_deg * std::numbers::pi / 180;
  const double aspect = (vx1 - vx0) / (vy1 - vy0);
  const double fit = std::min(std::tan(fov / 2), std::tan(fov / 2) * aspect);
  const double az = o.azimuth_deg * std::numbers::pi / 180, el = o.elevation_deg * std::numbers::pi / 180;
  const Vec3 corners[8] = {{lo[0], lo[1], lo[2]}, {hi[0], lo[1], lo[2]}, {hi[0], hi[1], lo[2]},
                           {lo[0], hi[1], lo[2]}, {lo[0], lo[1], hi[2]}, {hi[0], lo[1], hi[2]},
                           {hi[0], hi[1], hi[2]}, {lo[0], hi[1], hi[2]}};
  // Camera distance: start from the bounding sphere, then twice rescale so that the tank's
  // projected corners fill 92 % of the viewport (projected size ~ 1 / distance).
  double dist = radius / fit * 1.08;
  Vec3 eye;
  internal::Mat4 view{}, proj{};
  for (int pass = 0; pass < 3; ++pass) {
    eye = {centre[0] + dist * std::cos(el) * std::cos(az),
           centre[1] + dist * std::cos(el) * std::sin(az), centre[2] + dist * std::sin(el)};
    view = internal::LookAt(eye, centre, {0, 0, 1});
    proj = internal::Perspective(fov, aspect, dist * 0.05, dist * 4);
    if (pass == 2) break;
    double fill = 0;
    for (const Vec3& p : corners) {
      const Vec2 q = internal::Project(view, proj, p, -1, -1, 1, 1);
      fill = std::max({fill, std::fabs(q.x), std::fabs(q.y)});
    }
    dist *= fill / 0.92;
  }
  auto project = [&](const Vec3& p) { return internal::Project(view, proj, p, vx0, vy0, vx1, vy1); };

  c.ClearDepth();
  // Opaque: tank floor, bodies, electrodes.
  {
    Mesh3D m;
    const Color floor = Color::Hex(0xdfe6ec);
    internal::AppendTriangle(m, {lo[0], lo[1], lo[2]}, {hi[0], lo[1], lo[2]}, {hi[0], hi[1], lo[2]}, floor);
    internal::AppendTriangle(m, {lo[0], lo[1], lo[2]}, {hi[0], hi[1], lo[2]}, {lo[0], hi[1], lo[2]}, floor);
    for (const Body3D& b : scene.bodies) {
      internal::AppendBody(m, b, b.kind == BodyKind::kAuv ? Color::Hex(0xf0b429) : Color::Hex(0x8c8c8c));
    }
    const double er = 0.012 * radius;
    for (const Electrode3D& e : scene.electrodes) {
      Body3D s;
      s.shape = ShapeKind::kSphere;
      s.radius = er;
      s.p_W = e.p_W;
      // Emitters red (+) / blue (−) as on field maps; receivers in the receiver marker's amber.
      const Color col = e.role == ElectrodeRole::kReceiver ? Color::Hex(0xe69f00)
                        : e.sign > 0                       ? Color::Hex(0xc0392b)
                                                           : Color::Hex(0x1f4e9c);
      internal::AppendBody(m, s, col, 16);
    }
    c.DrawMesh(m, view, proj, vx0, vy0, vx1, vy1, MeshStyle{});
  }
  // Transparent slices, far to near, without depth writes.
  std::vector<std::pair<double, size_t>> order;
  for (size_t i = 0; i < slices.size(); ++i) {
    const auto& f = slices[i].field;
    double depth = 0;
    internal::Project(view, proj,
                      SlicePoint(slices[i].axis, slices[i].coordinate, 0.5 * (f.x0 + f.x1()),
                                 0.5 * (f.y0 + f.y1())),
                      vx0, vy0, vx1, vy1, &depth);
    order.push_back({-depth, i});
  }
  std::sort(order.begin(), order.end());
  const ColormapKind cmap = q.colormap;
  const float alpha = static_cast<float>(o.slice_alpha);
  for (const auto& [neg_depth, i] : order) {
    (void)neg_depth;
    const PlacedSlice& s = slices[i];
    const ScalarField2D& f = s.field;
    Mesh3D m;
    // Quads between cell centres (plus the outer half cells), coloured per vertex.
    auto vertex_at = [&](int i2, int j2) {
      const int ii = std::clamp(i2, 0, f.nx - 1), jj = std::clamp(j2, 0, f.ny - 1);
      const double u = i2 < 0 ? f.x0 : i2 >= f.nx ? f.x1() : f.x0 + (i2 + 0.5) * f.dx;
      const double v = j2 < 0 ? f.y0 : j2 >= f.ny ? f.y1() : f.y0 + (j2 + 0.5) * f.dy;
      const double val = f.at(ii, jj);
      const Color col = std::isfinite(val) ? ToColor(MapColor(cmap, scale.Normalize(val)), alpha)
                                           : Color{0.85f, 0.85f, 0.85f, alpha};
      return std::pair<Vec3, Color>{SlicePoint(s.axis, s.coordinate, u, v), col};
    };
    for (int j = -1; j < f.ny; ++j) {
      for (int i2 = -1; i2 < f.nx; ++i2) {
        const auto a = vertex_at(i2, j), b = vertex_at(i2 + 1, j);
        const auto cc = vertex_at(i2 + 1, j + 1), d = vertex_at(i2, j + 1);
        for (const auto* p : {&a, &b, &cc, &a, &cc, &d}) {
          internal::AppendVertex(m, p->first, {0, 0, 1}, p->second);
        }
      }
    }
    c.DrawMesh(m, view, proj, vx0, vy0, vx1, vy1, MeshStyle{false, false, {0, 0, 1}});
  }
  // Tank edges (2D lines over the 3D picture).
  static constexpr int kEdges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                        {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  for (const auto& e : kEdges) {
    c.Line(project(corners[e[0]]), project(corners[e[1]]), st.frame_w, Color::Hex(0x37474f, 0.85f));
  }
  if (o.labels) {
    for (const Body3D& b : scene.bodies) {
      if (b.name.empty()) continue;
      const Vec2 p = project(b.p_W);
      internal::HaloText(c, p.x, p.y - st.tick_px, b.name, st.tick_px, internal::Ink(),
                         Color::Hex(0xffffff), HAlign::kCenter, VAlign::kBottom);
    }
  }
  if (!slices.empty()) {
    const double bx0 = vx1 + st.tick_px * 0.5;
    const double by0 = top + st.tick_px * 2, by1 = o.frame.height - st.tick_px * 3;
    internal::DrawColorBar(c, bx0, by0, bx0 + std::round(st.tick_px * 1.4), by1, scale, cmap, {},
                           q.symbol + " [" + q.unit + "]", st);
  }
  internal::DrawTitle(c, st, o.frame.title.empty() ? scene.name + " — setup" : o.frame.title,
                      o.frame.subtitle);
  return c.Finish();
}

}  // namespace shoal::render
