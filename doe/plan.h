// The planning study (`vodoe plan`): which campaign to fly next. The scenario names candidate
// designs under `studies.plan.candidates` — each a design section and optional factors and flight
// settings, merged into the scenario — and the responses and ANOVA sources that matter; for each
// candidate the study flies M Monte Carlo campaigns and reports the Monte Carlo and analytic power
// of each named source, the type-I error of the sources without a true effect, the bias and RMSE
// of the named fitted terms, the flying cost (flights, and flight minutes from the simulated
// durations), and a verdict: the cheapest candidate whose Monte Carlo power reaches the target for
// every named source, or, when none does, the one that comes closest and which source falls short
// by how much — and, for the chosen design, its spurious-effect risk: each null source's rejection
// rate with what it means (a miscalibrated test or an estimator artefact, doe/null_source_checks.h)
// and the probability that a campaign shows at least one significant null source.
//
//   studies:
//     plan:
//       campaigns: 100
//       target: 0.8
//       responses: [N_x, N_y]          # default: N_x, N_y
//       sources: [height, light]       # default: the main effects with ≥ 5 % of the true variation
//       candidates:
//         - {name: "2^4 x1", design: {replicates: 1}}
//         - {name: "2^4 x2", design: {replicates: 2}}
//         - {name: "2^4 x1, 3x longer flights", flight: {trajectory: {laps: 6}}}
//         - name: "2^(5-1)"
//           factors: [..., {name: cam, levels: ["a", "b"]}]
//           design: {type: fractional, fraction: 1, generators: ["cam = height*tav*yf*light"]}
//
//   PlanSpec spec = ParsePlan(scenario);             // every candidate built and checked
//   PlanStudy plan = RunPlanStudy(scenario, spec, nullptr);
//   plan.verdict;  plan.candidates[1].sources[0].mc_power;
//
// Each candidate's numbers come from the power study (doe/power_study.h) of its scenario: the
// Monte Carlo power is the share of its M campaigns whose ANOVA rejects at the scenario's alpha
// (mc_se = √(p(1−p)/M')), the analytic power the noncentral F from its pilot (cell means and
// pooled within-cell variance of its own flights), and the truth whether the generator's
// coefficients have the effect (TrueEffect). Common random numbers: candidates whose scenarios
// differ only in design.replicates are one power study, so their flights are shared (the r-design's
// flights are a subset of the largest r's); every candidate keeps the scenario's seed, so a design
// point's replicate draws the same random streams in every candidate whatever its flights.
// The bias and RMSE of a fitted term (fit − truth over every completed flight with a known truth
// of the candidate's flight settings) do not depend on the replicates. The flight minutes of a
// candidate are the sum over its run sheet of the mean simulated duration of each design point.
#pragma once

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "doe/campaign_result.h"
#include "doe/design.h"
#include "doe/design_search.h"
#include "doe/power_study.h"
#include "doe/scenario.h"

