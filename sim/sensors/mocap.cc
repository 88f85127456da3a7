#include "sim/sensors/mocap.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace vodoe::sim {

void MocapOptions::Validate() const {
  if (!(rate > 0.0) || !std::isfinite(rate)) {
    std::ostringstream msg;
    msg << "The motion-capture rate " << rate << " Hz must be positive.";
    throw std::invalid_argument(msg.str());
  }
  if (!(position_noise >= 0.0) || !(attitude_noise >= 0.0)) {
    throw std::invalid_argument("The motion-capture noise levels must not be negative.");
  }
}

MocapSensor::MocapSensor(const MocapOptions& options, const StreamKey& key) : options_(options), rng_(key) {
  options_.Validate();
}

MocapSample MocapSensor::Measure(double t, const Eigen::Vector3d& position, const Eigen::Quaterniond& attitude) {
  MocapSample s;
  s.t = t;
  const Eigen::Vector3d dp(rng_.Normal(), rng_.Normal(), rng_.Normal());
  const Eigen::Vector3d dr(rng_.Normal(), rng_.Normal(), rng_.Normal());
  s.position = position + options_.position_noise * dp;
  const Eigen::Vector3d rot = options_.attitude_noise * dr;
  const double angle = rot.norm();
  const Eigen::Quaterniond dq = angle > 0.0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, rot / angle))
                                            : Eigen::Quaterniond::Identity();
  s.attitude = (attitude * dq).normalized();
  return s;
}

}  // namespace vodoe::sim
