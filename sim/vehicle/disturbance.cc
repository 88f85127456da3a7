#include "sim/vehicle/disturbance.h"

#include <cmath>
#include <stdexcept>

namespace vodoe::sim {

void DisturbanceOptions::Validate() const {
  if (!(gust_std >= 0.0) || !(actuator_noise >= 0.0) || !(gyro_noise >= 0.0)) {
    throw std::invalid_argument("The disturbance levels gust_std, actuator_noise and gyro_noise must not be negative.");
  }
  if (!(gust_time_constant > 0.0) || !(actuator_time_constant > 0.0)) {
    throw std::invalid_argument("The disturbance time constants must be positive.");
  }
}

Disturbance::Disturbance(const DisturbanceOptions& options, const StreamKey& key, const StreamKey& gyro_key)
    : options_(options), rng_(key), gyro_rng_(gyro_key) {
  options_.Validate();
  // Start the Gauss-Markov processes in their stationary distribution.
  for (int i = 0; i < 3; ++i) gust_[i] = options_.gust_std * rng_.Normal();
  for (int i = 0; i < 4; ++i) actuator_[i] = options_.actuator_noise * rng_.Normal();
}

void Disturbance::Advance(double dt) {
  if (dt != dt_) {
    dt_ = dt;
    phi_gust_ = std::exp(-dt / options_.gust_time_constant);
    phi_act_ = std::exp(-dt / options_.actuator_time_constant);
    sigma_gust_ = options_.gust_std * std::sqrt(1.0 - phi_gust_ * phi_gust_);
    sigma_act_ = options_.actuator_noise * std::sqrt(1.0 - phi_act_ * phi_act_);
  }
  for (int i = 0; i < 3; ++i) gust_[i] = phi_gust_ * gust_[i] + sigma_gust_ * rng_.Normal();
  for (int i = 0; i < 4; ++i) actuator_[i] = phi_act_ * actuator_[i] + sigma_act_ * rng_.Normal();
  if (options_.gyro_noise > 0.0) {
    for (int i = 0; i < 3; ++i) gyro_[i] = options_.gyro_noise * gyro_rng_.Normal();
  }
}

}  // namespace vodoe::sim
