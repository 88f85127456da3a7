#include "sim/random_stream.h"

#include <cmath>
#include <numbers>

namespace vodoe::sim {

RandomStream::RandomStream(const StreamKey& key) {
  key_[0] = key.seed;
  key_[1] = (static_cast<std::uint64_t>(key.design_point) << 32) | key.replicate;
  counter_[0] = 0;
  counter_[1] = 0;
  counter_[2] = static_cast<std::uint64_t>(key.stream);
  counter_[3] = key.substream;
}

void RandomStream::Refill() {
  Philox philox;
  block_ = philox(counter_, key_);
  ++counter_[0];
  next_word_ = 0;
}

std::uint64_t RandomStream::NextU64() {
  if (next_word_ == 4) Refill();
  return block_[next_word_++];
}

double RandomStream::Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }

double RandomStream::UniformOpen() {
  return (static_cast<double>(NextU64() >> 11) + 0.5) * 0x1.0p-53;
}

double RandomStream::Normal() {
  if (has_spare_normal_) {
    has_spare_normal_ = false;
    return spare_normal_;
  }
  const double radius = std::sqrt(-2.0 * std::log(UniformOpen()));
  const double angle = 2.0 * std::numbers::pi * Uniform();
  spare_normal_ = radius * std::sin(angle);
  has_spare_normal_ = true;
  return radius * std::cos(angle);
}

std::uint64_t RandomStream::UniformIndex(std::uint64_t n) {
  // Largest multiple of n that fits in 2^64, so that every residue is equally likely.
  const std::uint64_t limit = n * (UINT64_MAX / n);
  std::uint64_t draw = NextU64();
  while (draw >= limit) draw = NextU64();
  return draw % n;
}

}  // namespace vodoe::sim
