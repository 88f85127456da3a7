// The plan's design search when no listed candidate reaches the target
// (doe/plan_search_fallback.h), on the synthetic plan scenario of tests/doe/synthetic_plan.h: its
// only true effect (height on N_x) has analytic power 0.22 at r = 1 and 0.96 at r = 2, so a plan
// that lists r = 1 alone cannot reach 0.80, and the search must name a design of at most 8 flights
// (the cost of r = 2) whose Monte Carlo joint power clears it; a plan whose candidate reaches the
// target runs no search; a scenario the search cannot cover (a transform) keeps the candidates'
// verdict and says why.
#include <gtest/gtest.h>

#include <string>

#include "doe/design_search.h"
#include "doe/plan.h"
#include "doe/plan_search_fallback.h"
#include "doe/scenario.h"
#include "synthetic_plan.h"

namespace vodoe::doe {
namespace {

std::string Scenario1(const std::string& candidates, const std::string& analysis_extra = "") {
  std::string text = vodoe::testing::SyntheticPlanScenario(
      "    campaigns: 20\n"
      "    responses: [N_x]\n"
      "    sources: [height]\n"
      "    search: {max_replicates: 3, pair_max_replicates: 0, pilot_flights: 24, finalists: 2, batch: 20,\n"
      "             max_campaigns: 100}\n" +
      candidates);
  if (!analysis_extra.empty()) {
    const std::string key = "analysis: {noise_model: nk}";
    text.replace(text.find(key), key.size(), "analysis: {noise_model: nk, " + analysis_extra + "}");
  }
  return text;
}

TEST(PlanSearchFallback, NoCandidateReachesSoTheSearchNamesADesignNoDearerThanTwoReplicates) {
  const Scenario s = LoadScenarioText(Scenario1("    candidates:\n      - {name: r1, design: {replicates: 1}}\n"), "p.yaml");
  const PlanSpec spec = ParsePlan(s);
  EXPECT_TRUE(spec.candidates_listed);
  PlanStudy plan = RunPlanStudy(s, spec, nullptr);
  ASSERT_LT(plan.chosen, 0) << plan.verdict;  // r = 1 has power ≈ 0.22
  const std::size_t candidate_flights = plan.flights_flown;
  SearchWhenNoCandidateReaches(s, spec, ParseDesignSearch(s), plan, nullptr);
  ASSERT_TRUE(plan.search.has_value()) << plan.search_error;
  EXPECT_TRUE(plan.search_error.empty());
  ASSERT_GE(plan.search->chosen, 0) << plan.search->verdict;
  const SearchVerification& c = plan.search->finalists[static_cast<std::size_t>(plan.search->chosen)];
  EXPECT_GE(c.joint_low, 0.8);
  EXPECT_LE(c.design.flights, 8) << c.design.name;
  EXPECT_GT(plan.flights_flown, candidate_flights);  // the search's flights are counted
  // The candidates' verdict stands, and the search's design follows it.
  EXPECT_NE(plan.verdict.find("No candidate reaches 0.80"), std::string::npos) << plan.verdict;
  EXPECT_NE(plan.verdict.find("The cheapest design the search found that reaches it: '" + c.design.name + "' (" +
                              std::to_string(c.design.flights) + " flights"),
            std::string::npos)
      << plan.verdict;
  EXPECT_NE(plan.search->design_yaml.find("design:"), std::string::npos);
}

TEST(PlanSearchFallback, ACandidateThatReachesTheTargetRunsNoSearch) {
  const Scenario s = LoadScenarioText(Scenario1("    candidates:\n      - {name: r3, design: {replicates: 3}}\n"), "p.yaml");
  const PlanSpec spec = ParsePlan(s);
  PlanStudy plan = RunPlanStudy(s, spec, nullptr);
  ASSERT_GE(plan.chosen, 0) << plan.verdict;  // r = 3 has power ≈ 1.00
  const std::string verdict = plan.verdict;
  SearchWhenNoCandidateReaches(s, spec, ParseDesignSearch(s), plan, nullptr);
  EXPECT_FALSE(plan.search.has_value());
  EXPECT_EQ(plan.verdict, verdict);
}

TEST(PlanSearchFallback, ASearchThatCannotRunKeepsTheCandidatesVerdictAndSaysWhy) {
  // A transform the plan can apply (N > 0 everywhere) but the search refuses.
  const Scenario s = LoadScenarioText(
      Scenario1("    candidates:\n      - {name: r1, design: {replicates: 1}}\n", "anova: {transform: log}"), "p.yaml");
  const PlanSpec spec = ParsePlan(s);
  PlanStudy plan = RunPlanStudy(s, spec, nullptr);
  ASSERT_LT(plan.chosen, 0) << plan.verdict;
  SearchWhenNoCandidateReaches(s, spec, ParseDesignSearch(s), plan, nullptr);
  EXPECT_FALSE(plan.search.has_value());
  EXPECT_NE(plan.search_error.find("analysis.anova.transform"), std::string::npos) << plan.search_error;
  EXPECT_NE(plan.verdict.find("No candidate reaches 0.80"), std::string::npos) << plan.verdict;
  EXPECT_NE(plan.verdict.find(" The design search could not run: "), std::string::npos) << plan.verdict;
}

}  // namespace
}  // namespace vodoe::doe
