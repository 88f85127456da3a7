// The geometric tracking controller on SE(3) of Lee, Leok & McClamroch (2010), "Geometric
// tracking control of a quadrotor UAV on SE(3)", CDC, eq. 15–20: a position/velocity loop that
// computes the desired thrust vector, and an attitude/rate loop on the rotation group that
// computes the body torque, with the reference's acceleration and jerk as feed-forward
// (desired body rates by differential flatness). Chosen over a cascaded PID because it has no
// Euler-angle singularities and few gains, each with a clear bandwidth meaning.
//
//   GeometricController ctl(params, {});
//   ControlOutput u = ctl.Compute(reference, estimate);   // thrust (N) and body torque (N·m)
//
// Departure from the paper: the angular-acceleration feed-forward (Ω̇_d) is omitted; the
// references here are minimum-jerk and slow enough that its effect is below a millimetre.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sim/trajectory/reference_state.h"
#include "sim/vehicle/quadrotor_params.h"

namespace vodoe::sim {

// What the controller knows of the vehicle (from motion capture and the rate gyro).
struct VehicleEstimate {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();
  Eigen::Vector3d body_rates = Eigen::Vector3d::Zero();
};

struct ControlOutput {
  double thrust = 0.0;                           // N along body z
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  // N·m, body frame
};

struct GeometricControllerOptions {
  // Natural frequency of the position loop, rad/s: k_x = m ω², k_v = 2 ζ m ω. Higher tracks
  // tighter but amplifies motion-capture noise and needs a faster attitude loop.
  double position_bandwidth = 3.0;
  double position_damping = 1.0;
  // Natural frequency of the attitude loop, rad/s (k_R = J ω², k_Ω = 2 ζ J ω); keep it below
  // 1/motor_time_constant (33 rad/s for ROG-1). Stiffer attitude rejects actuator noise better,
  // which keeps the velocity heading within a few degrees of the yaw at 0.2 m/s.
  double attitude_bandwidth = 18.0;
  double attitude_damping = 0.9;
  // Largest tilt of the commanded thrust vector from vertical, rad.
  double max_tilt = 0.6;

  void Validate() const;
};

class GeometricController {
 public:
  GeometricController(const QuadrotorParams& params, const GeometricControllerOptions& options);
  ControlOutput Compute(const ReferenceState& reference, const VehicleEstimate& estimate) const;

 private:
  QuadrotorParams params_;
  GeometricControllerOptions options_;
  double kx_, kv_;
  Eigen::Vector3d kr_, kw_;
  double tan_max_tilt_;  // tan(options.max_tilt), once
};

}  // namespace vodoe::sim
