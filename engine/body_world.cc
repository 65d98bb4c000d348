#include "engine/body_world.h"

#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <sstream>

#include "common/error.h"

namespace shoal::engine {
namespace {

// Collision margin [m]: Bullet's default 4 cm is larger than tank-scale bodies.
constexpr btScalar kMargin = btScalar(5e-4);

btVector3 ToBt(const Eigen::Vector3d& v) {
  return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z()));
}
Eigen::Vector3d FromBt(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
btTransform ToBt(const Pose& p) {
  const Eigen::Quaterniond q = p.q_WB.normalized();
  return btTransform(btQuaternion(btScalar(q.x()), btScalar(q.y()), btScalar(q.z()), btScalar(q.w())),
                     ToBt(p.p_W));
}
Pose FromBt(const btTransform& t) {
  const btQuaternion q = t.getRotation();
  Pose p;
  p.p_W = FromBt(t.getOrigin());
  p.q_WB = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized();
  return p;
}

std::unique_ptr<btCollisionShape> MakeShape(const ShapeModel& s, const std::string& name) {
  auto bad = [&](const std::string& what) {
    return InputError("body '" + name + "': " + what);
  };
  std::unique_ptr<btCollisionShape> shape;
  switch (s.kind) {
    case ShapeKind::kSphere:
      if (!(s.radius > 0)) throw bad("sphere radius must be > 0");
      shape = std::make_unique<btSphereShape>(btScalar(s.radius));
      break;
    case ShapeKind::kBox:
      if (!(s.half_extents.minCoeff() > 0)) throw bad("box half extents must be > 0");
      shape = std::make_unique<btBoxShape>(ToBt(s.half_extents));
      break;
    case ShapeKind::kCapsule:
      if (!(s.radius > 0) || !(s.length >= 0)) throw bad("capsule needs radius > 0, length >= 0");
      shape = std::make_unique<btCapsuleShapeX>(btScalar(s.radius), btScalar(s.length));
      break;
    case ShapeKind::kCylinder:
      if (!(s.radius > 0) || !(s.length > 0)) throw bad("cylinder needs radius > 0, length > 0");
      shape = std::make_unique<btCylinderShapeX>(
          btVector3(btScalar(s.length / 2), btScalar(s.radius), btScalar(s.radius)));
      break;
    case ShapeKind::kCompound: {
      if (s.children.empty()) throw bad("compound shape has no children");
      auto compound = std::make_unique<btCompoundShape>();
      for (const auto& [pose, child] : s.children) {
        if (child.kind == ShapeKind::kCompound) throw bad("nested compound shapes are not supported");
        compound->addChildShape(ToBt(pose), MakeShape(child, name).release());
      }
      shape = std::move(compound);
      break;
    }
  }
  shape->setMargin(kMargin);
  return shape;
}

void DeleteShape(btCollisionShape* shape) {
  if (auto* c = dynamic_cast<btCompoundShape*>(shape)) {
    for (int i = 0; i < c->getNumChildShapes(); ++i) delete c->getChildShape(i);
  }
  delete shape;
}

}  // namespace

double ShapeVolume(const ShapeModel& s) {
  switch (s.kind) {
    case ShapeKind::kSphere:
      return 4.0 / 3.0 * M_PI * std::pow(s.radius, 3);
    case ShapeKind::kBox:
      return 8.0 * s.half_extents.prod();
    case ShapeKind::kCapsule:
      return M_PI * s.radius * s.radius * s.length + 4.0 / 3.0 * M_PI * std::pow(s.radius, 3);
    case ShapeKind::kCylinder:
      return M_PI * s.radius * s.radius * s.length;
    case ShapeKind::kCompound: {
      double v = 0;
      for (const auto& c : s.children) v += ShapeVolume(c.second);
      return v;
    }
  }
  return 0;
}

struct BodyWorld::Impl {
  struct Entry {
    BodyModel model;
    Eigen::Vector3d inertia_B = Eigen::Vector3d::Zero();
    std::unique_ptr<btCollisionShape> shape;
    std::unique_ptr<btDefaultMotionState> motion_state;
    std::unique_ptr<btRigidBody> body;
    bool alive = false;
  };

  WorldModel model;
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  std::vector<std::unique_ptr<btCollisionShape>> wall_shapes;
  std::vector<std::unique_ptr<btRigidBody>> walls;
  std::vector<Entry> bodies;
  double time = 0.0;
  long substeps = 0;

  ~Impl() {
    for (auto& e : bodies) {
      if (e.alive) world.removeRigidBody(e.body.get());
      e.body.reset();
      DeleteShape(e.shape.release());
    }
    for (auto& w : walls) world.removeRigidBody(w.get());
  }

