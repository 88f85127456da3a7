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

Eigen::Quaterniond RotationVectorQuaternion(const Eigen::Vector3d& rot) {
  // q = (cos(θ/2), sin(θ/2) r/θ) for θ = |r|. Below θ = 0.02 rad the Taylor series to x⁶ of
  // cos x and sin x / x at x = θ/2 (remainders below x⁸/8! < 3e-21, far under the rounding
  // of 1) give the same numbers without the libm calls; motion-capture noise is ~1e-3 rad.
  const double theta2 = rot.squaredNorm();
  if (theta2 < 4e-4) {
    const double x2 = 0.25 * theta2;
    const double c = 1.0 - x2 / 2.0 * (1.0 - x2 / 12.0 * (1.0 - x2 / 30.0));
    const double sinc = 1.0 - x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0));
    const Eigen::Vector3d v = 0.5 * sinc * rot;
    return Eigen::Quaterniond(c, v.x(), v.y(), v.z());
  }
  const double angle = std::sqrt(theta2);
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, rot / angle));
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
  s.attitude = (attitude * RotationVectorQuaternion(rot)).normalized();
  return s;
}

}  // namespace vodoe::sim
