#include "sim/vehicle/bullet_quadrotor.h"

#include <array>

#include <btBulletDynamicsCommon.h>

namespace vodoe::sim {

namespace {
constexpr int kFloorIndex = 1, kWallIndex = 2, kCeilingIndex = 3;
// Contacts deeper than this (m) count as touching; Bullet reports small positive distances
// inside its collision margin too.
constexpr double kContactDistance = 1e-3;

btVector3 ToBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d ToEigen(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

// One body and six slabs make at most six contact manifolds and collision algorithms: pools of
// a few dozen instead of Bullet's default 4 096 each (megabytes allocated and zeroed per flight).
btDefaultCollisionConstructionInfo SmallPools() {
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = 32;
  info.m_defaultMaxCollisionAlgorithmPoolSize = 32;
  return info;
}

}  // namespace

struct BulletQuadrotor::BulletObjects {
  btDefaultCollisionConfiguration config{SmallPools()};
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  btBoxShape box{btVector3(0.5, 0.5, 0.5)};
  std::array<std::unique_ptr<btBoxShape>, 6> slab_shapes;
  std::array<std::unique_ptr<btCollisionObject>, 6> slabs;
  std::unique_ptr<btDefaultMotionState> motion;
  std::unique_ptr<btRigidBody> body;
};

BulletQuadrotor::BulletQuadrotor(const QuadrotorParams& params, const ArenaOptions& arena, CollisionMode mode)
    : params_(params), arena_(arena), bt_(std::make_unique<BulletObjects>()), mode_(mode) {
  params_.Validate();
  arena_.Validate();
  bounding_radius_ = 0.5 * params_.size.norm();
  BulletObjects& b = *bt_;
  b.world.setGravity(btVector3(0, 0, -params_.gravity));
  // Only the vehicle moves: do not recompute the bounding boxes of the static slabs every step.
  b.world.setForceUpdateAllAabbs(false);
  b.box = btBoxShape(ToBt(params_.size * 0.5));
  b.box.setMargin(0.0);
  rest_height_ = params_.size.z() * 0.5;
  // The floor, the walls and the ceiling are static slabs 1 m thick just outside the arena box;
  // finite boxes (rather than infinite planes) let the broadphase skip them while the vehicle is
  // far away, so the narrowphase runs only near a surface.
  const Eigen::Vector3d lo = arena_.min_corner, hi = arena_.max_corner;
  const Eigen::Vector3d mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
  constexpr double kSlab = 1.0;
  const Eigen::Vector3d big = half + Eigen::Vector3d::Constant(kSlab);
  for (int i = 0; i < 6; ++i) {
    const int axis = i / 2;
    const double side = (i % 2 == 0) ? -1.0 : 1.0;
    Eigen::Vector3d extents = big;
    extents[axis] = 0.5 * kSlab;
    Eigen::Vector3d centre = mid;
    centre[axis] += side * (half[axis] + 0.5 * kSlab);
    b.slab_shapes[i] = std::make_unique<btBoxShape>(ToBt(extents));
    b.slab_shapes[i]->setMargin(0.0);
    b.slabs[i] = std::make_unique<btCollisionObject>();
    b.slabs[i]->setCollisionShape(b.slab_shapes[i].get());
    btTransform tf;
    tf.setIdentity();
    tf.setOrigin(ToBt(centre));
    b.slabs[i]->setWorldTransform(tf);
    b.slabs[i]->setUserIndex(axis == 2 ? (side < 0 ? kFloorIndex : kCeilingIndex) : kWallIndex);
    b.slabs[i]->setFriction(0.8);
    b.world.addCollisionObject(b.slabs[i].get());
  }
  btTransform start;
  start.setIdentity();
  start.setOrigin(btVector3(0, 0, lo.z() + rest_height_));
  b.motion = std::make_unique<btDefaultMotionState>(start);
  btRigidBody::btRigidBodyConstructionInfo info(params_.mass, b.motion.get(), &b.box, ToBt(params_.inertia));
  info.m_linearDamping = 0.0;
  info.m_angularDamping = 0.0;
  info.m_friction = 0.8;
  info.m_restitution = 0.0;
  b.body = std::make_unique<btRigidBody>(info);
  b.body->setActivationState(DISABLE_DEACTIVATION);
  b.body->setFlags(b.body->getFlags() | BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY);
  b.body->setSleepingThresholds(0.0, 0.0);
  b.world.addRigidBody(b.body.get());
  ReadState();
}

BulletQuadrotor::~BulletQuadrotor() {
  if (bt_) {
    bt_->world.removeRigidBody(bt_->body.get());
    for (auto& p : bt_->slabs) bt_->world.removeCollisionObject(p.get());
  }
}

void BulletQuadrotor::Step(const BodyWrench& wrench, const Eigen::Vector3d& wind, double dt) {
  btRigidBody& body = *bt_->body;
  const Eigen::Matrix3d& r = state_.rotation;
  const Eigen::Vector3d thrust = r.col(2) * wrench.thrust;
  const Eigen::Vector3d drag = -params_.linear_drag.cwiseProduct(state_.velocity - wind);
  body.applyCentralForce(ToBt(thrust + drag));
  body.applyTorque(ToBt(r * wrench.torque));
  velocity_before_step_ = state_.velocity;
  if (mode_ == CollisionMode::kEveryStep || NearSurface(dt)) {
    ++collision_steps_;
    bt_->world.stepSimulation(dt, 0);
    ReadState();
    ReadContacts();
  } else {
    FreeFlightStep(dt);
    ReadState();
    contact_ = ContactReport{};
  }
}

bool BulletQuadrotor::NearSurface(double dt) const {
  // The CG of the body in Bullet's frame (the state is relative to the rest point).
  const Eigen::Vector3d p = state_.position + Eigen::Vector3d(0.0, 0.0, arena_.min_corner.z() + rest_height_);
  const double reach = bounding_radius_ + kFreeFlightGap + 2.0 * dt * state_.velocity.norm();
  for (int i = 0; i < 3; ++i) {
    if (p[i] - arena_.min_corner[i] < reach || arena_.max_corner[i] - p[i] < reach) return true;
  }
  return false;
}

void BulletQuadrotor::FreeFlightStep(double dt) {
  // btDiscreteDynamicsWorld::stepSimulation(dt, 0) for one active body with no contact and no
  // constraint, call for call (Bullet 3.24): applyGravity; predictUnconstraintMotion's damping
  // (a factor pow(1 − 0, dt) = 1 here: the body has no damping) and interpolation transform
  // (set again by proceedToTransform); no CCD (motion threshold 0); the sequential-impulse
  // solver's initSolverBody + convertBodies (external impulses and the implicit gyroscopic
  // term) and writeBackBodies (velocity + external impulse; no deltas, no split-impulse push
  // without contacts); integrateTransforms; clearForces. The motion state is not synchronised
  // (nothing reads it).
  btRigidBody& body = *bt_->body;
  body.applyGravity();
  const btVector3 force_impulse = body.getTotalForce() * body.getInvMass() * dt;
  btVector3 torque_impulse = body.getTotalTorque() * body.getInvInertiaTensorWorld() * dt;
  torque_impulse += body.computeGyroscopicImpulseImplicit_Body(dt);
  body.setLinearVelocity(body.getLinearVelocity() + force_impulse);
  body.setAngularVelocity(body.getAngularVelocity() + torque_impulse);
  btTransform predicted;
  body.predictIntegratedTransform(dt, predicted);
  body.proceedToTransform(predicted);
  body.clearForces();
}

void BulletQuadrotor::ReadState() {
  const btRigidBody& body = *bt_->body;
  const btTransform& tf = body.getWorldTransform();
  const btQuaternion q = tf.getRotation();
  state_.attitude = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized();
  // The basis Bullet integrates (set from a unit quaternion by integrateTransform).
  const btMatrix3x3& basis = tf.getBasis();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) state_.rotation(i, j) = basis[i][j];
  }
  state_.position = ToEigen(tf.getOrigin());
  state_.position.z() -= arena_.min_corner.z() + rest_height_;
  state_.velocity = ToEigen(body.getLinearVelocity());
  state_.body_rates = state_.rotation.transpose() * ToEigen(body.getAngularVelocity());
}

