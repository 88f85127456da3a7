// The `design:` section of a scenario: which design to build from the factors.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace vodoe::doe {

// One entry of `design.replicates.cells`: every cell of the design whose levels match all the
// listed (factor, level) pairs is run `replicates` times (unequal allocation: more flights where
// the variance is, or where flights are cheap). Entries are applied in order, a later match
// overriding an earlier one; cells no entry matches are run `DesignSpec::replicates` times.
struct CellReplicates {
  std::vector<std::pair<int, int>> levels;  // (factor index, level index), as in the scenario's factors
  int replicates = 1;                       // ≥ 1
};

enum class DesignType { kFull, kFractional };

struct DesignSpec {
  DesignType type = DesignType::kFull;
  // p of a 2^(k−p) design (fractional only).
  int fraction = 0;
  // "E = ABC", "light = height*tav*yf", "F = -ABCD"; empty: the minimum-aberration design.
  std::vector<std::string> generators;
  // Times the whole design is run; ≥ 1 (`design.replicates: 2`). With `cell_replicates`, the
  // default count of the cells no entry matches (`design.replicates: {default: 2, cells: …}`).
  int replicates = 1;
  // Per-cell counts (`design.replicates.cells`); empty: every cell `replicates` times. Full and
  // fractional designs; blocks only by replicate (blocks equal to the largest count: block r holds
  // the r-th run of every cell that has one), centre points with each replicate up to the largest.
  std::vector<CellReplicates> cell_replicates;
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
