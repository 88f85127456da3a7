// The permutations a permutation test of one campaign's response uses: drawn within strata (the
// design's blocks — runs are exchangeable only within a block) from a counter-based stream keyed
// by (seed, response, campaign, design size), so that a campaign's p-values are the same on any
// thread count, in any order, and in `vodoe run`, `power` and `plan` alike.
//
//   Eigen::MatrixXi p = WithinStratumPermutations(strata, 999, {.seed = 1, .response = 3, .campaign = 7});
//   p(i, b);   // the run whose residual goes to run i in permutation b
//
// Each column is an independent Fisher–Yates shuffle (Knuth, TAOCP vol. 2, §3.4.2, Algorithm P)
// of the runs of each stratum among themselves, with sim::RandomStream::UniformIndex (no modulo
// bias). Duplicates of the identity or of each other are kept: the +1 corrected p-value is exact
// for draws with replacement from the permutation group (Phipson & Smyth 2010, §3).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace vodoe::doe {

struct PermutationKey {
  std::uint64_t seed = 0;
  std::uint32_t response = 0;   // index into ResponseNames
  std::uint32_t campaign = 0;
  std::uint32_t runs = 0;       // the design's run count: designs of different r draw independently
  std::uint32_t variant = 0;    // 0: the data as analysed; 1: the cell-centred copy of the calibration
};

// runs × count permutations; strata[i] is run i's stratum (any integers). Throws
// std::invalid_argument for count < 1.
Eigen::MatrixXi WithinStratumPermutations(const std::vector<int>& strata, int count, const PermutationKey& key);

}  // namespace vodoe::doe
