// The plan's answer when none of the listed candidates reaches the target: the design search
// (doe/design_search.h) run on the plan's scenario, responses and named sources, so that the
// planner reads the cheapest design that does reach it instead of only "short by …".
//
//   PlanStudy plan = RunPlanStudy(scenario, spec, nullptr);
//   SearchWhenNoCandidateReaches(scenario, spec, ParseDesignSearch(scenario), plan, nullptr);
//   plan.search->chosen;  plan.search_error;  plan.verdict;   // the verdict names the search's design
//
// The search runs on the base scenario (its factors and flight: settings), not on a candidate's:
// its space is the scenario's 2^k, its fractions and allocations. It needs what the search needs —
// two-level factors and analysis.anova.transform none; when the scenario has neither, the search
// does not run and the verdict says why (plan.search_error), the candidates' results stand.
// Its flights are its own (the search's pilot and verification streams), so the candidates'
// numbers are unchanged and the whole plan is the same on any thread count.
#pragma once

#include <functional>

#include "doe/design_search.h"
#include "doe/plan.h"

namespace vodoe::doe {

// When plan.chosen < 0 (no candidate reaches plan.target): runs the design search with `search`
// settings and the plan's responses, sources and target, stores it in plan.search (or the reason it
// could not run in plan.search_error) and appends what it found to plan.verdict. Does nothing when
// a candidate reaches the target. `on_flight_done` as in RunFlights.
void SearchWhenNoCandidateReaches(const Scenario& scenario, const PlanSpec& spec, const DesignSearchSpec& search,
                                  PlanStudy& plan, const std::function<void(const FlightResult&)>& on_flight_done);

// The sentence appended to the verdict (public for tests): the search's chosen design with its
// flights, flight minutes and joint power interval; or that the search found none, or could not run.
std::string SearchFallbackSentence(const PlanStudy& plan);

}  // namespace vodoe::doe
