// The reference a flight controller tracks at one instant: position and its first three
// derivatives (needed by the differential-flatness feed-forward), yaw and yaw rate.
#pragma once

#include <Eigen/Core>

namespace vodoe::sim {

struct ReferenceState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      // m, world frame (x East, y North, z Up)
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      // m/s
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  // m/s²
  Eigen::Vector3d jerk = Eigen::Vector3d::Zero();          // m/s³
  double yaw = 0.0;       // rad, unwrapped (continuous over the whole flight)
  double yaw_rate = 0.0;  // rad/s
};

}  // namespace vodoe::sim
