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
};

enum class Surface { kNone, kFloor, kWall, kCeiling };

struct ContactReport {
  bool touching = false;
  Surface surface = Surface::kNone;
  double normal_speed = 0.0;  // m/s, speed of the CG towards the surface at contact
};

class BulletQuadrotor {
 public:
  BulletQuadrotor(const QuadrotorParams& params, const ArenaOptions& arena);
  ~BulletQuadrotor();
  BulletQuadrotor(const BulletQuadrotor&) = delete;
  BulletQuadrotor& operator=(const BulletQuadrotor&) = delete;

  // Applies the body wrench of the rotors plus drag −D (v − wind) and advances by dt.
  void Step(const BodyWrench& wrench, const Eigen::Vector3d& wind_velocity, double dt);
  const RigidBodyState& State() const { return state_; }
  const ContactReport& LastContact() const { return contact_; }
  // Height of the CG above the floor when resting on it, m.
  double RestHeight() const { return rest_height_; }

 private:
  struct BulletObjects;
  void ReadState();
  void ReadContacts();

  QuadrotorParams params_;
  ArenaOptions arena_;
  std::unique_ptr<BulletObjects> bt_;
  RigidBodyState state_;
  ContactReport contact_;
  Eigen::Vector3d velocity_before_step_ = Eigen::Vector3d::Zero();
  double rest_height_ = 0.0;
};

}  // namespace vodoe::sim