namespace vodoe::doe {

struct PlanCandidateSpec {
  std::string name;
  Scenario scenario;   // the base scenario with the candidate's sections merged in
  Design design;
};

struct PlanSpec {
  int campaigns = 100;                    // Monte Carlo campaigns per candidate
  int threads = 0;                        // OpenMP threads over flights; changes no result
  double target = 0.8;                    // the power every named source must reach
  std::vector<std::string> responses;     // the responses that matter (names of ResponseNames)
  // The named sources; empty = the main effects with a true effect of at least 5 % of the true
  // cell values' variation (SourcePower::true_ss_share).
  std::vector<std::string> sources;
  std::vector<PlanCandidateSpec> candidates;
  bool candidates_listed = false;         // studies.plan.candidates given (else: the default candidates)
};

// The scenario's studies.plan section, or, when it has none, the default plan of the thesis
// campaign: 2^4 with 1, 2 and 3 replicates per cell, and 2^4 × 1 with three times the laps of the
// trajectory (the flights about twice as long), for N_x and N_y. Throws
// ScenarioError ("file:line:column: studies.plan…: …") for an unknown key, an empty candidate list,
// a candidate without a name or with a name given twice, and a candidate the scenario loader or
// the design builder rejects (naming the candidate and the key).
PlanSpec ParsePlan(const Scenario& scenario);

// The default candidates (see ParsePlan) for any scenario.
std::vector<PlanCandidateSpec> DefaultPlanCandidates(const Scenario& scenario);

struct PlanSourceResult {
  std::string response, source;
  bool named = false;                    // one of the sources that matter (else: a null source's type-I error)
  TrueEffect truth = TrueEffect::kUnknown;
  double true_share = 0.0;               // SS_source / SS_total of the true cell values (NaN if unknown)
  bool in_model = false;
  int analysed = 0, rejected = 0;
  double mc_power = 0.0, mc_se = 0.0, mc_low = 0.0, mc_high = 0.0;  // NaN when not analysed
  double analytic_power = 0.0;           // noncentral F from the candidate's pilot (NaN when none)
  double analytic_power_true = 0.0;      // with the true cell means (NaN when the truth is unknown)
  std::string note;
  // A null source (truth kNo): whether its rejection rate is off alpha and why — the test's
  // calibration or the estimator's artefact (doe/null_source_checks.h).
  NullSourceCheck null_check;
};

struct PlanTermResult {
  std::string response;                  // a fitted noise term, "N_x"
  int flights = 0;                       // flights with a known truth and a finite fit
  double bias = 0.0, rmse = 0.0, rel_bias = 0.0, rel_rmse = 0.0;  // NaN without flights
};

struct PlanCandidateResult {
  std::string name;
  int flights = 0;                       // runs of the candidate's design: flights per real campaign
  double flight_minutes = 0.0;           // their simulated duration, minutes
  int replicates = 0;                    // design.replicates
  std::string anova_model;
  int group = 0;                         // candidates of one group share their flights
  std::vector<PlanSourceResult> sources; // per named response: named sources, then null sources
  std::vector<PlanTermResult> terms;     // per named response that is a fitted noise term
  bool reaches_target = false;           // every named source with a true effect ≥ target (MC)
  double worst_power = 0.0;              // the smallest MC power of those sources (NaN if none)
  std::string worst_source;              // "response: source" of it
  // The spurious-effect risk: the campaigns in which at least one null source of the named
  // responses is significant (PowerStudy::any_null), its rate and Wilson 95 % interval (NaN if none).
  RejectionCount any_null;
  double any_null_rate = std::numeric_limits<double>::quiet_NaN();
  double any_null_low = std::numeric_limits<double>::quiet_NaN(), any_null_high = std::numeric_limits<double>::quiet_NaN();
};

struct PlanStudy {
  std::string scenario;
  double alpha = 0.05, target = 0.8;
  int campaigns = 0;
  std::size_t flights_flown = 0;         // distinct flights simulated
  std::vector<std::string> responses;
  std::vector<PlanCandidateResult> candidates;
  int chosen = -1;                       // index of the verdict's candidate; −1 when none reaches the target
  std::string verdict;                   // one sentence (and, after a search, what the search found)
  // When no candidate reaches the target: the design search's result (doe/plan_search_fallback.h),
  // or why it could not run.
  std::optional<DesignSearch> search;
  std::string search_error;
};

// The number of distinct flights RunPlanStudy simulates (for a progress display).
std::size_t PlanFlightCount(const PlanSpec& spec);

// Flies every candidate's campaigns (candidates sharing flights once) and analyses them.
// `on_flight_done` as in RunFlights. Throws std::invalid_argument for an unknown response or a
// named source that is no candidate's ANOVA term.
PlanStudy RunPlanStudy(const Scenario& scenario, const PlanSpec& spec,
                       const std::function<void(const FlightResult&)>& on_flight_done);

// " Its spurious-effect risk: P(at least one null source significant) = 0.66 [0.56, 0.75]; null
// sources rejected more (or less) often than alpha 0.05: N_x: tav 0.19 (estimator artefact), …"
// — the sentence the verdict ends with; empty when the candidate has no null source.
std::string SpuriousRisk(const PlanCandidateResult& candidate, double alpha);

// The verdict of candidates whose results are filled in (reaches_target, worst_*): sets chosen
// and verdict. Public for tests.
void DecidePlan(PlanStudy& plan);

}  // namespace vodoe::doe
