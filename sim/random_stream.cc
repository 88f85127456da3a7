#include "sim/random_stream.h"

#include <cmath>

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

double RandomStream::NormalOutside(unsigned layer, double x) {
  for (;;) {
    if (layer == 0) {
      // The tail |x| > r of the base layer (Marsaglia 1964): x = r + a with a ~ Exp(r) accepted
      // with probability exp(−a²/2), i.e. while 2b < a² for b ~ Exp(1) reject.
      double a = 0.0, b = 0.0;
      do {
        a = -std::log(UniformOpen()) / kZigguratR;
        b = -std::log(UniformOpen());
      } while (b + b < a * a);
      return x < 0.0 ? -(kZigguratR + a) : kZigguratR + a;
    }
    // The wedge between the rectangle of the layer and the curve: a point uniform in the
    // layer's height range [F[layer], F[layer + 1]] is under f(x) with the right probability.
    const double y = kZigguratF[layer] + (kZigguratF[layer + 1] - kZigguratF[layer]) * Uniform();
    if (y < std::exp(-0.5 * x * x)) return x;
    // Rejected: a fresh draw, as in Normal().
    const std::uint64_t bits = NextU64();
    layer = static_cast<unsigned>(bits & 0xffu);
    x = ((static_cast<double>(bits >> 12) + 0.5) * 0x1.0p-51 - 1.0) * kZigguratX[layer];
    if (std::abs(x) < kZigguratX[layer + 1]) return x;
  }
}

void RandomStream::Normals(double* out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = Normal();
}

std::uint64_t RandomStream::UniformIndex(std::uint64_t n) {
  // Largest multiple of n that fits in 2^64, so that every residue is equally likely.
  const std::uint64_t limit = n * (UINT64_MAX / n);
  std::uint64_t draw = NextU64();
  while (draw >= limit) draw = NextU64();
  return draw % n;
}

}  // namespace vodoe::sim
