// The vehicle estimate the controller flies on: position and attitude from the latest
// motion-capture sample, velocity from a per-axis α-β tracking filter on the motion-capture
// positions (extrapolated between samples), body rates from the rate gyro.
//
//   MocapStateEstimator est({});
//   est.Update(mocap_sample);                 // at the motion-capture rate
//   VehicleEstimate e = est.Estimate(t, gyro_rates);
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sim/control/geometric_controller.h"

namespace vodoe::sim {

struct MocapStateEstimatorOptions {
  // α-β gains per motion-capture sample: α weighs the position innovation, β the velocity one.
  // The defaults give ≈ 5 mm/s velocity noise at 0.2 mm position noise and 240 Hz.
  double alpha = 0.3;
  double beta = 0.05;
};

class MocapStateEstimator {
 public:
  explicit MocapStateEstimator(const MocapStateEstimatorOptions& options);
  void Update(double t, const Eigen::Vector3d& position, const Eigen::Quaterniond& attitude);
  VehicleEstimate Estimate(double t, const Eigen::Vector3d& gyro_rates) const;

 private:
  MocapStateEstimatorOptions options_;
  bool initialised_ = false;
  double t_ = 0.0;
  Eigen::Vector3d position_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude_ = Eigen::Quaterniond::Identity();
};

}  // namespace vodoe::sim
