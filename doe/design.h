// The run sheet of a campaign: every run with its factor levels, standard order, randomised
// order and block, plus — for regular two-level fractions — the defining relation, resolution,
// word-length pattern and alias structure.
//
//   Scenario s = LoadScenario("scenarios/thesis.yaml");
//   Design d = BuildDesign(s.factors, s.design, s.seed);
//   for (const DesignRun& run : d.runs) simulate(run.design_point, run.replicate, run.levels);
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "doe/design_spec.h"
#include "doe/factor.h"
#include "doe/fractional_factorial.h"

namespace vodoe::doe {

// The level of one factor in one run. A centre run of a quantitative factor has
// `level_index` −1 and the mid-range value.
struct FactorSetting {
  int level_index = 0;   // index into Factor::labels, or −1 at a centre point
  double value = 0.0;    // numeric value (quantitative factors; NaN for qualitative)
  std::string label;     // "0.2", "yes", "1.5 (centre)"
};

struct DesignRun {
  int run = 0;            // 1-based position in the run sheet (standard order)
  int std_order = 0;      // 1-based standard order over all replicates
  int order = 0;          // 1-based execution order (randomised within blocks when asked)
  int block = 1;          // 1-based block
  int design_point = 0;   // 0-based cell of the base design; the centre point is its own cell
  int replicate = 0;      // 0-based replicate of that cell
  bool center = false;    // a centre-point run
  std::vector<FactorSetting> levels;  // one per factor, in factor order
};

struct Design {
  std::vector<Factor> factors;
  std::vector<DesignRun> runs;  // in standard order
  int design_points = 0;        // distinct cells (base runs, plus one centre cell if any)
  std::optional<FractionStructure> fraction;  // regular 2^(k−p) designs only
  std::vector<std::string> block_words;       // interactions confounded with blocks

  // Index of the factor named `name`; throws std::invalid_argument listing the factors.
  int FactorIndex(const std::string& name) const;
  // The runs in execution order.
  std::vector<const DesignRun*> InExecutionOrder() const;
};

// Builds the run sheet. Throws std::invalid_argument (with the key that is wrong) for a spec
// that cannot be built: a fraction that does not exist, generators on unknown factors, …
Design BuildDesign(const std::vector<Factor>& factors, const DesignSpec& spec, std::uint64_t seed);

}  // namespace vodoe::doe
