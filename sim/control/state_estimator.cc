#include "sim/control/state_estimator.h"

namespace vodoe::sim {

MocapStateEstimator::MocapStateEstimator(const MocapStateEstimatorOptions& options) : options_(options) {}

void MocapStateEstimator::Update(double t, const Eigen::Vector3d& position, const Eigen::Quaterniond& attitude) {
  attitude_ = attitude;
  if (!initialised_) {
    initialised_ = true;
    t_ = t;
    position_ = position;
    velocity_.setZero();
    return;
  }
  const double dt = t - t_;
  t_ = t;
  if (dt <= 0.0) return;
  const Eigen::Vector3d predicted = position_ + velocity_ * dt;
  const Eigen::Vector3d innovation = position - predicted;
  position_ = predicted + options_.alpha * innovation;
  velocity_ += (options_.beta / dt) * innovation;
}

VehicleEstimate MocapStateEstimator::Estimate(double t, const Eigen::Vector3d& gyro_rates) const {
  VehicleEstimate e;
  e.position = position_ + velocity_ * (t - t_);
  e.velocity = velocity_;
  e.attitude = attitude_;
  e.body_rates = gyro_rates;
  return e;
}

}  // namespace vodoe::sim
