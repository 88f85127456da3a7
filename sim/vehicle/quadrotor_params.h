// The physical parameters of a quadrotor in X configuration, with defaults sized for the
// thesis vehicle ROG-1 (section 1.3.1: 3.75 kg, 0.50 × 0.50 × 0.35 m, four rotors).
//
// Rotor i sits at arm_length·(cos φᵢ, sin φᵢ, 0) in the body frame, φᵢ = 45°, 135°, 225°, 315°,
// and spins alternately counter-clockwise and clockwise; it produces thrust fᵢ = k_f ωᵢ² along
// the body z-axis and a reaction torque ∓k_m ωᵢ² about it. The rotor speed follows its command
// with a first-order lag and saturates at [omega_min, omega_max].
//
// Only mass and size are given in the thesis: inertia (a uniform box), arm length, rotor
// coefficients, lag and drag are this project's estimates for a vehicle of that class.
#pragma once

#include <Eigen/Core>

namespace vodoe::sim {

struct QuadrotorParams {
  double mass = 3.75;                                   // kg (ROG-1)
  Eigen::Vector3d size{0.50, 0.50, 0.35};               // m, collision box (ROG-1)
  // Principal moments of inertia, kg·m²; default: uniform box of `mass` and `size`.
  Eigen::Vector3d inertia{0.1164, 0.1164, 0.1563};
  double arm_length = 0.25;          // m, centre to rotor axis
  double thrust_coefficient = 2.55e-5;   // k_f, N/(rad/s)²: hover at ≈ 600 rad/s
  double drag_torque_coefficient = 4.1e-7;  // k_m, N·m/(rad/s)² (k_m/k_f ≈ 0.016 m)
  double motor_time_constant = 0.03;  // s, first-order lag of the rotor speed
  double omega_min = 0.0;             // rad/s, idle
  double omega_max = 1000.0;          // rad/s: 25.5 N per rotor, thrust-to-weight 2.8
  // Linear aerodynamic drag, N per m/s of air-relative velocity, body-independent per world axis.
  Eigen::Vector3d linear_drag{0.3, 0.3, 0.5};
  double gravity = 9.81;              // m/s²

  double MaxRotorThrust() const { return thrust_coefficient * omega_max * omega_max; }
  double MinRotorThrust() const { return thrust_coefficient * omega_min * omega_min; }
  // Throws std::invalid_argument naming the parameter, its value and the rule; includes the check
  // that the four rotors can lift the vehicle.
  void Validate() const;
};

}  // namespace vodoe::sim
