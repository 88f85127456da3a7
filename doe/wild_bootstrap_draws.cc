#include "doe/wild_bootstrap_draws.h"

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "sim/random_stream.h"

namespace vodoe::doe {

namespace {
// The stream id of the wild draws: the one after the Tobit bootstrap's (doe/bootstrap_draws.cc).
constexpr sim::StreamId kWildStream = static_cast<sim::StreamId>(static_cast<std::uint32_t>(sim::StreamId::kUser) + 2);
constexpr std::size_t kMaxTerms = 256;
}  // namespace

Eigen::MatrixXd WildMultipliers(std::size_t term, int count, WildAuxiliary auxiliary, const PermutationKey& key) {
  if (count < 1) throw std::invalid_argument("At least one wild bootstrap draw is needed, asked for " + std::to_string(count) + ".");
  if (term >= kMaxTerms) {
    throw std::invalid_argument("The wild bootstrap draws are keyed for at most 256 model terms; asked for term " +
                                std::to_string(term + 1) + ".");
  }
  // As the Tobit bootstrap: the design point field carries the response, the replicate the
  // campaign; the substream the design size and variant, then the term in its low 8 bits.
  const std::uint32_t substream = ((key.runs * 2u + key.variant) << 8) | static_cast<std::uint32_t>(term);
  sim::RandomStream rng({.seed = key.seed, .design_point = key.response, .replicate = key.campaign,
                         .stream = kWildStream, .substream = substream});
  static const double kWebb[6] = {-std::sqrt(1.5), -1.0, -std::sqrt(0.5), std::sqrt(0.5), 1.0, std::sqrt(1.5)};
  Eigen::MatrixXd out(key.runs, count);
  for (Eigen::Index b = 0; b < out.cols(); ++b) {
    for (Eigen::Index i = 0; i < out.rows(); ++i) {
      out(i, b) = auxiliary == WildAuxiliary::kRademacher ? ((rng.NextU64() >> 63) != 0 ? 1.0 : -1.0)
                                                          : kWebb[rng.UniformIndex(6)];
    }
  }
  return out;
}

}  // namespace vodoe::doe
