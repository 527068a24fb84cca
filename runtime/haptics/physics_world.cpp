#include "runtime/haptics/physics_world.hpp"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <numbers>
#include <vector>

namespace imp::haptics {
namespace {

btVector3 bt(const Eigen::Vector3d& v) { return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z())); }
Eigen::Vector3d eig(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

btTransform bt(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  return btTransform(btQuaternion(btScalar(q.x()), btScalar(q.y()), btScalar(q.z()), btScalar(q.w())), bt(T.translation()));
}

Eigen::Isometry3d eig(const btTransform& T) {
  const btQuaternion q = T.getRotation();
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
  out.translation() = eig(T.getOrigin());
  return out;
}

// Collision margins of a millimetre at most: Bullet's default (4 cm) would round a
// wrench's 5 mm jaw into a blob and keep the tool centimetres off the desk.
constexpr double kMaxMargin = 0.001;

std::unique_ptr<btCollisionShape> makeShape(const Shape& s) {
  std::unique_ptr<btCollisionShape> shape;
  double smallest = 0;
  switch (s.kind) {
    case ShapeKind::Box:
      shape = std::make_unique<btBoxShape>(bt(s.size / 2));
      smallest = s.size.minCoeff() / 2;
      break;
    case ShapeKind::Sphere:
      return std::make_unique<btSphereShape>(btScalar(s.radius));  // its margin is its radius
    case ShapeKind::Cylinder:
      shape = std::make_unique<btCylinderShapeZ>(btVector3(btScalar(s.radius), btScalar(s.radius), btScalar(s.length / 2)));
      smallest = std::min(s.radius, s.length / 2);
      break;
    case ShapeKind::Capsule:
      return std::make_unique<btCapsuleShapeZ>(btScalar(s.radius), btScalar(s.length));
    case ShapeKind::Plane:
      return std::make_unique<btStaticPlaneShape>(bt(s.normal), btScalar(s.offset));
  }
  shape->setMargin(btScalar(std::min(kMaxMargin, 0.2 * smallest)));
  return shape;
}

double volume(const Shape& s) {
  const double pi = std::numbers::pi;
  switch (s.kind) {
    case ShapeKind::Box: return s.size.prod();
    case ShapeKind::Sphere: return 4.0 / 3.0 * pi * s.radius * s.radius * s.radius;
    case ShapeKind::Cylinder: return pi * s.radius * s.radius * s.length;
    case ShapeKind::Capsule: return pi * s.radius * s.radius * (s.length + 4.0 / 3.0 * s.radius);
    case ShapeKind::Plane: return 0;
  }
  return 0;
}

}  // namespace

struct PhysicsWorld::Impl {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  btRigidBody* tool = nullptr;
  std::vector<btRigidBody*> objects;
  btTransform T_body_tool;  // the tool frame in the tool body's (principal axes) frame
  double toolMass = 0;

  ~Impl() {
    for (auto& b : bodies) world.removeRigidBody(b.get());
  }
  btRigidBody* addBody(btCollisionShape* shape, double mass, const btVector3& inertia, const btTransform& pose,
                       const Material& material) {
    btRigidBody::btRigidBodyConstructionInfo info(btScalar(mass), nullptr, shape, inertia);
    info.m_startWorldTransform = pose;
    info.m_friction = btScalar(material.friction);
    info.m_restitution = btScalar(material.restitution);
    bodies.push_back(std::make_unique<btRigidBody>(info));
    world.addRigidBody(bodies.back().get());
    return bodies.back().get();
  }
  void buildTool(const ToolSpec& spec);
  void addBody(const BodySpec& spec);
};

// The tool's compound shape about its principal axes: Bullet's bodies rotate about
// their centre of mass, and the coupling point (the tool frame's origin) is offset from it.
void PhysicsWorld::Impl::buildTool(const ToolSpec& spec) {
  auto compound = std::make_unique<btCompoundShape>();
  std::vector<btScalar> masses;
  double totalVolume = 0;
  for (const Shape& s : spec.shapes) totalVolume += volume(s);
  for (const Shape& s : spec.shapes) {
    shapes.push_back(makeShape(s));
    compound->addChildShape(bt(s.pose), shapes.back().get());
    masses.push_back(btScalar(spec.massKg * volume(s) / totalVolume));
  }
  btTransform principal;
  btVector3 inertia;
  if (spec.centerOfMass) {
    principal = btTransform(btQuaternion::getIdentity(), bt(*spec.centerOfMass));
    inertia = bt(*spec.inertiaKgM2);
  } else {
    compound->calculatePrincipalAxisTransform(masses.data(), principal, inertia);
  }
  T_body_tool = principal.inverse();
  for (int i = 0; i < compound->getNumChildShapes(); ++i)
    compound->updateChildTransform(i, T_body_tool * compound->getChildTransform(i));
  toolMass = spec.massKg;
  tool = addBody(compound.get(), spec.massKg, inertia, principal, spec.material);
  shapes.push_back(std::move(compound));
  tool->setDamping(btScalar(spec.linearDamping), btScalar(spec.angularDamping));
  tool->setActivationState(DISABLE_DEACTIVATION);  // it is always held
}

