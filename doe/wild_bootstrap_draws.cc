#include "doe/wild_bootstrap_draws.h"

#include <cmath>
#include <cstdint>

#include "doe/bootstrap_draws.h"
#include "sim/random_stream.h"

namespace vodoe::doe {

namespace {
// The stream id of the wild draws: the one after the Tobit bootstrap's (doe/bootstrap_draws.cc).
constexpr sim::StreamId kWildStream = static_cast<sim::StreamId>(static_cast<std::uint32_t>(sim::StreamId::kUser) + 2);
}  // namespace

Eigen::MatrixXd WildMultipliers(std::size_t term, int count, WildAuxiliary auxiliary, const PermutationKey& key) {
  // Keyed as the Tobit bootstrap's draws, on a stream of its own.
  sim::RandomStream rng = TermDrawStream(kWildStream, term, count, key, "wild bootstrap draw");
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
