#include "sim/control/mixer.h"

#include <Eigen/LU>

#include "sim/vehicle/rotor_model.h"

namespace vodoe::sim {

Mixer::Mixer(const QuadrotorParams& params)
    : f_min_(params.MinRotorThrust()), f_max_(params.MaxRotorThrust()) {
  const double c = params.drag_torque_coefficient / params.thrust_coefficient;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d r = RotorModel::RotorPosition(i, params.arm_length);
    allocation_.col(i) << 1.0, r.y(), -r.x(), -RotorModel::SpinSign(i) * c;
  }
  inverse_ = allocation_.inverse();
}

Eigen::Vector4d Mixer::Allocate(double thrust, const Eigen::Vector3d& torque) const {
  const Eigen::Vector4d roll_pitch = inverse_ * Eigen::Vector4d(thrust, torque.x(), torque.y(), 0.0);
  const Eigen::Vector4d yaw = inverse_.col(3) * torque.z();
  // Largest share s ∈ [0, 1] of the yaw torque that keeps every rotor within its limits.
  double s = 1.0;
  for (int i = 0; i < 4; ++i) {
    const double f = roll_pitch[i] + yaw[i];
    if (f > f_max_ && yaw[i] > 0.0) s = std::min(s, std::max(0.0, (f_max_ - roll_pitch[i]) / yaw[i]));
    if (f < f_min_ && yaw[i] < 0.0) s = std::min(s, std::max(0.0, (f_min_ - roll_pitch[i]) / yaw[i]));
  }
  return (roll_pitch + s * yaw).cwiseMax(f_min_).cwiseMin(f_max_);
}

}  // namespace vodoe::sim