void PhysicsWorld::Impl::addBody(const BodySpec& spec) {
  shapes.push_back(makeShape(spec.shape));
  btCollisionShape* shape = shapes.back().get();
  btVector3 inertia(0, 0, 0);
  if (spec.massKg > 0) shape->calculateLocalInertia(btScalar(spec.massKg), inertia);
  btRigidBody* body = addBody(shape, spec.massKg, inertia, bt(spec.shape.pose), spec.material);
  if (spec.massKg > 0) objects.push_back(body);
}

PhysicsWorld::PhysicsWorld(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PhysicsWorld::~PhysicsWorld() = default;

Result<std::unique_ptr<PhysicsWorld>> PhysicsWorld::create(const Scene& scene) {
  if (scene.tool.shapes.empty()) return fail(ErrorCode::InvalidArgument, scene.file + ": the tool has no shapes");
  auto impl = std::make_unique<Impl>();
  impl->world.setGravity(bt(scene.gravity));
  impl->world.getSolverInfo().m_numIterations = 20;
  impl->buildTool(scene.tool);
  for (const BodySpec& b : scene.real) impl->addBody(b);
  for (const BodySpec& b : scene.objects) impl->addBody(b);
  return std::unique_ptr<PhysicsWorld>(new PhysicsWorld(std::move(impl)));
}

void PhysicsWorld::placeTool(const Eigen::Isometry3d& T_board_tool) {
  btRigidBody* tool = impl_->tool;
  tool->setWorldTransform(bt(T_board_tool) * impl_->T_body_tool.inverse());
  tool->setLinearVelocity(btVector3(0, 0, 0));
  tool->setAngularVelocity(btVector3(0, 0, 0));
  tool->clearForces();
}

void PhysicsWorld::step(double dt, const Eigen::Vector3d& force, const Eigen::Vector3d& torque) {
  btRigidBody* tool = impl_->tool;
  const btTransform& T = tool->getWorldTransform();
  const btVector3 lever = T.getBasis() * impl_->T_body_tool.getOrigin();  // COM -> coupling point
  tool->applyForce(bt(force), lever);
  tool->applyTorque(bt(torque));
  impl_->world.stepSimulation(btScalar(dt), 0);  // one step of exactly dt
}

BodyState PhysicsWorld::tool() const {
  const btRigidBody* tool = impl_->tool;
  const btTransform& T = tool->getWorldTransform();
  const btVector3 lever = T.getBasis() * impl_->T_body_tool.getOrigin();
  BodyState s;
  s.pose = eig(T * impl_->T_body_tool);
  s.angularVelocity = eig(tool->getAngularVelocity());
  s.velocity = eig(tool->getLinearVelocity() + tool->getAngularVelocity().cross(lever));
  return s;
}

double PhysicsWorld::toolMassKg() const { return impl_->toolMass; }

Eigen::Matrix3d PhysicsWorld::toolInertiaWorld() const {
  const btMatrix3x3& inv = impl_->tool->getInvInertiaTensorWorld();
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = inv[r][c];
  return m.inverse();
}

PhysicsWorld::Penetration PhysicsWorld::toolPenetration() const {
  Penetration deepest;
  btCollisionDispatcher& d = impl_->dispatcher;
  for (int i = 0; i < d.getNumManifolds(); ++i) {
    const btPersistentManifold* m = d.getManifoldByIndexInternal(i);
    if (m->getBody0() != impl_->tool && m->getBody1() != impl_->tool) continue;
    const btCollisionObject* other = m->getBody0() == impl_->tool ? m->getBody1() : m->getBody0();
    double& into = other->isStaticObject() ? deepest.intoRealM : deepest.intoObjectsM;
    for (int j = 0; j < m->getNumContacts(); ++j) into = std::max(into, -double(m->getContactPoint(j).getDistance()));
  }
  return deepest;
}

int PhysicsWorld::objectCount() const { return static_cast<int>(impl_->objects.size()); }

Eigen::Isometry3d PhysicsWorld::objectPose(int index) const {
  return eig(impl_->objects[static_cast<std::size_t>(index)]->getWorldTransform());
}

}  // namespace imp::haptics
