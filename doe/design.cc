#include "doe/design.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "doe/blocking.h"
#include "doe/full_factorial_cells.h"
#include "doe/generator_parser.h"
#include "sim/random_stream.h"

namespace vodoe::doe {
namespace {

bool AllTwoLevel(const std::vector<Factor>& factors) {
  return std::all_of(factors.begin(), factors.end(), [](const Factor& f) { return f.LevelCount() == 2; });
}

FactorSetting SettingAt(const Factor& f, int level) {
  return {level, f.values[static_cast<std::size_t>(level)], f.labels[static_cast<std::size_t>(level)]};
}

std::string FormatNumber(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

// The base cells of the design: one level index per factor, in standard order (first factor
// fastest, Table 1.1).
std::vector<std::vector<int>> BaseCells(const std::vector<Factor>& factors,
                                        const std::optional<FractionStructure>& fraction) {
  const int k = static_cast<int>(factors.size());
  std::vector<std::vector<int>> cells;
  if (!fraction) return FullFactorialCells(factors);
  Word generated = 0;
  for (const auto& g : fraction->generators) generated |= Word{1} << g.factor;
  std::vector<int> base;
  for (int j = 0; j < k; ++j) {
    if (!(generated & (Word{1} << j))) base.push_back(j);
  }
  const std::size_t runs = std::size_t{1} << base.size();
  for (std::size_t i = 0; i < runs; ++i) {
    std::vector<int> sign(factors.size(), -1);  // coded −1/+1; level 0 is −1
    for (std::size_t b = 0; b < base.size(); ++b) sign[static_cast<std::size_t>(base[b])] = (i >> b) & 1 ? +1 : -1;
    for (const auto& g : fraction->generators) {
      int product = g.sign;
      for (int j = 0; j < k; ++j) {
        if (g.base & (Word{1} << j)) product *= sign[static_cast<std::size_t>(j)];
      }
      sign[static_cast<std::size_t>(g.factor)] = product;
    }
    std::vector<int> cell(factors.size());
    for (std::size_t j = 0; j < factors.size(); ++j) cell[j] = sign[j] > 0 ? 1 : 0;
    cells.push_back(cell);
  }
  return cells;
}

// Centre cells: every quantitative factor at mid-range, one cell per combination of the
// qualitative factors' levels (Montgomery §6.8).
std::vector<std::vector<FactorSetting>> CenterCells(const std::vector<Factor>& factors) {
  std::vector<std::vector<FactorSetting>> cells(1);
  for (const auto& f : factors) {
    std::vector<std::vector<FactorSetting>> next;
    if (f.IsQuantitative()) {
      const double mid = 0.5 * (f.values[0] + f.values[1]);
      for (auto cell : cells) {
        cell.push_back({-1, mid, FormatNumber(mid)});
        next.push_back(cell);
      }
    } else {
      for (int level = 0; level < f.LevelCount(); ++level) {
        for (auto cell : cells) {
          cell.push_back(SettingAt(f, level));
          next.push_back(cell);
        }
      }
    }
    cells = next;
  }
  return cells;
}

// The coded ±1 product of the factors of `word` in a two-level cell.
int CodedProduct(const std::vector<int>& cell, Word word) {
  int product = 1;
  for (std::size_t j = 0; j < cell.size(); ++j) {
    if (word & (Word{1} << j)) product *= cell[j] == 1 ? +1 : -1;
  }
  return product;
}

// The runs of each base cell: design.replicates, or the count of the last design.replicates.cells
// entry whose levels the cell has. Throws for an entry that names a factor or level the design
// lacks or matches no cell (a typing error, or a level a fraction leaves out).
std::vector<int> CellCounts(const std::vector<Factor>& factors, const std::vector<std::vector<int>>& base_cells,
                            const DesignSpec& spec) {
  std::vector<int> counts(base_cells.size(), spec.replicates);
  for (std::size_t e = 0; e < spec.cell_replicates.size(); ++e) {
    const CellReplicates& entry = spec.cell_replicates[e];
    const std::string key = "design.replicates.cells[" + std::to_string(e) + "]";
    if (entry.replicates < 1) {
      throw std::invalid_argument(key + ": replicates must be 1 or more, found " + std::to_string(entry.replicates));
    }
    for (const auto& [f, level] : entry.levels) {
      if (f < 0 || f >= static_cast<int>(factors.size()) || level < 0 || level >= factors[static_cast<std::size_t>(f)].LevelCount()) {
        throw std::invalid_argument(key + ": the levels name a factor or level the design does not have");
      }
    }
    bool matched = false;
    for (std::size_t c = 0; c < base_cells.size(); ++c) {
      const bool match = std::all_of(entry.levels.begin(), entry.levels.end(), [&](const std::pair<int, int>& fl) {
        return base_cells[c][static_cast<std::size_t>(fl.first)] == fl.second;
      });
      if (!match) continue;
      counts[c] = entry.replicates;
      matched = true;
    }
    if (!matched) throw std::invalid_argument(key + ": its levels match no cell of the design (a fraction may leave that cell out)");
  }
  return counts;
}

}  // namespace

int Design::FactorIndex(const std::string& name) const {
  for (std::size_t i = 0; i < factors.size(); ++i) {
    if (factors[i].name == name) return static_cast<int>(i);
  }
  std::string known;
  for (const auto& f : factors) known += (known.empty() ? "" : ", ") + f.name;
  throw std::invalid_argument("the design has no factor '" + name + "' (factors: " + known + ")");
}

std::vector<const DesignRun*> Design::InExecutionOrder() const {
  std::vector<const DesignRun*> ordered;
  for (const auto& r : runs) ordered.push_back(&r);
  std::sort(ordered.begin(), ordered.end(), [](const DesignRun* a, const DesignRun* b) { return a->order < b->order; });
  return ordered;
}

namespace {

// The largest run sheet BuildDesign builds: a million runs hold ~100 MB and take days to fly;
// more is a typing error (design.replicates: 1000000000) that would exhaust memory first.
constexpr double kMaxDesignRuns = 1e6;

// Refuses a run sheet beyond kMaxDesignRuns from the counts alone (in floating point, so that
// 52 factors or a billion replicates cannot overflow), before any run is built.
void CheckRunCount(const std::vector<Factor>& factors, const DesignSpec& spec) {
  double cells = 1.0, qualitative_cells = 1.0;
  for (const Factor& f : factors) {
    cells *= static_cast<double>(f.LevelCount());
    if (!f.IsQuantitative()) qualitative_cells *= static_cast<double>(f.LevelCount());
  }
  if (spec.type == DesignType::kFractional) cells = std::ldexp(cells, -spec.fraction);
  const double blocks = std::max(1, spec.blocks);
  const double per_replicate = cells + static_cast<double>(std::max(0, spec.center_points)) * blocks * qualitative_cells;
  double most = std::max(1, spec.replicates);
  for (const CellReplicates& c : spec.cell_replicates) most = std::max(most, static_cast<double>(c.replicates));
  const double runs = per_replicate * most;
  if (runs <= kMaxDesignRuns) return;
  std::ostringstream count;
  count << std::setprecision(3) << runs;
  const std::string limit = std::to_string(static_cast<long long>(kMaxDesignRuns));
  if (cells <= kMaxDesignRuns && per_replicate > kMaxDesignRuns) {
    // The factorial itself fits: the centre points make it too large.
    std::ostringstream centre;
    centre << std::setprecision(3) << per_replicate - cells;
    throw std::invalid_argument("design.center_points: " + std::to_string(spec.center_points) + " centre points per block make " +
                                centre.str() + " centre runs per replicate; a run sheet holds at most " + limit + " runs");
  }
  if (per_replicate > kMaxDesignRuns) {
    throw std::invalid_argument("design.type: the factors' level combinations make " + count.str() +
                                " runs per replicate; a run sheet holds at most " + limit +
                                " runs (use a fractional design or fewer factors)");
  }
  throw std::invalid_argument("design.replicates: " + std::to_string(spec.replicates) + " replicates of " +
                              std::to_string(static_cast<long long>(per_replicate)) + " runs make " + count.str() +
                              " runs; a run sheet holds at most " + limit + " runs");
}

}  // namespace

Design BuildDesign(const std::vector<Factor>& factors, const DesignSpec& spec, std::uint64_t seed) {
  if (factors.empty()) throw std::invalid_argument("design: a design needs at least one factor");
  for (const Factor& f : factors) {
    // Every level needs a value (NaN for a qualitative level, as the scenario loader writes).
    if (f.values.size() != f.labels.size()) {
      throw std::invalid_argument("design: factor " + f.name + " has " + std::to_string(f.labels.size()) +
                                  " level labels but " + std::to_string(f.values.size()) +
                                  " level values; give one value per level (NaN for a qualitative level)");
    }
  }
  CheckRunCount(factors, spec);
  Design d;
  d.factors = factors;
  const int k = static_cast<int>(factors.size());

  if (spec.type == DesignType::kFractional) {
    if (!AllTwoLevel(factors)) {
      throw std::invalid_argument("design.type: a regular fractional factorial needs every factor at two levels");
    }
    const std::vector<Generator> generators =
        spec.generators.empty() ? MinimumAberrationGenerators(k, spec.fraction) : ParseGenerators(spec.generators, factors);
    if (static_cast<int>(generators.size()) != spec.fraction) {
      throw std::invalid_argument("design.generators: " + std::to_string(generators.size()) +
                                  " generators for fraction p = " + std::to_string(spec.fraction));
    }
    d.fraction = AnalyzeFraction(k, generators);
  }
  const std::vector<std::vector<int>> base_cells = BaseCells(factors, d.fraction);
  const std::vector<int> counts = CellCounts(factors, base_cells, spec);
  const int most = *std::max_element(counts.begin(), counts.end());

  // Blocks: by confounding interactions (two-level designs), or one block per replicate. With
  // unequal counts only by replicate: a confounded block would lose its balance with the cells.
  DesignSpec block_spec = spec;
  if (!spec.cell_replicates.empty()) {
    if (spec.blocks != 1 && (spec.blocks != most || !spec.block_generators.empty())) {
      throw std::invalid_argument("design.blocks: with design.replicates.cells the blocks are 1 or one per replicate (" +
                                  std::to_string(most) + ", the largest count), not " + std::to_string(spec.blocks));
    }
    block_spec.replicates = most;
  }
  const BlockPlan blocks = PlanBlocks(factors, block_spec, d.fraction);
  d.block_words = blocks.words_text;

  std::vector<std::vector<FactorSetting>> center_cells;
  if (spec.center_points > 0) {
    for (const auto& f : factors) {
      if (f.IsQuantitative() && f.LevelCount() != 2) {
        throw std::invalid_argument("design.center_points: centre points need every quantitative factor at two "
                                    "levels; factor '" + f.name + "' has " + std::to_string(f.LevelCount()));
      }
    }
    if (std::none_of(factors.begin(), factors.end(), [](const Factor& f) { return f.IsQuantitative(); })) {
      throw std::invalid_argument("design.center_points: centre points need at least one quantitative factor");
    }
    center_cells = CenterCells(factors);
  }
  d.design_points = static_cast<int>(base_cells.size() + center_cells.size());

  std::vector<int> center_replicates(center_cells.size(), 0);
  int std_order = 0;
  for (int r = 0; r < most; ++r) {
    const int block_offset = blocks.by_replicate ? r : r * blocks.count;
    for (std::size_t c = 0; c < base_cells.size(); ++c) {
      if (r >= counts[c]) continue;
      DesignRun run;
      run.std_order = ++std_order;
      run.design_point = static_cast<int>(c);
      run.replicate = r;
      int block = 0;
      for (std::size_t q = 0; q < blocks.words.size(); ++q) {
        if (CodedProduct(base_cells[c], blocks.words[q]) > 0) block |= 1 << q;
      }
      run.block = (blocks.by_replicate ? r : block_offset + block) + 1;
      for (std::size_t j = 0; j < factors.size(); ++j) run.levels.push_back(SettingAt(factors[j], base_cells[c][j]));
      d.runs.push_back(run);
    }
    const int blocks_in_replicate = blocks.by_replicate ? 1 : blocks.count;
    for (int b = 0; b < blocks_in_replicate; ++b) {
      for (int n = 0; n < spec.center_points; ++n) {
        for (std::size_t c = 0; c < center_cells.size(); ++c) {
          DesignRun run;
          run.std_order = ++std_order;
          run.design_point = static_cast<int>(base_cells.size() + c);
          run.replicate = center_replicates[c]++;
          run.center = true;
          run.block = (blocks.by_replicate ? r : block_offset + b) + 1;
          run.levels = center_cells[c];
          d.runs.push_back(run);
        }
      }
    }
  }
  std::stable_sort(d.runs.begin(), d.runs.end(), [](const DesignRun& a, const DesignRun& b) {
    return a.block < b.block;
  });
  for (std::size_t i = 0; i < d.runs.size(); ++i) d.runs[i].run = static_cast<int>(i + 1);

  // Execution order: block after block; within a block a Fisher–Yates shuffle driven by a
  // counter-based stream, so the order is the same on every machine and compiler.
  const std::uint64_t order_seed = spec.order_seed.value_or(seed);
  int position = 0;
  std::size_t begin = 0;
  while (begin < d.runs.size()) {
    std::size_t end = begin;
    while (end < d.runs.size() && d.runs[end].block == d.runs[begin].block) ++end;
    std::vector<std::size_t> order(end - begin);
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = begin + i;
    if (spec.randomize) {
      sim::RandomStream rng({.seed = order_seed, .design_point = 0, .replicate = 0,
                             .stream = sim::StreamId::kRunOrder,
                             .substream = static_cast<std::uint32_t>(d.runs[begin].block)});
      for (std::size_t i = order.size(); i > 1; --i) {
        std::swap(order[i - 1], order[rng.UniformIndex(i)]);
      }
    }
    for (std::size_t idx : order) d.runs[idx].order = ++position;
    begin = end;
  }
  return d;
}

}  // namespace vodoe::doe
