// The motion-capture system (OptiTrack in the thesis, section 1.3.4): samples the true pose at
// a fixed rate with white Gaussian noise on the position (per axis) and on the attitude (a small
// random rotation), with its own random stream.
//
//   MocapSensor mocap(options, key_for(StreamId::kMocapNoise));
//   MocapSample s = mocap.Measure(t, true_position, true_attitude);
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sim/random_stream.h"

namespace vodoe::sim {

struct MocapOptions {
  double rate = 240.0;            // Hz; the controller sees this rate
  double position_noise = 2e-4;   // m, standard deviation per axis (sub-millimetre)
  double attitude_noise = 8.7e-4; // rad, standard deviation per axis of the rotation error (0.05°)
  void Validate() const;
};

struct MocapSample {
  double t = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();
};

// The unit quaternion of the rotation vector r (axis r/|r|, angle |r|), as
// Eigen::AngleAxisd(|r|, r/|r|) gives it; exact series without libm calls for |r| < 0.02 rad.
Eigen::Quaterniond RotationVectorQuaternion(const Eigen::Vector3d& r);

class MocapSensor {
 public:
  MocapSensor(const MocapOptions& options, const StreamKey& key);
  MocapSample Measure(double t, const Eigen::Vector3d& position, const Eigen::Quaterniond& attitude);

 private:
  MocapOptions options_;
  RandomStream rng_;
};

}  // namespace vodoe::sim
