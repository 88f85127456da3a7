// The multipliers v* of the wild bootstrap of one campaign's heteroscedasticity-consistent Wald
// test (estimation/linear_model/wild_bootstrap_anova.h): drawn from a counter-based stream keyed by
// (seed, response, campaign, design size, variant, term), the draws in order along that stream
// (run fastest), so that a campaign's p-values are the same on any thread count, in any
// order, and in `vodoe run`, `power` and `plan` alike — the keying of the permutation and Tobit
// bootstrap draws (doe/permutation_draws.h, doe/bootstrap_draws.h), on a stream of its own.
//
//   Eigen::MatrixXd v = WildMultipliers(3, 999, WildAuxiliary::kRademacher, {.seed = 1, .campaign = 7, .runs = 16});
//   v(i, b);   // v* of run i in draw b of the bootstrap of term 3
//
// Rademacher: the sign of one 64-bit word's top bit (±1, probability 1/2 each). Webb: one of
// ±√(1/2), ±1, ±√(3/2) with probability 1/6 each (sim::RandomStream::UniformIndex(6), no modulo
// bias); both have mean 0, variance 1 (and Rademacher fourth moment 1, Webb 7/6).
#pragma once

#include <cstddef>

#include <Eigen/Core>

#include "doe/analysis_spec.h"
#include "doe/permutation_draws.h"

namespace vodoe::doe {

// key.runs × count multipliers for the wild bootstrap of term `term` (< 256). Throws
// std::invalid_argument for count < 1 or term ≥ 256.
Eigen::MatrixXd WildMultipliers(std::size_t term, int count, WildAuxiliary auxiliary, const PermutationKey& key);

}  // namespace vodoe::doe
