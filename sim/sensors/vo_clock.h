// The sample times of the visual odometry (the ZED camera's VO output, about 15 Hz, section
// 1.3.3): a nominal grid t_j = j / rate with optional Gaussian timestamp jitter, clipped to
// ±0.4 of the period so the times stay increasing. The VO error processes are generated on the
// nominal grid (their Allan variance is read at τ = m / rate); only the instant at which the
// truth is sampled moves with the jitter.
//
//   VoClock clock(options, key_for(StreamId::kTimestampJitter));
//   std::vector<double> t = clock.Times(duration);
#pragma once

#include <vector>

#include "sim/random_stream.h"

namespace vodoe::sim {

struct VoSensorOptions {
  double rate = 15.0;          // Hz (thesis: about 15)
  double jitter = 0.0;         // s, standard deviation of the timestamp jitter; 0 = none
  void Validate() const;
};

class VoClock {
 public:
  VoClock(const VoSensorOptions& options, const StreamKey& key);
  // Every sample time in [0, duration].
  std::vector<double> Times(double duration);

 private:
  VoSensorOptions options_;
  RandomStream rng_;
};

}  // namespace vodoe::sim
