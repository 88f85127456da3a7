#include "sim/vehicle/rotor_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace vodoe::sim {

RotorModel::RotorModel(const QuadrotorParams& params) : params_(params) {
  for (int i = 0; i < 4; ++i) positions_[i] = RotorPosition(i, params_.arm_length);
}

Eigen::Vector2d RotorModel::RotorPosition(int i, double arm_length) {
  const double phi = std::numbers::pi / 4.0 + i * std::numbers::pi / 2.0;
  return arm_length * Eigen::Vector2d(std::cos(phi), std::sin(phi));
}

double RotorModel::SpinSign(int i) { return (i % 2 == 0) ? 1.0 : -1.0; }

void RotorModel::Command(const Eigen::Vector4d& thrusts) {
  for (int i = 0; i < 4; ++i) {
    const double w = std::sqrt(std::max(thrusts[i], 0.0) / params_.thrust_coefficient);
    omega_cmd_[i] = std::clamp(w, params_.omega_min, params_.omega_max);
  }
}

void RotorModel::Advance(double dt) {
  if (dt != lag_dt_) {
    lag_dt_ = dt;
    lag_decay_ = std::exp(-dt / params_.motor_time_constant);
  }
  omega_ = omega_cmd_ + (omega_ - omega_cmd_) * lag_decay_;
}

void RotorModel::SetSpeeds(const Eigen::Vector4d& omega) {
  omega_ = omega.cwiseMax(params_.omega_min).cwiseMin(params_.omega_max);
  omega_cmd_ = omega_;
}

BodyWrench RotorModel::Wrench(const Eigen::Vector4d& thrust_scale) const {
  BodyWrench w;
  for (int i = 0; i < 4; ++i) {
    const double w2 = omega_[i] * omega_[i] * thrust_scale[i];
    const double f = params_.thrust_coefficient * w2;
    const Eigen::Vector2d& r = positions_[i];
    w.thrust += f;
    w.torque.x() += r.y() * f;
    w.torque.y() -= r.x() * f;
    // A rotor spinning counter-clockwise pushes the body clockwise.
    w.torque.z() -= SpinSign(i) * params_.drag_torque_coefficient * w2;
  }
  return w;
}

}  // namespace vodoe::sim
