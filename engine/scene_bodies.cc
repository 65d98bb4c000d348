#include "engine/scene_bodies.h"

#include <cmath>

namespace shoal::engine {
namespace {

Eigen::Quaterniond Rotation(const Eigen::Vector3d& rpy_deg) {
  return Eigen::Quaterniond(BodyRotation(rpy_deg)).normalized();
}

ShapeModel PrimitiveShape(const PrimitiveSpec& p) {
  ShapeModel s;
  s.radius = p.radius;
  s.length = p.length;
  switch (p.kind) {
    case ShapeType::kSphere: s.kind = ShapeKind::kSphere; break;
    case ShapeType::kBox:
      s.kind = ShapeKind::kBox;
      s.half_extents = p.size / 2;
      break;
    case ShapeType::kCapsule: s.kind = ShapeKind::kCapsule; break;
    case ShapeType::kCylinder: s.kind = ShapeKind::kCylinder; break;
    case ShapeType::kCompound: SHOAL_CHECK(false) << "compound part inside a compound"; break;
  }
  return s;
}

// Projected areas across the body x, y, z axes of one primitive in its own frame.
Eigen::Vector3d ProjectedAreas(const PrimitiveSpec& p) {
  const double r = p.radius;
  switch (p.kind) {
    case ShapeType::kSphere: return Eigen::Vector3d::Constant(M_PI * r * r);
    case ShapeType::kBox:
      return {p.size.y() * p.size.z(), p.size.x() * p.size.z(), p.size.x() * p.size.y()};
    case ShapeType::kCapsule: {
      const double side = 2 * r * p.length + M_PI * r * r;
      return {M_PI * r * r, side, side};
    }
    case ShapeType::kCylinder: return {M_PI * r * r, 2 * r * p.length, 2 * r * p.length};
    case ShapeType::kCompound: break;
  }
  return Eigen::Vector3d::Zero();
}

double PrimitiveVolume(const PrimitiveSpec& p) { return ShapeVolume(PrimitiveShape(p)); }

}  // namespace

WorldModel MakeWorldModel(const SceneSpec& scene, const RunOptions& options) {
  WorldModel w;
  w.water.density = scene.tank.water_density;
  w.tank.min_W = -scene.tank.size / 2;
  w.tank.max_W = scene.tank.size / 2;
  w.max_substep = std::min(options.physics_substep, scene.simulation.dt);
  w.max_speed = options.max_body_speed;
  return w;
}

Pose InitialPose(const BodySpec& body) {
  return Pose{body.position, Rotation(body.orientation_deg)};
}

BodyModel MakeBodyModel(const SceneSpec& scene, const BodySpec& b, const RunOptions& options) {
  BodyModel m;
  m.name = b.name;
  m.start = InitialPose(b);
  const double rho = scene.tank.water_density;

  // Shape: a primitive, or a compound of primitives at their offsets.
  double volume = 0;
  Eigen::Vector3d areas = Eigen::Vector3d::Zero();
  Eigen::Vector3d added = Eigen::Vector3d::Zero();
  for (const PrimitiveSpec& p : b.shape.parts) {
    const double v = PrimitiveVolume(p);
    volume += v;
    // Areas and added mass of a part rotated in the body frame: use absolute rotated axes.
    const Eigen::Matrix3d r_BP = BodyRotation(p.orientation_deg).cwiseAbs();
    areas += r_BP * ProjectedAreas(p);
    Eigen::Vector3d ca;
    switch (p.kind) {
      case ShapeType::kSphere: ca.setConstant(options.added_mass_sphere); break;
      case ShapeType::kBox: ca.setConstant(options.added_mass_box); break;
      default:
        ca = Eigen::Vector3d(options.added_mass_axial, options.added_mass_transverse,
                             options.added_mass_transverse);
    }
    added += r_BP * (ca * rho * v);
  }
  if (b.shape.kind == ShapeType::kCompound) {
    m.shape.kind = ShapeKind::kCompound;
    for (const PrimitiveSpec& p : b.shape.parts) {
      m.shape.children.push_back({Pose{p.offset_B, Rotation(p.orientation_deg)}, PrimitiveShape(p)});
    }
  } else {
    SHOAL_CHECK(b.shape.parts.size() == 1) << b.name;
    m.shape = PrimitiveShape(b.shape.parts[0]);
  }

  m.mass = b.mass.value_or(rho * volume);
  if (b.inertia) m.inertia_B = *b.inertia;
  m.hydro.displaced_volume = b.buoyancy * m.mass / rho;
  m.hydro.quadratic_drag_B = 0.5 * rho * b.drag_coefficient * areas;
  m.hydro.linear_drag_B.setConstant(b.linear_damping);
  m.hydro.angular_linear_drag_B.setConstant(b.angular_damping);
  m.hydro.added_mass_B = added;

  const MotionSpec& mo = b.motion;
  m.motion = MotionKind::kDynamic;
  m.velocity_W = b.velocity;  // the loader allows it only on dynamic bodies
  m.path.start_time = mo.start_time;
  m.path.orient_along_path = mo.orient == MotionOrient::kPath;
  switch (mo.kind) {
    case MotionType::kStatic:
      break;
    case MotionType::kWaypoints:
      m.motion = MotionKind::kKinematic;
      m.path.kind = PathKind::kWaypoints;
      m.path.waypoints.push_back({0.0, b.position});
      for (size_t i = 0; i < mo.points.size(); ++i) m.path.waypoints.push_back({mo.times[i], mo.points[i]});
      break;
    case MotionType::kConstantVelocity:
      m.motion = MotionKind::kKinematic;
      m.path.kind = PathKind::kConstantVelocity;
      m.path.velocity_W = mo.velocity;
      m.path.angular_velocity_W = mo.angular_velocity;
      break;
    case MotionType::kCircle:
      m.motion = MotionKind::kKinematic;
      m.path.kind = PathKind::kCircle;
      m.path.center_W = mo.center;
      m.path.radius = mo.radius;
      m.path.angular_speed = (mo.clockwise ? -2.0 : 2.0) * M_PI / mo.period;
      m.path.phase = mo.start_angle_deg * M_PI / 180.0;
      break;
    case MotionType::kVelocitySetpoint: {
      ActuationModel a;
      a.kind = ActuationModel::Kind::kVelocitySetpoint;
      a.velocity_W = mo.velocity;
      a.gain = m.mass * mo.gain;  // scene: F = m gain (v_set - v)
      a.max_force = mo.max_force;
      a.start_time = mo.start_time;
      if (mo.stop_time) a.end_time = *mo.stop_time;
      m.actuations.push_back(a);
      break;
    }
    case MotionType::kForce: {
      ActuationModel a;
      a.force = mo.force;
      a.torque = mo.torque;
      a.force_in_body_frame = mo.force_in_body_frame;
      a.start_time = mo.start_time;
      if (mo.stop_time) a.end_time = *mo.stop_time;
      m.actuations.push_back(a);
      break;
    }
  }
  return m;
}

void AppendFieldShapes(const BodySpec& body, const Pose& pose, std::vector<field::Shape>* shapes) {
  // field/ puts capsule and cylinder axes along the shape's z; the scene along x.
  const Eigen::Matrix3d r_x_from_z =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d r_WB = pose.q_WB.toRotationMatrix();
  for (const PrimitiveSpec& p : body.shape.parts) {
    field::Shape s;
    s.name = body.name;
    s.where = p.loc.table;
    s.p_W = pose.p_W + r_WB * p.offset_B;
    const Eigen::Matrix3d r_WP = r_WB * BodyRotation(p.orientation_deg);
    s.R_WB = r_WP;
    s.radius = p.radius;
    s.conductivity = body.insulating ? 0.0 : body.conductivity;
    switch (p.kind) {
      case ShapeType::kSphere: s.kind = field::ShapeKind::kSphere; break;
      case ShapeType::kBox:
        s.kind = field::ShapeKind::kBox;
        s.half_extents = p.size / 2;
        break;
      case ShapeType::kCapsule:
        s.kind = field::ShapeKind::kCapsule;
        s.half_length = p.length / 2;
        s.R_WB = r_WP * r_x_from_z;
        break;
      case ShapeType::kCylinder:
        s.kind = field::ShapeKind::kCylinder;
        s.half_length = p.length / 2;
        s.R_WB = r_WP * r_x_from_z;
        break;
      case ShapeType::kCompound: SHOAL_CHECK(false) << "compound part"; break;
    }
    shapes->push_back(s);
  }
}

double BoundingRadius(const ShapeSpec& shape) {
  double r = 0;
  for (const PrimitiveSpec& p : shape.parts) {
    double own = 0;
    switch (p.kind) {
      case ShapeType::kSphere: own = p.radius; break;
      case ShapeType::kBox: own = p.size.norm() / 2; break;
      case ShapeType::kCapsule: own = p.length / 2 + p.radius; break;
      case ShapeType::kCylinder: own = std::hypot(p.length / 2, p.radius); break;
      case ShapeType::kCompound: break;
    }
    r = std::max(r, p.offset_B.norm() + own);
  }
  return r;
}

}  // namespace shoal::engine
