#include "doe/plan_search_fallback.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace vodoe::doe {
namespace {

std::string Fixed(double x, int digits) {
  if (!std::isfinite(x)) return "-";
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", digits, x);
  return b;
}

}  // namespace

std::string SearchFallbackSentence(const PlanStudy& plan) {
  if (!plan.search_error.empty()) return " The design search could not run: " + plan.search_error;
  if (!plan.search) return "";
  const DesignSearch& s = *plan.search;
  if (s.chosen < 0) return " The design search found none either: " + s.verdict;
  const SearchVerification& c = s.finalists[static_cast<std::size_t>(s.chosen)];
  return " The cheapest design the search found that reaches it: '" + c.design.name + "' (" +
         std::to_string(c.design.flights) + " flights, " + Fixed(c.design.minutes, 1) +
         " flight minutes), joint power " + Fixed(c.joint_rate, 2) + " [" + Fixed(c.joint_low, 2) + ", " +
         Fixed(c.joint_high, 2) + "] over " + std::to_string(c.analysed) +
         " Monte Carlo campaigns, P(at least one null source significant) = " + Fixed(c.any_null_rate, 2) +
         " (its design section is in the page and plan.json).";
}

void SearchWhenNoCandidateReaches(const Scenario& scenario, const PlanSpec& spec, const DesignSearchSpec& search,
                                  PlanStudy& plan, const std::function<void(const FlightResult&)>& on_flight_done) {
  if (plan.chosen >= 0) return;
  try {
    plan.search = RunDesignSearch(scenario, spec, search, on_flight_done);
    plan.flights_flown += plan.search->flights_flown;
  } catch (const std::invalid_argument& e) {
    // What the search cannot cover (a factor of three levels, a transform, a fit that failed in
    // the pilot) leaves the candidates' verdict standing and says why.
    plan.search.reset();
    plan.search_error = e.what();
  }
  plan.verdict += SearchFallbackSentence(plan);
}

}  // namespace vodoe::doe
