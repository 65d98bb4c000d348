#include "tools/render_bridge.h"

#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "common/error.h"

namespace shoal::tools {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

render::ScalarField3D EmptyLike(const field::Grid& g) {
  render::ScalarField3D f;
  f.nx = g.nx;
  f.ny = g.ny;
  f.nz = g.nz;
  f.x0 = g.origin_W.x();
  f.y0 = g.origin_W.y();
  f.z0 = g.origin_W.z();
  f.dx = f.dy = g.h;
  f.dz = g.is_2d() ? g.sheet_depth : g.h;
  f.values.resize(static_cast<size_t>(g.num_cells()));
  return f;
}

render::Quantity BaseQuantity(render::Quantity q) {
  switch (q) {
    case render::Quantity::kPotentialDiff: return render::Quantity::kPotential;
    case render::Quantity::kFieldMagnitudeDiff: return render::Quantity::kFieldMagnitude;
    case render::Quantity::kCurrentDensityDiff: return render::Quantity::kCurrentDensity;
    default: return q;
  }
}

// The in-plane axes (u, v) of a slice normal to `axis`, as in render::ExtractSlice.
std::pair<int, int> InPlaneAxes(render::SliceAxis axis) {
  switch (axis) {
    case render::SliceAxis::kX: return {1, 2};
    case render::SliceAxis::kY: return {0, 2};
    case render::SliceAxis::kZ: break;
  }
  return {0, 1};
}

}  // namespace

render::Body3D ToRenderBody(const field::Shape& s, render::BodyKind kind) {
  render::Body3D b;
  b.name = s.name;
  b.kind = kind;
  Eigen::Matrix3d r = s.R_WB;
  switch (s.kind) {
    case field::ShapeKind::kSphere: b.shape = render::ShapeKind::kSphere; break;
    case field::ShapeKind::kBox: b.shape = render::ShapeKind::kBox; break;
    case field::ShapeKind::kCapsule: b.shape = render::ShapeKind::kCapsule; break;
    case field::ShapeKind::kCylinder: b.shape = render::ShapeKind::kCylinder; break;
  }
  if (s.kind == field::ShapeKind::kCapsule || s.kind == field::ShapeKind::kCylinder) {
    r = r * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix().transpose();
  }
  for (int a = 0; a < 3; ++a) {
    b.p_W[a] = s.p_W[a];
    b.half_extents[a] = s.half_extents[a];
    for (int c = 0; c < 3; ++c) b.R_WB[3 * a + c] = r(a, c);
  }
  b.radius = s.radius;
  b.half_length = s.half_length;
  return b;
}

render::Scene3D ToRenderScene(const engine::SceneSpec& scene,
                              const engine::FieldSnapshot& snapshot) {
  SHOAL_CHECK(snapshot.grid != nullptr && snapshot.shapes != nullptr) << "incomplete snapshot";
  const field::Grid& g = *snapshot.grid;
  render::Scene3D out;
  out.name = scene.title.empty() ? scene.source : scene.title;
  out.time = snapshot.time;
  for (int a = 0; a < 3; ++a) {
    out.tank_lo[a] = g.origin_W[a];
    out.tank_hi[a] = g.origin_W[a] + g.size()[a];
  }
  for (const field::Shape& sh : *snapshot.shapes) {
    const int b = scene.FindBody(sh.name);
    const bool auv = b >= 0 && scene.bodies[static_cast<size_t>(b)].kind == engine::BodyKind::kAuv;
    out.bodies.push_back(
        ToRenderBody(sh, auv ? render::BodyKind::kAuv : render::BodyKind::kObstacle));
  }
  for (const engine::ElectrodeMarker& e : snapshot.electrodes) {
    const render::ElectrodeRole role = e.role == "receiver" ? render::ElectrodeRole::kReceiver
                                                            : render::ElectrodeRole::kEmitter;
    out.electrodes.push_back({{e.plus_W.x(), e.plus_W.y(), e.plus_W.z()}, +1, e.device, role});
    out.electrodes.push_back({{e.minus_W.x(), e.minus_W.y(), e.minus_W.z()}, -1, e.device, role});
  }
  return out;
}

