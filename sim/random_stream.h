// A counter-based random stream (Random123 Philox4x64-10) keyed by (seed, design point,
// replicate, stream), so that every flight of a campaign draws the same numbers whatever the
// thread count, rank count or order in which flights are run.
//
//   RandomStream rng({.seed = 1, .design_point = 3, .replicate = 0, .stream = kVoErrorStream});
//   double w = rng.Normal();          // N(0, 1)
//   double u = rng.Uniform();         // [0, 1)
//   rng.Normals(buffer, 1024);        // 1 024 more N(0, 1), the same as 1 024 calls of Normal()
//
// The n-th 64-bit word of a stream depends only on its key and n: a stream is a pure function
// of its counter, never of a shared state, and copying a stream copies its position.
//
// Normal variates come from the 256-layer ziggurat of Marsaglia & Tsang (2000), J. Stat.
// Softw. 5(8), with the tables of sim/ziggurat_tables.h: one 64-bit word per variate in 99.3 %
// of the draws — its low 8 bits pick the layer, its high 52 bits the abscissa in (−1, 1) times
// the layer's width, disjoint bits, so layer and value are independent (the defect Doornik 2005
// found in the original 32-bit generator) — and no logarithm or trigonometry; the wedges use
// one more word and one exp, the tail beyond r = 3.654 Marsaglia's (1964) exact method with two
// logarithms. (Before 2026-12 the stream used the Box–Muller transform; every normal draw
// changed then, the uniform and integer draws did not.)
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include <Random123/philox.h>

#include "sim/ziggurat_tables.h"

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
  kSpectralError = 8,   // the spectral VO error model (sim/vo_error/spectral_error.h)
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
  std::uint64_t NextU64() {
    if (next_word_ == 4) Refill();
    return block_[next_word_++];
  }
  // Uniform on [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }
  // Uniform on (0, 1): never 0, for logarithms.
  double UniformOpen() { return (static_cast<double>(NextU64() >> 11) + 0.5) * 0x1.0p-53; }
  // Standard normal, by the ziggurat (see the header comment).
  double Normal() {
    const std::uint64_t bits = NextU64();
    const unsigned layer = static_cast<unsigned>(bits & 0xffu);
    // (k + 0.5)·2⁻⁵² for the 52 high bits k, mapped to (−1, 1): symmetric, never 0.
    const double u = (static_cast<double>(bits >> 12) + 0.5) * 0x1.0p-51 - 1.0;
    const double x = u * kZigguratX[layer];
    if (std::abs(x) < kZigguratX[layer + 1]) return x;  // inside the layer's rectangle
    return NormalOutside(layer, x);
  }
  // n standard normals into out[0 … n−1]: exactly the next n values of Normal().
  void Normals(double* out, std::size_t n);
  // Uniform integer in [0, n), without modulo bias (rejection sampling); n > 0.
  std::uint64_t UniformIndex(std::uint64_t n);

 private:
  using Philox = r123::Philox4x64;
  void Refill();
  // The rest of a draw whose point fell outside its layer's rectangle: the wedge test, the
  // tail of the base layer, or a new draw after a rejection.
  double NormalOutside(unsigned layer, double x);

  Philox::key_type key_{};
  Philox::ctr_type counter_{};
  Philox::ctr_type block_{};
  int next_word_ = 4;  // index of the next unused word of block_
};

}  // namespace vodoe::sim