void BulletQuadrotor::ReadContacts() {
  contact_ = ContactReport{};
  btCollisionDispatcher& d = bt_->dispatcher;
  for (int m = 0; m < d.getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = d.getManifoldByIndexInternal(m);
    const btCollisionObject* a = manifold->getBody0();
    const btCollisionObject* b = manifold->getBody1();
    const btCollisionObject* other = (a == bt_->body.get()) ? b : a;
    for (int c = 0; c < manifold->getNumContacts(); ++c) {
      const btManifoldPoint& pt = manifold->getContactPoint(c);
      if (pt.getDistance() > kContactDistance) continue;
      const int index = other->getUserIndex();
      const Surface s = index == kFloorIndex ? Surface::kFloor
                        : index == kCeilingIndex ? Surface::kCeiling : Surface::kWall;
      // Prefer reporting a wall or ceiling over the floor.
      if (!contact_.touching || contact_.surface == Surface::kFloor) {
        contact_.touching = true;
        contact_.surface = s;
        // m_normalWorldOnB points from B towards A: the surface's outward normal when A is the body.
        const btVector3 n = (a == bt_->body.get()) ? pt.m_normalWorldOnB : -pt.m_normalWorldOnB;
        contact_.normal_speed = -ToEigen(n).dot(velocity_before_step_);
      }
    }
  }
}

}  // namespace vodoe::sim