render::ScalarField3D ToScalarField3D(const field::Grid& grid, const field::CellFields& fields,
                                      const std::vector<uint8_t>& active,
                                      render::Quantity quantity) {
  SHOAL_CHECK(static_cast<int64_t>(active.size()) == grid.num_cells() &&
              fields.phi.size() == grid.num_cells())
      << "snapshot arrays do not match the grid";
  render::ScalarField3D f = EmptyLike(grid);
  const render::Quantity q = BaseQuantity(quantity);
  for (int64_t c = 0; c < grid.num_cells(); ++c) {
    double v = fields.phi[c];
    if (q == render::Quantity::kFieldMagnitude) v = fields.E.col(c).norm();
    if (q == render::Quantity::kCurrentDensity) v = fields.J.col(c).norm();
    f.values[static_cast<size_t>(c)] = active[static_cast<size_t>(c)] == 0 ? kNaN : v;
  }
  return f;
}

render::ScalarField3D ToComponentField3D(const field::Grid& grid, const field::CellFields& fields,
                                         const std::vector<uint8_t>& active, int component) {
  SHOAL_CHECK(component >= 0 && component < 3) << "E component " << component;
  render::ScalarField3D f = EmptyLike(grid);
  for (int64_t c = 0; c < grid.num_cells(); ++c) {
    f.values[static_cast<size_t>(c)] =
        active[static_cast<size_t>(c)] == 0 ? kNaN : fields.E(component, c);
  }
  return f;
}

render::ScalarField2D SheetField(const render::ScalarField3D& sheet) {
  SHOAL_CHECK(sheet.nz == 1) << "SheetField of a field with nz = " << sheet.nz;
  render::ScalarField2D f;
  f.nx = sheet.nx;
  f.ny = sheet.ny;
  f.x0 = sheet.x0;
  f.y0 = sheet.y0;
  f.dx = sheet.dx;
  f.dy = sheet.dy;
  f.values = sheet.values;
  return f;
}

SnapshotFrame CaptureFrame(const engine::SceneSpec& scene, const engine::FieldSnapshot& snapshot,
                           render::Quantity quantity) {
  SHOAL_CHECK(snapshot.grid && snapshot.map && snapshot.fields) << "incomplete snapshot";
  const field::Grid& g = *snapshot.grid;
  const std::vector<uint8_t>& active = snapshot.map->system.active;
  SnapshotFrame f;
  f.time = snapshot.time;
  f.is_2d = g.is_2d();
  f.sheet_z = g.origin_W.z() + 0.5 * g.sheet_depth;
  f.cell_size = g.h;
  f.value = ToScalarField3D(g, *snapshot.fields, active, quantity);
  for (int a = 0; a < 3; ++a) f.e[a] = ToComponentField3D(g, *snapshot.fields, active, a);
  f.scene = ToRenderScene(scene, snapshot);
  return f;
}

FrameSlice SliceFrame(const SnapshotFrame& frame, render::SliceAxis axis, double coordinate) {
  FrameSlice s;
  const auto [u, v] = InPlaneAxes(axis);
  render::ScalarField2D eu, ev;
  if (frame.is_2d) {
    if (axis != render::SliceAxis::kZ) {
      throw InputError("--slice " + render::ToString(axis) +
                       ": a 2D scene has only its sheet; use --slice z=<any> or leave it out");
    }
    s.field = SheetField(frame.value);
    eu = SheetField(frame.e[0]);
    ev = SheetField(frame.e[1]);
    s.axis = render::SliceAxis::kZ;
    s.coordinate = frame.sheet_z;
    // Every body the sheet's depth average sees is drawn: the plane distance is unlimited.
    s.overlay = render::MakeSliceScene(frame.scene, s.axis, s.coordinate, 1e9);
  } else {
    s.field = render::ExtractSlice(frame.value, axis, coordinate);
    eu = render::ExtractSlice(frame.e[u], axis, coordinate);
    ev = render::ExtractSlice(frame.e[v], axis, coordinate);
    s.axis = axis;
    s.coordinate = coordinate;
    s.overlay = render::MakeSliceScene(frame.scene, axis, coordinate, 2 * frame.cell_size);
  }
  s.e_in_plane.nx = s.field.nx;
  s.e_in_plane.ny = s.field.ny;
  s.e_in_plane.x0 = s.field.x0;
  s.e_in_plane.y0 = s.field.y0;
  s.e_in_plane.dx = s.field.dx;
  s.e_in_plane.dy = s.field.dy;
  s.e_in_plane.u = std::move(eu.values);
  s.e_in_plane.v = std::move(ev.values);
  return s;
}

}  // namespace shoal::tools
