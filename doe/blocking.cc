#include "doe/blocking.h"

#include <algorithm>
#include <bit>
#include <stdexcept>

#include "doe/generator_parser.h"

namespace vodoe::doe {
namespace {

// The shortest length of a word's alias class: the word itself in a full factorial, the
// shortest of w·I over the defining relation in a fraction.
int EffectiveLength(Word w, const std::vector<Word>& defining) {
  int best = std::popcount(w);
  for (Word d : defining) best = std::min(best, std::popcount(w ^ d));
  return best;
}

std::vector<Word> Products(const std::vector<Word>& generators) {
  std::vector<Word> words;
  for (std::uint32_t subset = 1; subset < (1u << generators.size()); ++subset) {
    Word w = 0;
    for (std::size_t j = 0; j < generators.size(); ++j) {
      if (subset & (1u << j)) w ^= generators[j];
    }
    words.push_back(w);
  }
  return words;
}

// Ascending effective lengths of every confounded word; larger (lexicographically) is better.
std::vector<int> Score(const std::vector<Word>& generators, const std::vector<Word>& defining) {
  std::vector<int> lengths;
  for (Word w : Products(generators)) lengths.push_back(w == 0 ? 0 : EffectiveLength(w, defining));
  std::sort(lengths.begin(), lengths.end());
  return lengths;
}

}  // namespace

BlockPlan PlanBlocks(const std::vector<Factor>& factors, const DesignSpec& spec,
                     const std::optional<FractionStructure>& fraction) {
  BlockPlan plan;
  if (spec.blocks == 1 && spec.block_generators.empty()) return plan;
  const bool two_level = std::all_of(factors.begin(), factors.end(), [](const Factor& f) { return f.LevelCount() == 2; });
  if (spec.block_generators.empty() && spec.blocks == spec.replicates) {
    plan.count = spec.blocks;
    plan.by_replicate = true;
    return plan;
  }
  if (!two_level) {
    throw std::invalid_argument("design.blocks: " + std::to_string(spec.blocks) + " blocks can be formed only by "
                                "confounding in a two-level design, or with blocks equal to replicates (" +
                                std::to_string(spec.replicates) + ")");
  }
  if (!std::has_single_bit(static_cast<unsigned>(spec.blocks))) {
    throw std::invalid_argument("design.blocks: a two-level design is split by confounding into 2, 4, 8, … blocks, "
                                "not " + std::to_string(spec.blocks));
  }
  const int q = std::countr_zero(static_cast<unsigned>(spec.blocks));
  std::vector<Word> defining;
  Word generated = 0;
  if (fraction) {
    for (const auto& g : fraction->generators) generated |= Word{1} << g.factor;
    std::vector<Word> gen_words;
    for (const auto& g : fraction->generators) gen_words.push_back(g.base | (Word{1} << g.factor));
    defining = Products(gen_words);
  }
  const int k = static_cast<int>(factors.size());
  const int base_count = k - (fraction ? fraction->p : 0);
  if (q >= base_count) {
    throw std::invalid_argument("design.blocks: " + std::to_string(spec.blocks) + " blocks leave fewer than two runs per block");
  }

  if (!spec.block_generators.empty()) {
    if (static_cast<int>(spec.block_generators.size()) != q) {
      throw std::invalid_argument("design.block_generators: " + std::to_string(spec.blocks) + " blocks need " +
                                  std::to_string(q) + " block generators, found " +
                                  std::to_string(spec.block_generators.size()));
    }
    for (std::size_t i = 0; i < spec.block_generators.size(); ++i) {
      plan.words.push_back(ParseWord(spec.block_generators[i], factors, "design.block_generators[" + std::to_string(i) + "]"));
    }
  } else {
    // Search the block generators (over the base factors: every alias class has one
    // representative there) that keep the confounded words longest.
    std::vector<Word> candidates;
    for (Word w = 1; w < (Word{1} << k); ++w) {
      if (!(w & generated) && std::popcount(w) >= 2) candidates.push_back(w);
    }
    std::vector<Word> chosen(static_cast<std::size_t>(q));
    std::vector<Word> best;
    std::vector<int> best_score;
    auto search = [&](auto&& self, std::size_t depth, std::size_t start) -> void {
      if (depth == chosen.size()) {
        const std::vector<int> score = Score(chosen, defining);
        if (score.front() >= 2 && (best.empty() || score > best_score)) {
          best = chosen;
          best_score = score;
        }
        return;
      }
      for (std::size_t i = start; i + (chosen.size() - depth) <= candidates.size(); ++i) {
        chosen[depth] = candidates[i];
        self(self, depth + 1, i + 1);
      }
    };
    search(search, 0, 0);
    if (best.empty()) {
      throw std::invalid_argument("design.blocks: no choice of " + std::to_string(q) + " block generators keeps every "
                                  "main effect clear of blocks; use fewer blocks");
    }
    plan.words = best;
  }
  for (Word w : Products(plan.words)) {
    if (w == 0) throw std::invalid_argument("design.block_generators: the block generators are not independent");
    const int length = EffectiveLength(w, defining);
    if (length < 2) {
      throw std::invalid_argument("design.block_generators: blocks would be confounded with the main effect " +
                                  WordText(w) + (fraction ? " (through its aliases)" : ""));
    }
    plan.words_text.push_back(WordText(w));
  }
  plan.count = spec.blocks;
  return plan;
}

}  // namespace vodoe::doe
