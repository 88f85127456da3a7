#include "doe/permutation_draws.h"

#include <map>
#include <stdexcept>
#include <string>

#include "sim/random_stream.h"

namespace vodoe::doe {

namespace {
// The stream id of the permutation draws: the first one free for extensions in sim/random_stream.h.
constexpr sim::StreamId kPermutationStream = sim::StreamId::kUser;
}  // namespace

Eigen::MatrixXi WithinStratumPermutations(const std::vector<int>& strata, int count, const PermutationKey& key) {
  if (count < 1) throw std::invalid_argument("At least one permutation is needed, asked for " + std::to_string(count) + ".");
  const auto n = static_cast<Eigen::Index>(strata.size());
  std::map<int, std::vector<int>> members;
  for (Eigen::Index i = 0; i < n; ++i) members[strata[static_cast<std::size_t>(i)]].push_back(static_cast<int>(i));
  // The design point field of the key carries the response, the replicate the campaign, the
  // substream the design size and variant: every (response, campaign, design) its own stream.
  sim::RandomStream rng({.seed = key.seed, .design_point = key.response, .replicate = key.campaign,
                         .stream = kPermutationStream, .substream = key.runs * 2u + key.variant});
  Eigen::MatrixXi out(n, count);
  for (int b = 0; b < count; ++b) {
    for (const auto& [stratum, runs] : members) {
      std::vector<int> shuffled = runs;
      for (std::size_t i = shuffled.size(); i > 1; --i) {
        const auto j = static_cast<std::size_t>(rng.UniformIndex(i));
        std::swap(shuffled[i - 1], shuffled[j]);
      }
      for (std::size_t i = 0; i < runs.size(); ++i) out(runs[i], b) = shuffled[i];
    }
  }
  return out;
}

}  // namespace vodoe::doe
