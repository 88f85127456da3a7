// The standard normals of the parametric bootstrap of one campaign's Tobit test
// (estimation/linear_model/censored_regression.h, CensoredTestOptions::normals): drawn from a
// counter-based stream keyed by (seed, response, campaign, design size, variant, term), so that a
// campaign's bootstrap p-values are the same on any thread count, in any order, and in `vodoe run`,
// `power` and `plan` alike — the keying of the permutation draws (doe/permutation_draws.h), on a
// stream of its own.
//
//   Eigen::MatrixXd e = BootstrapNormals(3, 199, {.seed = 1, .response = 0, .campaign = 7, .runs = 48});
//   e(i, b);   // ε of run i in draw b of the bootstrap of term 3
#pragma once

#include <cstddef>
#include <string>

#include <Eigen/Core>

#include "doe/permutation_draws.h"
#include "sim/random_stream.h"

namespace vodoe::doe {

// The stream of term `term`'s draws of one campaign's resampling test on stream id `stream` — the
// design point field carries the response, the replicate the campaign, the substream the design
// size and variant and then the term in its low 8 bits — shared by the Tobit bootstrap and the wild
// bootstrap (doe/wild_bootstrap_draws.h). Throws std::invalid_argument for count < 1 or term ≥ 256,
// naming the draws as `what` ("bootstrap draw").
sim::RandomStream TermDrawStream(sim::StreamId stream, std::size_t term, int count, const PermutationKey& key,
                                 const std::string& what);

// key.runs × count standard normals for the bootstrap of term `term` (< 256). Throws
// std::invalid_argument for count < 1 or term ≥ 256.
Eigen::MatrixXd BootstrapNormals(std::size_t term, int count, const PermutationKey& key);

}  // namespace vodoe::doe
