// A scenario sweep (`vodoe sweep`): the scenario's `sweep:` section names axes — each a key path
// of the scenario and the values it takes — crossed into a grid (or paired, zip: true), and every
// combination is a variant: a complete scenario of its own, the base scenario with the axis
// values set, run as `vodoe run` runs a scenario.
//
//   sweep:                                   # or directly the list of axes (a grid)
//     zip: false                             # true: the i-th value of every axis together
//     axes:
//       - {key: flight.trajectory.laps, values: [2, 8]}
//       - {key: design.replicates, values: [1, 2]}
//       - {key: error_model.noise.scale, values: [0.5, 1, 2]}
//
//   Sweep sweep = ExpandSweep(LoadScenario("my_sweep.yaml"));   // 12 variants, every one checked
//   for (const SweepVariant& v : sweep.variants) RunFlights(v.scenario, v.design, …);
//
// Key paths are dotted keys of the scenario ("flight.vo.rate", "analysis.anova.alpha"), with
// [N] for a list item ("factors[1].levels"); any key the scenario loader knows can be swept, and
// a value may be any YAML value (a number, a name, a list, a mapping). Each variant's scenario
// text is the base scenario's YAML with the sweep section removed and the values set (EmitYaml,
// doe/yaml_edit.h), loaded with every check of the scenario loader: an unknown key path or a
// value of the wrong type is a ScenarioError at the line of the axis' key (unknown key) or of the
// value, naming the key, before anything is flown.
//
// Seeds. A variant's seed is derived from (the scenario's seed, the variant's index on each axis)
// by SplitMix64 (Steele, Lea & Flood 2014; VariantSeed), so appending a value to an axis leaves the
// other variants' numbers unchanged, and every variant has its own streams; an axis on `seed`
// itself sets the seed directly. The run order is randomised with the base scenario's order seed
// in every variant (design.order_seed is written into the variant when the scenario has none), so
// the variants share one run sheet where their designs agree. The variant scenario is named
// "<scenario name>/<variant name>".
//
// Shards. `--shard I/N` splits all flights of all variants — in the order (variant, campaign,
// run) — so that flight g belongs to shard g mod N: N shards of equal size (±1 flight) whatever
// the variants' sizes. A variant's part of shard I is its own campaign shard with index
// VariantShardIndex (the runner's CampaignRunOptions::shard_index), so `vodoe merge` can join each
// variant's shard files with the campaign merge.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "doe/design.h"
#include "doe/scenario.h"

namespace vodoe::doe {

struct SweepAxis {
  std::string key;                  // the key path, "flight.trajectory.laps"
  std::string label;                // short name for columns and variant names: "laps" (the full
                                    // key when two axes end in the same key)
  std::vector<std::string> values;  // each value as one line of YAML: "2", "[1, 2]", "\"no\""
};

struct SweepVariant {
  int index = 0;                    // 0-based, in sweep order (the last axis fastest in a grid)
  std::string name;                 // directory name: "laps-2_replicates-1"
  std::vector<int> value_index;     // per axis: which of its values
  std::vector<std::string> values;  // per axis: the value's YAML text
  Scenario scenario;                // the complete variant; scenario.text is what --list prints
  Design design;                    // its run sheet
};

struct Sweep {
  std::string name;                 // DisplayName of the base scenario
  bool zip = false;
  std::vector<SweepAxis> axes;
  std::vector<SweepVariant> variants;
};

// Every variant of the scenario's sweep, each loaded and its design built. Throws ScenarioError
// ("file:line:column: sweep…: …") for a scenario without a sweep section, a malformed section
// (no axes, an empty or duplicate key, empty values, zip axes of different lengths), and any
// variant the scenario loader or the design builder rejects (at the axis value that makes it so).
Sweep ExpandSweep(const Scenario& scenario);

// SplitMix64 of the seed folded with each index: s ← mix(s ⊕ mix(i + 1)) for each index i in order.
std::uint64_t VariantSeed(std::uint64_t seed, const std::vector<int>& value_index);

// The flights of a variant: campaigns × its runs.
std::int64_t VariantFlightCount(const SweepVariant& variant, int campaigns);

// The 0-based campaign shard index of a variant's part of sweep shard `shard_index` (0-based) of
// `shard_count`, when the variant's flights start at global flight number `offset`:
// (shard_index − offset) mod shard_count.
int VariantShardIndex(std::int64_t offset, int shard_index, int shard_count);

// The global number of each variant's first flight (the sum of the flights of the variants before it).
std::vector<std::int64_t> VariantFlightOffsets(const Sweep& sweep, int campaigns);

}  // namespace vodoe::doe
