// The control allocation of an X quadrotor: total thrust and body torque → four rotor thrusts,
// by the inverse of the 4 × 4 allocation matrix of sim/vehicle/rotor_model.h, with
// saturation handled by giving up yaw torque first, then clamping each rotor.
//
//   Mixer mixer(params);
//   Eigen::Vector4d f = mixer.Allocate(thrust, torque);   // N per rotor, in [f_min, f_max]
#pragma once

#include <Eigen/Core>

#include "sim/vehicle/quadrotor_params.h"

namespace vodoe::sim {

class Mixer {
 public:
  explicit Mixer(const QuadrotorParams& params);
  Eigen::Vector4d Allocate(double thrust, const Eigen::Vector3d& torque) const;
  // The allocation matrix: [thrust; torque] = M · f.
  const Eigen::Matrix4d& Matrix() const { return allocation_; }

 private:
  Eigen::Matrix4d allocation_;
  Eigen::Matrix4d inverse_;
  double f_min_, f_max_;
};

}  // namespace vodoe::sim
