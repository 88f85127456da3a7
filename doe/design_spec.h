// The `design:` section of a scenario: which design to build from the factors.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace vodoe::doe {

enum class DesignType { kFull, kFractional };

struct DesignSpec {
  DesignType type = DesignType::kFull;
  // p of a 2^(k−p) design (fractional only).
  int fraction = 0;
  // "E = ABC", "light = height*tav*yf", "F = -ABCD"; empty: the minimum-aberration design.
  std::vector<std::string> generators;
  // Times the whole design is run; ≥ 1.
  int replicates = 1;
  // Centre runs added to each block of each replicate, at the mid-range of every quantitative
  // factor (and at every combination of the qualitative factors' levels); two-level
  // quantitative factors only.
  int center_points = 0;
  // Number of blocks, a power of two for two-level designs (confounding `block_generators`),
  // or equal to `replicates` (each replicate is a block).
  int blocks = 1;
  // Interactions confounded with blocks, e.g. ["ABCD"] or ["ABC", "CDE"]; empty: chosen to
  // keep every confounded word as long as possible.
  std::vector<std::string> block_generators;
  // Randomise the run order within each block.
  bool randomize = true;
  // Seed of the run-order randomisation; unset: the scenario's master seed.
  std::optional<std::uint64_t> order_seed;
};

}  // namespace vodoe::doe
