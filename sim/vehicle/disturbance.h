// Disturbances that make replicated flights differ as real ones do: wind (a mean plus
// first-order Gauss-Markov gusts per axis), multiplicative rotor-thrust noise (Gauss-Markov per
// rotor) and rate-gyro white noise. Each process is discretised exactly:
// x ← φ x + σ √(1 − φ²) w, φ = exp(−dt/T), so its variance stays σ² at any step.
//
//   Disturbance d(options, key_for(StreamId::kDisturbance), key_for(StreamId::kGyroNoise));
//   d.Advance(dt);
//   d.Wind(); d.ThrustScale(); d.GyroNoise();
#pragma once

#include <Eigen/Core>

#include "sim/random_stream.h"

namespace vodoe::sim {

struct DisturbanceOptions {
  Eigen::Vector3d mean_wind = Eigen::Vector3d::Zero();  // m/s, world frame (indoors: 0)
  double gust_std = 0.2;             // m/s, standard deviation of the gusts per axis; 0 = none
  double gust_time_constant = 2.0;   // s
  double actuator_noise = 0.01;      // relative standard deviation of each rotor's thrust
  double actuator_time_constant = 0.05;  // s
  double gyro_noise = 0.002;         // rad/s, white noise per axis on the controller's body rates
  void Validate() const;
};

class Disturbance {
 public:
  Disturbance(const DisturbanceOptions& options, const StreamKey& key, const StreamKey& gyro_key);
  void Advance(double dt);
  Eigen::Vector3d Wind() const { return options_.mean_wind + gust_; }
  Eigen::Vector4d ThrustScale() const { return Eigen::Vector4d::Ones() + actuator_; }
  const Eigen::Vector3d& GyroNoise() const { return gyro_; }

 private:
  DisturbanceOptions options_;
  RandomStream rng_;
  RandomStream gyro_rng_;
  Eigen::Vector3d gust_ = Eigen::Vector3d::Zero();
  Eigen::Vector4d actuator_ = Eigen::Vector4d::Zero();
  Eigen::Vector3d gyro_ = Eigen::Vector3d::Zero();
  double dt_ = -1.0, phi_gust_ = 0.0, phi_act_ = 0.0;
  double sigma_gust_ = 0.0, sigma_act_ = 0.0;  // innovation standard deviations at dt_
};

}  // namespace vodoe::sim
