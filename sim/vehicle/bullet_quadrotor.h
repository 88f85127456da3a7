// The quadrotor's rigid body in a Bullet (double precision) world: one box with the vehicle's
// mass and inertia (gyroscopic term on), gravity, a floor, four walls and a ceiling. Each step
// applies the rotor wrench and the linear drag against the air, advances the world by a fixed
// step and reports any contact with a wall, the ceiling or the floor.
//
//   BulletQuadrotor body(params, arena);
//   body.Step(wrench, wind_velocity, 0.002);
//   const RigidBodyState& s = body.State();        // position of the CG relative to take-off
//   if (body.LastContact().touching) ...            // which surface, how fast
//
// Positions are of the centre of gravity relative to its rest position at take-off (on the
// floor at the origin), so the vehicle rests at (0, 0, 0) and flies at the reference height.
// The class allocates nothing per step; it owns its Bullet objects and is not copyable.
//
// Collision tests only near a surface. While the box's bounding sphere is more than
// kFreeFlightGap plus two steps of travel from every slab, no contact can arise in the step, and
// Step() advances the body with Bullet's own free-body update instead of the whole world
// pipeline (broadphase AABB update, pair cache, island manager, contact solver set-up): the
// same calls the world makes for a body without contacts — gravity, the solver's velocity update
// v += F/m·dt, ω += I⁻¹τ·dt + btRigidBody::computeGyroscopicImpulseImplicit_Body, then
// btRigidBody::predictIntegratedTransform / proceedToTransform — in the same order, so the
// trajectory is bit-identical to stepping the world every step (tests/sim/flight_simulator_test.cc
// checks it on a whole flight; CollisionMode::kEveryStep is that reference). Near a surface
// (take-off, landing, a wall) the world steps as before.
#pragma once

#include <memory>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sim/vehicle/arena.h"
#include "sim/vehicle/quadrotor_params.h"
#include "sim/vehicle/rotor_model.h"

class btDiscreteDynamicsWorld;
class btRigidBody;

namespace vodoe::sim {

struct RigidBodyState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();          // m, CG relative to its rest point
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // body → world
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();          // m/s, world frame
  Eigen::Vector3d body_rates = Eigen::Vector3d::Zero();        // rad/s, body frame
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();      // body → world, Bullet's basis
};

enum class Surface { kNone, kFloor, kWall, kCeiling };

// When Step() runs Bullet's collision pipeline.
enum class CollisionMode {
  kNearSurfaces,  // only within kFreeFlightGap of a slab (the default; same results, ~3× less work)
  kEveryStep,     // every step, as a plain Bullet world does (the reference for tests)
};

struct ContactReport {
  bool touching = false;
  Surface surface = Surface::kNone;
  double normal_speed = 0.0;  // m/s, speed of the CG towards the surface at contact
};

class BulletQuadrotor {
 public:
  // Clearance of the bounding sphere from every slab beyond which a step skips the collision
  // pipeline, m: far above Bullet's contact breaking threshold (0.02 m) and broadphase margin
  // (0.05 m), so that no contact point exists when the pipeline is skipped.
  static constexpr double kFreeFlightGap = 0.1;

  BulletQuadrotor(const QuadrotorParams& params, const ArenaOptions& arena,
                  CollisionMode mode = CollisionMode::kNearSurfaces);
  ~BulletQuadrotor();
  BulletQuadrotor(const BulletQuadrotor&) = delete;
  BulletQuadrotor& operator=(const BulletQuadrotor&) = delete;

  // Applies the body wrench of the rotors plus drag −D (v − wind) and advances by dt.
  void Step(const BodyWrench& wrench, const Eigen::Vector3d& wind_velocity, double dt);
  const RigidBodyState& State() const { return state_; }
  const ContactReport& LastContact() const { return contact_; }
  // Height of the CG above the floor when resting on it, m.
  double RestHeight() const { return rest_height_; }
  // Steps taken through Bullet's whole collision pipeline (for the bench and tests).
  long long CollisionSteps() const { return collision_steps_; }

 private:
  struct BulletObjects;
  void ReadState();
  void ReadContacts();
  bool NearSurface(double dt) const;
  void FreeFlightStep(double dt);

  QuadrotorParams params_;
  ArenaOptions arena_;
  std::unique_ptr<BulletObjects> bt_;
  RigidBodyState state_;
  ContactReport contact_;
  Eigen::Vector3d velocity_before_step_ = Eigen::Vector3d::Zero();
  double rest_height_ = 0.0;
  CollisionMode mode_ = CollisionMode::kNearSurfaces;
  double bounding_radius_ = 0.0;  // m, half the box's diagonal
  long long collision_steps_ = 0;
};

}  // namespace vodoe::sim
