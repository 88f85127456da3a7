// Blocking a design: by confounding chosen interactions of a two-level design with blocks
// (Montgomery §7.4–7.6), or by making each replicate a block.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "doe/design_spec.h"
#include "doe/factor.h"
#include "doe/fractional_factorial.h"

namespace vodoe::doe {

struct BlockPlan {
  int count = 1;              // blocks per replicate (confounding) or in all (by replicate)
  bool by_replicate = false;  // each replicate is one block
  std::vector<Word> words;    // the q independent block generators, 2^q = count
  std::vector<std::string> words_text;  // every confounded word, generators' products included
};

// Throws std::invalid_argument naming design.blocks or design.block_generators when the
// blocking asked for cannot be built, or would confound a main effect with blocks.
BlockPlan PlanBlocks(const std::vector<Factor>& factors, const DesignSpec& spec,
                     const std::optional<FractionStructure>& fraction);

}  // namespace vodoe::doe
