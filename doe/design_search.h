// The design search of `vodoe plan --search` (or `studies.plan.search`): the cheapest campaign
// whose JOINT power — every named source of every named response significant in the same
// campaign — reaches the target, among designs with unequal allocation, fractions, flight
// variants and other factor levels.
//
//   studies:
//     plan:
//       target: 0.8
//       responses: [N_x, N_y]
//       sources: [height, light]
//       search:
//         max_replicates: 8            # flights per cell, at most
//         pair_max_replicates: 5       # the rules on two factors' level pairs, at most (0: none)
//         fractions: true              # also the minimum-aberration 2^(k−p) of resolution ≥ III
//         cost: {per_flight: 0, per_minute: 1}   # default: flight minutes
//         pilot_flights: 24            # per cell, flown first
//         finalists: 3                 # verified by Monte Carlo side by side
//         batch: 25                    # campaigns added per step
//         max_campaigns: 400           # per finalist
//         flight_variants:             # flight settings searched too (doe/flight_variant.h)
//           - {name: "6 laps at TAV 0.6", cells: [{levels: {tav: 0.6}, trajectory: {laps: 6}}]}
//         levels:                      # other level sets of quantitative factors searched too
//           - {factor: light, levels: [100, 175, 250]}
//
//   DesignSearchSpec spec = ParseDesignSearch(scenario, plan);   // throws at the key
//   DesignSearch s = RunDesignSearch(scenario, plan, spec, nullptr);
//   s.verdict;  s.chosen;  s.front;  s.finalists[0].mc_joint;
//
// The space. Over the full 2^k factorial and (fractions: true) every minimum-aberration regular
// fraction 2^(k−p), p = 1, 2, … while it has resolution III or more (k − p ≥ 3 and k ≤ 2^(k−p) − 1:
// the half 2^(4−1) res IV of the thesis, 2^(5−1) res V and 2^(5−2) res III of five factors, …),
// its resolution in the design's name and its aliasing in what it can fit — resolution III and IV
// estimate the main effects only (III: each aliased with two-factor interactions; IV: the
// two-factor interactions aliased in pairs), V and more the two-way model: every equal allocation r = 1 … max_replicates; every one-factor rule (the cells at one
// level of one factor get a flights, the others b, a ≠ b ≤ max_replicates — "more flights at TAV
// 0.6"); every two-factor rule (the four level pairs of two factors each get 1 … pair_max flights).
// Each is a scenario design: `design.replicates: {default: b, cells: [{levels: {tav: 0.6},
// replicates: a}]}` (doe/design_spec.h), printed for the chosen one. Its ANOVA model is the
// scenario's analysis.anova.model, auto resolved as the campaign analysis does (2way when
// estimable with an error df, else main); a named two-factor interaction that a fraction aliases
// has power 0 there.
//
// Level sets (levels): another set of levels of one quantitative factor — three or more adds
// levels (light 100, 175, 250 lx), two replaces the pair (height 1, 1.5 m) — flown by the
// generator at those values (its error models are functions of the factor values). Each set is
// searched like a flight variant: its own pilot over its full factorial (a cell at levels the
// scenario has is the scenario's cell: the same stream keys, so its pilot flights are the base
// pilot's, reused exactly; a new cell gets stream keys no base cell has), its own cell minutes,
// crossed with the equal allocations r = 1 … max_replicates and the one-factor rules (the cells at
// one level of one factor get a flights, the others b); fractions and the two-factor rules stay
// two-level, so they are not searched on a set of three or more levels. The screening's power of
// a term of more than one df is doe/allocation_power.h's general-factorial form, the campaign
// analysis that of `vodoe run` on the set's design. ", levels: light 100, 175, 250" in the
// design's name; the chosen design's printout adds the `factors:` section to paste. Level sets
// use the scenario's flight (not crossed with flight_variants) and need an error model of the
// factor values (error_model.noise.source thesis or models; `cells` names its design points).
//
// Flight variants (flight_variants, doe/flight_variant.h): laps or flight duration per factor
// level. Variant 0 is the scenario's flight; every variant has its own pilot (a cell it flies as
// an earlier variant does reuses that variant's flights), its own cell minutes (so the cost
// prices longer flights), and the whole allocation × fraction space crossed with it (", flight:
// NAME" in the design's name). The front and the finalists range over all of them; a finalist's
// campaigns are flown under its variant's settings.
//
// The pilot. pilot_flights flights per cell of the full design (stream replicates 0 … P·R − 1, R =
// max_replicates): the cell means, variances and mean durations of the fitted responses, and the
// generator's true values. The cost of a design is Σ_c n_c (per_flight + per_minute · minutes_c).
//
// Screening (doe/allocation_power.h): the power of each named (response, source) under unequal
// cell variances and the model's lack of fit, from the pilot. The joint power is at most the
// weakest marginal power, and about at least their product: exactly so when the tests'
// numerators are independent and share their error mean square (Kimball 1951: the rejections are
// then positively associated) and the responses are independent; on unbalanced cells the Type III
// numerators are correlated and the bound is approximate. The front is the Pareto set of
// (cost, product).
//
// Finalists. Each round takes an anchor — the cheapest design not yet verified whose lower bound
// clears the target by what max_campaigns can resolve (target + 1.2 · 1.96 √(t(1−t)/max_campaigns)),
// likely to pass within the budget — and, of the designs cheaper than it whose upper bound
// reaches the target, the `finalists` − 1 with the highest lower bound (the best cheaper gambles);
// without an anchor, the `finalists` cheapest designs whose upper bound reaches the target.
//
// Monte Carlo verification, sequential. The finalists of a round are flown side by side
// on the same campaigns (campaign j of every design takes, in cell c, the stream replicates
// (P + j)·R + q, q < n_c: common random numbers, disjoint from the pilot), `batch` campaigns at a
// time; each campaign is analysed as `vodoe run` analyses it (the campaign ANOVA of the design,
// its model and sums of squares). After every batch a finalist is decided when the Wilson 95 %
// interval of its joint power lies above the target (reaches) or below it (fails); the flights
// stop when every finalist cheaper than the cheapest one that reaches is decided, or at
// max_campaigns (undecided). When none reaches, the next finalists are tried (three rounds at
// most). Each verified design also reports every null source's rejection rate (the
// spurious-effect risk) and P(at least one null source significant).
//
// Reproducibility: a flight is a pure function of (seed, cell, the cell's flight settings in its
// variant, stream replicate) — every variant flies the same stream keys — the batches and
// decisions depend only on the flights' numbers, so the result is the same on any thread count.
// With `flight.reuse: cell` (doe/flight_reuse.h) the replicates of a cell share their flown path
// and draw their own VO error, which is what makes hundreds of campaigns affordable.
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "doe/campaign_result.h"
#include "doe/design_spec.h"
#include "doe/flight_variant.h"
#include "doe/flight_variant_outcome.h"
#include "doe/null_source_checks.h"
#include "doe/scenario.h"