  void ApplyLoads(double t_next, double h) {
    for (auto& e : bodies) {
      if (!e.alive) continue;
      const BodyModel& m = e.model;
      if (m.motion == MotionKind::kKinematic) {
        // The kinematic body's target at the end of the substep; Bullet derives its velocity.
        e.motion_state->setWorldTransform(ToBt(EvaluatePath(m.path, m.start, t_next)));
      } else if (m.motion == MotionKind::kDynamic) {
        const BodyState s = StateOf(e);
        Wrench w = HydroLoads(model.water, m.hydro, m.mass, s.pose.q_WB, s.v_W, s.w_W);
        w.force_W += ActuationForce(m.actuations, t_next - h, s.pose.q_WB, s.v_W);
        w.torque_W += ActuationTorque(m.actuations, t_next - h, s.pose.q_WB);
        w = ApplyAddedMass(m.hydro, m.mass, e.inertia_B, s.pose.q_WB, w);
        e.body->applyCentralForce(ToBt(w.force_W));
        e.body->applyTorque(ToBt(w.torque_W));
      }
    }
  }

  static BodyState StateOf(const Entry& e) {
    BodyState s;
    s.pose = FromBt(e.body->getWorldTransform());
    s.v_W = FromBt(e.body->getLinearVelocity());
    s.w_W = FromBt(e.body->getAngularVelocity());
    return s;
  }

  void CheckFinite() {
    for (const auto& e : bodies) {
      if (!e.alive || e.model.motion != MotionKind::kDynamic) continue;
      const BodyState s = StateOf(e);
      const double v = s.v_W.norm(), w = s.w_W.norm();
      if (!std::isfinite(v) || !std::isfinite(w) || !s.pose.p_W.allFinite() || v > model.max_speed) {
        std::ostringstream os;
        os << "rigid-body integration diverged at t = " << time << " s: body '" << e.model.name
           << "' has speed " << v << " m/s (limit " << model.max_speed
           << " m/s), angular speed " << w
           << " rad/s; reduce the physics time step or the forces, or check drag/mass values";
        throw NumericalError(os.str());
      }
    }
  }
};

BodyWorld::BodyWorld(const WorldModel& model) : impl_(std::make_unique<Impl>()) {
  impl_->model = model;
  const TankModel& t = model.tank;
  if (!((t.max_W - t.min_W).minCoeff() > 0)) {
    std::ostringstream os;
    os << "tank: max corner (" << t.max_W.transpose() << ") must exceed min corner ("
       << t.min_W.transpose() << ") on every axis";
    throw InputError(os.str());
  }
  if (!(model.max_substep > 0)) throw InputError("physics substep must be > 0 s");
  impl_->world.setGravity(btVector3(0, 0, 0));  // weight is applied with buoyancy (hydrodynamics)
  // Six inward-facing static planes: n . x = c with n pointing into the tank.
  for (int a = 0; a < 3; ++a) {
    for (int side = 0; side < 2; ++side) {
      btVector3 n(0, 0, 0);
      n[a] = side == 0 ? 1 : -1;
      const double c = side == 0 ? t.min_W[a] : -t.max_W[a];
      auto shape = std::make_unique<btStaticPlaneShape>(n, btScalar(c));
      shape->setMargin(kMargin);
      btRigidBody::btRigidBodyConstructionInfo info(0, nullptr, shape.get());
      info.m_friction = 0.5;
      auto body = std::make_unique<btRigidBody>(info);
      impl_->world.addRigidBody(body.get());
      impl_->wall_shapes.push_back(std::move(shape));
      impl_->walls.push_back(std::move(body));
    }
  }
}

BodyWorld::~BodyWorld() = default;

