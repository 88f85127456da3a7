// New levels of a quantitative factor for the augmentation of a flown pilot
// (doe/pilot_augmentation.h): `studies.plan.augment`, the levels to propose flights at beyond the
// pilot's two and the prior on how far the truth there departs from the pilot's straight line.
//
//   studies:
//     plan:
//       augment:
//         levels:                      # as studies.plan.search.levels, but only the levels to add
//           - {factor: height, levels: [1.5]}     # inside the flown range: a middle level (curvature)
//           - {factor: light, levels: [400]}      # outside: a wider spacing
//         curvature_sd: {N_x: 1.0e-5}  # per response, in its units; default 0
//
//   AugmentLevels l = ParseAugmentLevels(scenario, plan.responses);   // throws at the key
//
// Each entry is one alternative: its new levels are flown together (with every combination of the
// other factors' levels), never crossed with another entry's. What the pilot says of a new level
// is the straight line through its two: the fitted model's terms in the factor are linear in the
// coded value, so they are evaluated at the new value's coded position (doe/augment_cells.h). The
// curvature prior says how far the truth may leave that line: the departure δ at a new level, the
// same for every cell at that level, is drawn N(0, curvature_sd²) in every truth draw. 0 (the
// default) is the stated assumption that the pilot's linear model holds there.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "doe/factor.h"

namespace vodoe::doe {

struct Scenario;

// One entry of studies.plan.augment.levels.
struct AugmentLevelSet {
  std::size_t factor = 0;             // into the scenario's (= the pilot's) factors
  std::vector<double> values;         // the new levels, ascending, none flown by the pilot
  std::vector<std::string> labels;    // as written ("1.5")
  double low = 0.0, high = 0.0;       // the factor's values at the pilot's levels 0 and 1
  std::string name;                   // "height 1.5"
  std::vector<Factor> factors;        // the scenario's factors with the new levels added (ascending): the factors: section
};

struct AugmentLevels {
  std::vector<AugmentLevelSet> sets;
  std::vector<double> curvature_sd;   // per response of `responses` (0 where not given)
};

// Whether the scenario has studies.plan.augment.
bool HasAugmentLevels(const Scenario& scenario);

// studies.plan.augment of the scenario (no sets when absent). Throws ScenarioError
// "file:line:column: studies.plan.augment.KEY: …" for a factor that is not the scenario's, not
// quantitative or not two-level, a level that is not a number or is already one of the factor's, an
// entry listed twice, a curvature_sd of a response not in `responses` or not finite ≥ 0.
AugmentLevels ParseAugmentLevels(const Scenario& scenario, const std::vector<std::string>& responses);

}  // namespace vodoe::doe
