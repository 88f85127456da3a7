#include "doe/bootstrap_draws.h"

#include <cstdint>
#include <stdexcept>
#include <string>

#include "sim/random_stream.h"

namespace vodoe::doe {

namespace {
// The stream id of the bootstrap draws: the one after the permutations' (doe/permutation_draws.cc).
constexpr sim::StreamId kBootstrapStream = static_cast<sim::StreamId>(static_cast<std::uint32_t>(sim::StreamId::kUser) + 1);
constexpr std::size_t kMaxTerms = 256;
}  // namespace

sim::RandomStream TermDrawStream(sim::StreamId stream, std::size_t term, int count, const PermutationKey& key,
                                 const std::string& what) {
  if (count < 1) throw std::invalid_argument("At least one " + what + " is needed, asked for " + std::to_string(count) + ".");
  if (term >= kMaxTerms) {
    throw std::invalid_argument("The " + what + "s are keyed for at most 256 model terms; asked for term " +
                                std::to_string(term + 1) + ".");
  }
  // As the permutations: the design point field carries the response, the replicate the campaign;
  // the substream the design size and variant, then the term in its low 8 bits.
  const std::uint32_t substream = ((key.runs * 2u + key.variant) << 8) | static_cast<std::uint32_t>(term);
  return sim::RandomStream({.seed = key.seed, .design_point = key.response, .replicate = key.campaign,
                            .stream = stream, .substream = substream});
}

Eigen::MatrixXd BootstrapNormals(std::size_t term, int count, const PermutationKey& key) {
  sim::RandomStream rng = TermDrawStream(kBootstrapStream, term, count, key, "bootstrap draw");
  Eigen::MatrixXd out(key.runs, count);
  rng.Normals(out.data(), static_cast<std::size_t>(out.size()));
  return out;
}

}  // namespace vodoe::doe
