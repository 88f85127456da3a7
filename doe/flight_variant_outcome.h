// What each flight variant of the design search (doe/flight_variant.h) is and what it buys: the
// settings it changes, which cells fly their own pilot flights and which share an earlier
// variant's, and its best design against the scenario's flight's — for the planner's page
// (results/plan_variant_pilots.h), plan.json's "flight_variants" and the text output.
//
//   DesignSearch s = RunDesignSearch(scenario, plan, spec, nullptr);   // with flight_variants
//   for (const FlightVariantOutcome& v : s.variant_outcomes) std::cout << v.summary << "\n";
//
// "Best" is the analytic screening's (doe/allocation_power.h), before any Monte Carlo: the
// cheapest design of the variant whose joint power's lower bound (the product of the sources'
// powers) reaches the target, or, when none does, the one with the highest lower bound. The
// comparison also prices the scenario's flight's best allocation under the variant (same
// fraction and flights per cell, the variant's minutes and pilot variances), so that a planner
// sees both what the variant saves and what it does to the power of the same design. The designs
// of studies.plan.search.levels' level sets (which fly the scenario's flight) are not counted as
// variant 0's: a variant is compared on the scenario's factor levels.
#pragma once

#include <string>
#include <vector>

namespace vodoe::doe {

struct FlightVariant;
struct SearchDesign;

// One screened design, as the comparison quotes it.
struct VariantDesignQuote {
  bool found = false;        // false: the variant has no design of that allocation
  std::string name;          // with ", flight: NAME"
  int flights = 0;
  double cost = 0.0;
  double joint_low = 0.0, joint_high = 0.0;  // the analytic joint power's bounds
  bool reaches = false;      // joint_low ≥ the target
};

struct FlightVariantOutcome {
  std::string name;                        // "6 laps at TAV 0.6"; variant 0: "the scenario's flight"
  std::vector<std::string> changes;        // FlightVariant::changes
  std::vector<std::string> cell_settings;  // per cell, FlightVariant::cell_settings
  std::vector<int> same_as;                // per cell: the variant whose pilot flights it holds (its own index: its own)
  VariantDesignQuote best;                 // its best design (see above)
  VariantDesignQuote base_design;          // the scenario's flight's best allocation flown under this variant
  std::string summary;                     // one sentence: what it changes in cost and power against variant 0
};

// Per variant (variant 0 first), from every screened design of the search (SearchDesign::variant
// says whose) and the target joint power.
std::vector<FlightVariantOutcome> SummariseFlightVariants(const std::vector<FlightVariant>& variants,
                                                          const std::vector<SearchDesign>& screened, double target);

}  // namespace vodoe::doe
