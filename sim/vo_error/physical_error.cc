#include "sim/vo_error/physical_error.h"

#include <cmath>
#include <stdexcept>

namespace vodoe::sim {

void PhysicalErrorOptions::Validate() const {
  if (!(distance_drift >= 0.0) || !(yaw_drift >= 0.0) || !(depth_coefficient >= 0.0)) {
    throw std::invalid_argument("The physical VO error settings distance_drift, yaw_drift and depth_coefficient "
                                "must not be negative.");
  }
}

PhysicalErrorGenerator::PhysicalErrorGenerator(const PhysicalErrorOptions& options, const StreamKey& key)
    : options_(options), rng_(key) {
  options_.Validate();
}

Eigen::Vector3d PhysicalErrorGenerator::Next(const Eigen::Vector3d& p, double yaw) {
  if (!first_) {
    const double ds = (p - last_position_).norm();
    const double dpsi = std::abs(yaw - last_yaw_);
    for (int i = 0; i < 3; ++i) {
      const double a = rng_.Normal(), b = rng_.Normal();
      drift_[i] += options_.distance_drift * std::sqrt(ds) * a + options_.yaw_drift * std::sqrt(dpsi) * b;
    }
  }
  first_ = false;
  last_position_ = p;
  last_yaw_ = yaw;
  const double h = std::max(p.z(), 0.0);
  Eigen::Vector3d e = drift_;
  e.z() += options_.depth_coefficient * h * h * rng_.Normal();
  return e;
}

}  // namespace vodoe::sim
