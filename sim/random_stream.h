// A counter-based random stream (Random123 Philox4x64-10) keyed by (seed, design point,
// replicate, stream), so that every flight of a campaign draws the same numbers whatever the
// thread count, rank count or order in which flights are run.
//
//   RandomStream rng({.seed = 1, .design_point = 3, .replicate = 0, .stream = kVoErrorStream});
//   double w = rng.Normal();          // N(0, 1)
//   double u = rng.Uniform();         // [0, 1)
//
// The n-th draw of a stream depends only on its key and n: a stream is a pure function of its
// counter, never of a shared state, and copying a stream copies its position.
#pragma once

#include <array>
#include <cstdint>

#include <Random123/philox.h>

namespace vodoe::sim {

// Which consumer a stream feeds; distinct values give independent streams for one flight.
enum class StreamId : std::uint32_t {
  kRunOrder = 0,        // randomised run order of a design (doe)
  kVoError = 1,         // the synthetic VO error processes
  kInnovation = 2,      // innovation sequence of the state-space error model
  kMocapNoise = 3,      // motion-capture measurement noise
  kDisturbance = 4,     // wind, gusts and actuator noise
  kTimestampJitter = 5, // VO timestamp jitter
  kPhysicalError = 6,   // the physically-motivated VO error model (sim/vo_error/physical_error.h)
  kGyroNoise = 7,       // rate-gyro noise seen by the flight controller
  kUser = 100,          // first id free for extensions
};

struct StreamKey {
  std::uint64_t seed = 0;
  std::uint32_t design_point = 0;
  std::uint32_t replicate = 0;
  StreamId stream = StreamId::kUser;
  std::uint32_t substream = 0;  // e.g. the axis, or the noise term
};

class RandomStream {
 public:
  explicit RandomStream(const StreamKey& key);

  // The next 64 uniformly distributed bits.
  std::uint64_t NextU64();
  // Uniform on [0, 1) with 53 random bits.
  double Uniform();
  // Uniform on (0, 1): never 0, for logarithms.
  double UniformOpen();
  // Standard normal, by the Box–Muller transform (both variates are used).
  double Normal();
  // Uniform integer in [0, n), without modulo bias (rejection sampling); n > 0.
  std::uint64_t UniformIndex(std::uint64_t n);

 private:
  using Philox = r123::Philox4x64;
  void Refill();

  Philox::key_type key_{};
  Philox::ctr_type counter_{};
  Philox::ctr_type block_{};
  int next_word_ = 4;  // index of the next unused word of block_
  bool has_spare_normal_ = false;
  double spare_normal_ = 0.0;
};

}  // namespace vodoe::sim