int BodyWorld::AddBody(const BodyModel& b) {
  Impl::Entry e;
  e.model = b;
  e.shape = MakeShape(b.shape, b.name);
  btScalar mass = 0;
  if (b.motion == MotionKind::kDynamic) {
    if (!(b.mass > 0)) throw InputError("body '" + b.name + "': mass must be > 0 kg for a dynamic body");
    mass = btScalar(b.mass);
    if (b.inertia_B.isZero()) {
      btVector3 inertia;
      e.shape->calculateLocalInertia(mass, inertia);
      e.inertia_B = FromBt(inertia);
    } else {
      if (!(b.inertia_B.minCoeff() > 0)) throw InputError("body '" + b.name + "': inertia must be > 0");
      e.inertia_B = b.inertia_B;
    }
    // Explicit drag is stable only if the hydrodynamic time constant spans several substeps.
    for (int a = 0; a < 3; ++a) {
      const double c1 = b.hydro.linear_drag_B[a];
      if (c1 > 0 && (b.mass + b.hydro.added_mass_B[a]) / c1 < 2 * impl_->model.max_substep) {
        std::ostringstream os;
        os << "body '" << b.name << "': drag time constant (m + m_a)/c1 = "
           << (b.mass + b.hydro.added_mass_B[a]) / c1 << " s along axis " << a
           << " is shorter than two physics substeps (" << impl_->model.max_substep
           << " s); reduce the substep or the linear drag";
        throw InputError(os.str());
      }
    }
  }
  Pose start = b.start;
  if (b.motion == MotionKind::kKinematic) start = EvaluatePath(b.path, b.start, impl_->time);
  e.motion_state = std::make_unique<btDefaultMotionState>(ToBt(start));
  btRigidBody::btRigidBodyConstructionInfo info(mass, e.motion_state.get(), e.shape.get(),
                                                ToBt(e.inertia_B));
  info.m_friction = btScalar(b.friction);
  info.m_restitution = btScalar(b.restitution);
  e.body = std::make_unique<btRigidBody>(info);
  e.body->setActivationState(DISABLE_DEACTIVATION);
  if (b.motion == MotionKind::kKinematic) {
    e.body->setCollisionFlags(e.body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
  } else if (b.motion == MotionKind::kDynamic) {
    e.body->setLinearVelocity(ToBt(b.velocity_W));
  }
  impl_->world.addRigidBody(e.body.get());
  e.alive = true;
  impl_->bodies.push_back(std::move(e));
  return static_cast<int>(impl_->bodies.size()) - 1;
}

void BodyWorld::RemoveBody(int id) {
  SHOAL_CHECK(Contains(id)) << "no body " << id;
  auto& e = impl_->bodies[id];
  impl_->world.removeRigidBody(e.body.get());
  e.alive = false;
}

void BodyWorld::SetHydro(int id, const BodyHydroModel& hydro) {
  SHOAL_CHECK(Contains(id)) << "no body " << id;
  impl_->bodies[id].model.hydro = hydro;
}

void BodyWorld::CommandVelocity(int id, const Eigen::Vector3d& v_W, const Eigen::Vector3d& w_W) {
  SHOAL_CHECK(Contains(id)) << "no body " << id;
  Impl::Entry& e = impl_->bodies[id];
  BodyModel& m = e.model;
  if (m.motion == MotionKind::kStatic) {
    throw InputError("body '" + m.name + "' is static and cannot be given a velocity");
  }
  if (m.motion == MotionKind::kKinematic) {
    PathModel path;
    path.kind = PathKind::kConstantVelocity;
    path.velocity_W = v_W;
    path.angular_velocity_W = w_W;
    path.start_time = impl_->time;
    path.orient_along_path = m.path.orient_along_path;
    m.start = Impl::StateOf(e).pose;
    m.path = path;
    return;
  }
  for (ActuationModel& a : m.actuations) {
    if (a.kind == ActuationModel::Kind::kVelocitySetpoint) {
      a.velocity_W = v_W;
      a.start_time = std::min(a.start_time, impl_->time);
      a.end_time = 1e300;
      return;
    }
  }
  ActuationModel a;
  a.kind = ActuationModel::Kind::kVelocitySetpoint;
  a.start_time = impl_->time;
  a.velocity_W = v_W;
  a.gain = 5.0 * m.mass;
  m.actuations.push_back(a);
}

bool BodyWorld::Contains(int id) const {
  return id >= 0 && id < static_cast<int>(impl_->bodies.size()) && impl_->bodies[id].alive;
}

void BodyWorld::Step(double dt) {
  SHOAL_CHECK(dt > 0) << dt;
  const int n = std::max(1, static_cast<int>(std::ceil(dt / impl_->model.max_substep - 1e-9)));
  const double h = dt / n;
  const double t0 = impl_->time;
  for (int k = 0; k < n; ++k) {
    const double t_next = t0 + (k + 1) * h;
    impl_->ApplyLoads(t_next, h);
    impl_->world.stepSimulation(btScalar(h), 0);  // maxSubSteps = 0: exactly one step of h
    impl_->time = t_next;
    ++impl_->substeps;
    impl_->CheckFinite();
  }
}

double BodyWorld::time() const { return impl_->time; }

BodyState BodyWorld::state(int id) const {
  SHOAL_CHECK(id >= 0 && id < static_cast<int>(impl_->bodies.size())) << id;
  return Impl::StateOf(impl_->bodies[id]);
}

const BodyModel& BodyWorld::model(int id) const {
  SHOAL_CHECK(id >= 0 && id < static_cast<int>(impl_->bodies.size())) << id;
  return impl_->bodies[id].model;
}

int BodyWorld::num_contacts() const {
  int count = 0;
  const int n = impl_->dispatcher.getNumManifolds();
  for (int i = 0; i < n; ++i) {
    if (impl_->dispatcher.getManifoldByIndexInternal(i)->getNumContacts() > 0) ++count;
  }
  return count;
}

long BodyWorld::num_substeps() const { return impl_->substeps; }

}  // namespace shoal::engine