namespace vodoe::doe {

struct PlanSpec;

// One entry of studies.plan.search.levels: factor `factor` at `values` instead of its scenario levels.
struct SearchLevelSet {
  std::size_t factor = 0;            // into the scenario's factors
  std::vector<double> values;        // ascending, distinct
  std::vector<std::string> labels;   // as written ("175")
  std::string name;                  // "light 100, 175, 250"
};

struct DesignSearchSpec {
  int max_replicates = 8;       // flights per cell in the one-factor rules and equal allocations
  int pair_max_replicates = 5;  // flights per level pair in the two-factor rules (0: none searched)
  bool fractions = true;        // the 2^(k−p) fractions of resolution ≥ III too
  double cost_per_flight = 0.0, cost_per_minute = 1.0;
  int pilot_flights = 24;       // per cell (rounded up to a multiple of max_replicates)
  int finalists = 3;            // verified side by side
  int batch = 25;               // campaigns per sequential step
  int max_campaigns = 400;      // per finalist
  int threads = 0;              // OpenMP threads over flights; changes no result
  // With flight_variants: variant 0 (the scenario's flight) and those; empty: the scenario's only.
  std::vector<FlightVariant> variants;
  // studies.plan.search.levels: the other level sets searched, on the scenario's flight.
  std::vector<SearchLevelSet> level_sets;
};

// studies.plan.search of the scenario (the defaults above when the key is absent or null).
// Throws ScenarioError "file:line:column: studies.plan.search.KEY: …" for a bad value.
DesignSearchSpec ParseDesignSearch(const Scenario& scenario);
// Whether the scenario has studies.plan.search.
bool HasDesignSearch(const Scenario& scenario);

// What the screening needs of the pilot, per cell of the full factorial (standard order, first
// factor fastest: 2^k cells, or Π levels with a level set).
struct SearchPilot {
  std::vector<std::string> factors;
  std::vector<std::vector<std::string>> level_labels;  // per factor
  std::vector<std::vector<int>> levels;                // per cell: the level index of every factor
  std::vector<double> minutes;                         // per cell: mean flight duration, min
  std::vector<std::string> responses;
  std::vector<std::vector<double>> means, variances;   // [response][cell]
  std::vector<std::vector<int>> counts;                // [response][cell]: finite pilot values
  std::vector<std::vector<double>> truth;              // [response][cell]; empty row: unknown
};

struct SearchTarget {
  std::string response, source;
};

// One design of the space.
struct SearchDesign {
  std::string name;                     // "2^4: 2 per cell, 7 at tav 0.6"
  int fraction = 0;                     // p of 2^(k−p)
  int default_replicates = 1;
  std::vector<CellReplicates> rules;    // design.replicates.cells
  std::vector<int> counts;              // per full cell; 0: not in the design
  std::string model;                    // "main" / "2way" / "full"
  int flights = 0;
  double minutes = 0.0, cost = 0.0;
  std::vector<double> analytic;         // per target
  double joint_low = 0.0, joint_high = 0.0;  // product and minimum of `analytic`
  int variant = 0;                      // into DesignSearchSpec::variants (0: the scenario's flight)
  std::string variant_name;             // "" without flight_variants
  int level_set = -1;                   // into DesignSearchSpec::level_sets; −1: the scenario's levels
  std::string levels_name;              // "light 100, 175, 250"; "" for the scenario's levels
};

// The Monte Carlo verification of one design.
struct SearchVerification {
  SearchDesign design;
  int analysed = 0, joint = 0;          // campaigns analysed; of those, every target significant
  double joint_rate = 0.0, joint_low = 0.0, joint_high = 0.0;  // Wilson 95 %
  std::string decision;                 // "reaches", "fails", "undecided"
  std::vector<RejectionCount> targets;  // per target
  std::vector<SearchTarget> null_sources;
  std::vector<RejectionCount> nulls;    // per null source
  RejectionCount any_null;
  double any_null_rate = std::numeric_limits<double>::quiet_NaN();
  double any_null_low = std::numeric_limits<double>::quiet_NaN(), any_null_high = std::numeric_limits<double>::quiet_NaN();
};

struct DesignSearch {
  std::string scenario;
  double alpha = 0.05, target = 0.8;
  std::vector<SearchTarget> targets;
  SearchPilot pilot;                    // variant 0's
  std::vector<SearchPilot> variant_pilots;  // per flight variant (with flight_variants only)
  std::vector<FlightVariantOutcome> variant_outcomes;  // per flight variant: what it changes and buys
  std::vector<SearchPilot> level_pilots;    // per level set (with levels only)
  int pilot_flights = 0;                // per cell
  std::size_t screened = 0;             // designs screened
  std::size_t flights_flown = 0;
  std::vector<SearchDesign> front;      // Pareto front of (cost, joint_low), by cost
  std::vector<SearchVerification> finalists;  // in the order verified
  int chosen = -1;                      // into finalists; −1: none reached the target
  std::string design_yaml;              // the chosen design as a scenario design: section (and its
                                        // flight variant's flight: section, its level set's factors: section)
  std::string verdict;
};

// The targets: every named source (or, without names, every main effect with ≥ 5 % of the true
// cell values' variation) of every response. Throws std::invalid_argument for a source that is
// not a main effect or two-factor interaction of the factors.
std::vector<SearchTarget> SearchTargets(const SearchPilot& pilot, const std::vector<std::string>& sources);

// Every design of the space, screened, sorted by cost (ties: fewer flights). Fractions and
// two-factor rules only when every factor of the pilot has two levels. Throws
// std::invalid_argument when the pilot's cells are not its full factorial.
std::vector<SearchDesign> ScreenDesigns(const SearchPilot& pilot, const std::vector<SearchTarget>& targets,
                                        const DesignSearchSpec& spec, const std::string& model_choice, double alpha);

// The Pareto front of (cost ↓, joint_low ↑) of designs sorted by cost.
std::vector<SearchDesign> ParetoFront(const std::vector<SearchDesign>& sorted);

// A factor level as a YAML scalar of a design section: a number as it is, any other label quoted
// (so that "no" stays a name, not a boolean).
std::string YamlLabel(const std::string& label);

// The `factors:` section of a scenario whose factors are `factors` (a level set named `level_set`
// applied), to paste over the scenario's.
std::string FactorsSectionYaml(const std::vector<Factor>& factors, const std::string& level_set);

// `design:` YAML of a searched design (type, fraction, replicates with its cell rules).
std::string SearchDesignYaml(const SearchPilot& pilot, const SearchDesign& design);

// The flights needed (for a progress display): the pilots only (a variant's cells flown as an
// earlier variant flies them counted once); the verification adds as it goes.
std::size_t SearchPilotFlightCount(const Scenario& scenario, const DesignSearchSpec& spec);

// Flies the pilot, screens, verifies. `on_flight_done` as in RunFlights. Throws
// std::invalid_argument for scenario factors that are not two-level, an unknown response or source, or
// analysis.anova.transform other than none (the search analyses the fitted values as they are).
DesignSearch RunDesignSearch(const Scenario& scenario, const PlanSpec& plan, const DesignSearchSpec& spec,
                             const std::function<void(const FlightResult&)>& on_flight_done);

}  // namespace vodoe::doe
