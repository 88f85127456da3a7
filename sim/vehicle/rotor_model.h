// The four rotors of a quadrotor: first-order lag of each rotor speed towards its command,
// saturation, thrust k_f ω² and reaction torque, and the body wrench they produce together.
//
//   RotorModel rotors(params);
//   rotors.Command(thrust_per_rotor);          // N each, from the mixer
//   rotors.Advance(dt);                        // exact discretisation of the lag
//   BodyWrench w = rotors.Wrench(noise);       // total thrust (body z) and body torque
#pragma once

#include <array>

#include <Eigen/Core>

#include "sim/vehicle/quadrotor_params.h"

namespace vodoe::sim {

struct BodyWrench {
  double thrust = 0.0;                           // N along body z
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  // N·m, body frame
};

class RotorModel {
 public:
  explicit RotorModel(const QuadrotorParams& params);

  // The rotor-speed commands that would give these thrusts (clamped to the speed limits).
  void Command(const Eigen::Vector4d& thrusts);
  // Moves each rotor speed towards its command: ω ← ω_c + (ω − ω_c)·exp(−dt/τ).
  void Advance(double dt);
  // The wrench of the current speeds; `thrust_scale` multiplies each rotor's thrust and torque
  // (1 + actuator noise).
  BodyWrench Wrench(const Eigen::Vector4d& thrust_scale = Eigen::Vector4d::Ones()) const;
  // Sets all speeds (and commands) at once, e.g. to hover.
  void SetSpeeds(const Eigen::Vector4d& omega);
  const Eigen::Vector4d& Speeds() const { return omega_; }

  // The body-frame rotor positions and spin signs (+1 counter-clockwise) of the X layout.
  static Eigen::Vector2d RotorPosition(int i, double arm_length);
  static double SpinSign(int i);

 private:
  QuadrotorParams params_;
  Eigen::Vector4d omega_ = Eigen::Vector4d::Zero();
  Eigen::Vector4d omega_cmd_ = Eigen::Vector4d::Zero();
  std::array<Eigen::Vector2d, 4> positions_;  // RotorPosition(i, arm_length), once
  double lag_dt_ = -1.0;
  double lag_decay_ = 0.0;
};

}  // namespace vodoe::sim
