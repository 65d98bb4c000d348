#include "engine/scene_validation.h"

#include <cmath>
#include <string>
#include <vector>

#include "engine/internal/convex_geometry.h"
#include "engine/internal/toml_reader.h"

namespace shoal::engine {
namespace {

using internal::FormatNumber;
using internal::PlacedPrimitive;

std::string Point(const Eigen::Vector3d& p) {
  return "[" + FormatNumber(p.x()) + ", " + FormatNumber(p.y()) + ", " + FormatNumber(p.z()) +
         "]";
}

std::string BodyLabel(const BodySpec& b) {
  return std::string(ToString(b.kind)) + " '" + b.name + "'";
}

constexpr double kWallSlack = 1e-12;  // [m] rounding allowance for "on the wall"

// Throws when the placed primitives leave the water box.
void CheckInsideTank(const SceneSpec& scene,
                     const BodySpec& body,
                     const std::vector<PlacedPrimitive>& parts,
                     const SourceLocation& where,
                     const std::string& when) {
  const Eigen::Vector3d half = 0.5 * scene.tank.size;
  for (const PlacedPrimitive& p : parts) {
    for (int a = 0; a < 3; ++a) {
      const double hi = internal::Support(p, Eigen::Vector3d::Unit(a))[a];
      const double lo = internal::Support(p, -Eigen::Vector3d::Unit(a))[a];
      if (hi > half[a] + kWallSlack || lo < -half[a] - kWallSlack)
        throw InputError(where, BodyLabel(body) + " sticks out of the water" + when + ": its " +
                                    "xyz"[a] + " extent [" + FormatNumber(lo) + ", " +
                                    FormatNumber(hi) + "] m leaves the tank [" +
                                    FormatNumber(-half[a]) + ", " + FormatNumber(half[a]) +
                                    "] m; move it inward, shrink it, or enlarge tank.size");
    }
  }
}

struct PlacedBody {
  const BodySpec* spec;
  std::vector<PlacedPrimitive> parts;
};

struct Electrode {
  const DeviceSpec* device;
  std::string label;        // "device 'D1' emitter plus"
  SourceLocation where;
  Eigen::Vector3d p_W;
};

}  // namespace

Eigen::Vector3d ElectrodeWorldPosition(const SceneSpec& scene,
                                       const DeviceSpec& device,
                                       const Eigen::Vector3d& p_device) {
  if (device.body.empty()) return p_device;
  const int b = scene.FindBody(device.body);
  SHOAL_CHECK(b >= 0) << "device '" << device.name << "' rides on unknown body '" << device.body
                      << "' (the loader checks this)";
  const BodySpec& body = scene.bodies[b];
  return body.position + BodyRotation(body.orientation_deg) * p_device;
}

void ValidateSceneGeometry(const SceneSpec& scene) {
  const Eigen::Vector3d half = 0.5 * scene.tank.size;
  const int axes = scene.field.dimension;  // 2D: the field ignores z for electrodes

  // Ground point in the (closed) water box.
  if ((scene.tank.ground_position.cwiseAbs() - half).maxCoeff() > kWallSlack)
    throw InputError(scene.tank.loc.Of("ground_position"),
                     "tank.ground_position " + Point(scene.tank.ground_position) +
                         " m is outside the water (tank " + Point(-half) + " to " + Point(half) +
                         " m); put it inside or on a wall");

  // Bodies inside the tank, at t = 0 and along their kinematic paths.
  std::vector<PlacedBody> placed;
  for (const BodySpec& b : scene.bodies) {
    PlacedBody pb{&b, internal::PlaceShape(b.shape, b.position, b.orientation_deg)};
    CheckInsideTank(scene, b, pb.parts, b.loc.Of("position"), " at t = 0");
    for (size_t i = 0; i < b.motion.points.size(); ++i) {
      const Eigen::Vector3d& q = b.motion.points[i];
      if ((q.cwiseAbs() - half).maxCoeff() > kWallSlack)
        throw InputError(b.motion.loc.Of("points"),
                         BodyLabel(b) + ": waypoint " + std::to_string(i + 1) + " " + Point(q) +
                             " m is outside the water; keep the path inside the tank");
    }
    if (b.motion.kind == MotionType::kCircle) {
      const Eigen::Vector3d& c = b.motion.center;
      const double r = b.motion.radius;
      if (std::abs(c.x()) + r > half.x() + kWallSlack ||
          std::abs(c.y()) + r > half.y() + kWallSlack || std::abs(c.z()) > half.z())
        throw InputError(b.motion.loc.Of("radius"),
                         BodyLabel(b) + ": the circle about " + Point(c) + " m with radius " +
                             FormatNumber(r) + " m leaves the water; shrink it or move it");
    }
    placed.push_back(std::move(pb));
  }

  // No overlaps among bodies present at t = 0.
  for (size_t i = 0; i < placed.size(); ++i) {
    if (!placed[i].spec->present) continue;
    for (size_t j = i + 1; j < placed.size(); ++j) {
      if (!placed[j].spec->present) continue;
      for (const PlacedPrimitive& a : placed[i].parts)
        for (const PlacedPrimitive& b : placed[j].parts)
          if (internal::Intersect(a, b))
            throw InputError(placed[j].spec->loc.Of("position"),
                             BodyLabel(*placed[j].spec) + " overlaps " +
                                 BodyLabel(*placed[i].spec) +
                                 " at t = 0 (their shapes intersect); move them apart");
    }
  }

  // Electrodes.
  std::vector<Electrode> electrodes;
  bool any_emitter = false;
  for (const DeviceSpec& d : scene.devices) {
    const std::string name = "device '" + d.name + "'";
    if (d.emitter) any_emitter = any_emitter || d.emit || d.mode == DeviceMode::kCurrent;
    auto add_pair = [&](const std::optional<ElectrodePairSpec>& pair, const char* what) {
      if (!pair) return;
      electrodes.push_back({&d, name + " " + what + " plus", pair->loc.Of("plus"),
                            ElectrodeWorldPosition(scene, d, pair->plus)});
      electrodes.push_back({&d, name + " " + what + " minus", pair->loc.Of("minus"),
                            ElectrodeWorldPosition(scene, d, pair->minus)});
      // The field must resolve the dipole: its poles at least two cells apart.
      const double span = (pair->plus - pair->minus).head(axes).norm();
      if (span < 2.0 * scene.field.cell_size)
        throw InputError(pair->loc.Of("minus"),
                         name + " " + what + ": the pair is " + FormatNumber(span) +
                             " m long, under two grid cells (field.cell_size = " +
                             FormatNumber(scene.field.cell_size) +
                             " m); lower field.cell_size or widen the pair");
    };
    add_pair(d.emitter, "emitter");
    add_pair(d.receiver, "receiver");
  }

  for (size_t i = 0; i < electrodes.size(); ++i) {
    const Electrode& e = electrodes[i];
    const double r = e.device->electrode_radius;
    for (int a = 0; a < axes; ++a) {
      if (std::abs(e.p_W[a]) > half[a] - r + kWallSlack)
        throw InputError(e.where, e.label + " electrode at " + Point(e.p_W) +
                                      " m (world) is outside the water: it must stay " +
                                      FormatNumber(r) + " m (its radius) inside the tank's " +
                                      "xyz"[a] + " range [" + FormatNumber(-half[a]) + ", " +
                                      FormatNumber(half[a]) + "] m; move it inward");
    }
    for (const PlacedBody& pb : placed) {
      const BodySpec& b = *pb.spec;
      const bool own = b.name == e.device->body;
      if (!b.insulating || (!b.present && !own)) continue;
      for (const PlacedPrimitive& p : pb.parts)
        if (internal::SignedDistance(p, e.p_W) < 0.0)
          throw InputError(e.where, e.label + " electrode at " + Point(e.p_W) +
                                        " m (world) lies inside insulating " + BodyLabel(b) +
                                        "; electrodes must touch the water: move it onto or "
                                        "outside the surface");
    }
    for (size_t j = 0; j < i; ++j) {
      const Electrode& o = electrodes[j];
      const double gap = (e.p_W - o.p_W).head(axes).norm();
      const double touch = r + o.device->electrode_radius;
      if (gap < touch)
        throw InputError(e.where, e.label + " electrode touches " + o.label + " (centres " +
                                      FormatNumber(gap) + " m apart, radii sum " +
                                      FormatNumber(touch) + " m" +
                                      (axes == 2 ? ", in the 2D sheet" : "") +
                                      "); move them apart");
    }
  }

  if (!scene.devices.empty() && !any_emitter)
    throw InputError(scene.devices.front().loc.table,
                     "no device emits (all have emit = false): nothing drives the field and "
                     "every received signal would be zero; let at least one device emit");
}

}  // namespace shoal::engine
