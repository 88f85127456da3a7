// An optional physically-motivated VO error model, for testing designs against a model the
// thesis data did not produce: a drift that grows with the distance flown and with the yaw
// turned (a random walk in path length and in |yaw| rather than in time: VO accumulates error
// per frame of motion), plus a stereo depth error on z whose standard deviation grows with the
// square of the height above the floor (stereo depth error ∝ depth² / (baseline · focal)).
//
//   PhysicalErrorGenerator gen(options, key);
//   Eigen::Vector3d e = gen.Next(true_position, yaw);   // one VO sample
//
// Increments per sample j: d_j = d_{j−1} + σ_s √Δs_j ξ + σ_ψ √|Δψ_j| ζ (per axis), depth
// noise σ_z = c_z h² on z.
#pragma once

#include <Eigen/Core>

#include "sim/random_stream.h"

namespace vodoe::sim {

struct PhysicalErrorOptions {
  double distance_drift = 0.01;  // m/√m: drift standard deviation after 1 m of path, per axis
  double yaw_drift = 0.005;      // m/√rad: drift standard deviation after 1 rad of yaw turned
  double depth_coefficient = 0.002;  // 1/m: z white-noise standard deviation per m² of height
  void Validate() const;
};

class PhysicalErrorGenerator {
 public:
  PhysicalErrorGenerator(const PhysicalErrorOptions& options, const StreamKey& key);
  Eigen::Vector3d Next(const Eigen::Vector3d& position, double yaw);

 private:
  PhysicalErrorOptions options_;
  RandomStream rng_;
  bool first_ = true;
  Eigen::Vector3d last_position_ = Eigen::Vector3d::Zero();
  double last_yaw_ = 0.0;
  Eigen::Vector3d drift_ = Eigen::Vector3d::Zero();
};

}  // namespace vodoe::sim
