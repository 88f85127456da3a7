// The design search (doe/design_search.h): the cost-optimal allocation of a case with a closed
// form (Cochran's n_c ∝ σ_c/√cost_c), the Pareto front, the chosen design written as a scenario
// design section that builds the same run counts, the section's errors at their key, and on the
// synthetic plan scenario (one true effect, r = 2 reaches 80 % analytically) the flown search:
// its choice costs no more than r = 2 and its Monte Carlo joint power clears the target.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>

#include "doe/design.h"
#include "doe/design_search.h"
#include "doe/plan.h"
#include "doe/scenario.h"
#include "doe/yaml_reader.h"
#include "synthetic_plan.h"

namespace vodoe::doe {
namespace {

// 2^2, factors A and B; only A has an effect (δ = 1, σ = 1 in every cell); a flight at B high
// costs 4 minutes, at B low 1 minute. The saturated model's A effect is the unweighted mean of
// the two B strata's differences, Var ∝ Σ_c 1/n_c, so the cost Σ_c n_c cost_c at a fixed variance
// is least at n_c ∝ 1/√cost_c (Cochran, Sampling Techniques, 3rd ed., §5.5 with equal S_h):
// twice the flights at B low as at B high.
SearchPilot CochranPilot() {
  SearchPilot p;
  p.factors = {"A", "B"};
  p.level_labels = {{"lo", "hi"}, {"lo", "hi"}};
  p.responses = {"y"};
  for (int c = 0; c < 4; ++c) {
    const int a = c & 1, b = (c >> 1) & 1;
    p.levels.push_back({a, b});
    p.minutes.push_back(b ? 4.0 : 1.0);
  }
  p.means = {{0.0, 1.0, 0.0, 1.0}};
  p.variances = {{1.0, 1.0, 1.0, 1.0}};
  p.counts = {{0, 0, 0, 0}};  // exact values: no pilot bias to remove
  p.truth = {p.means[0]};
  return p;
}

TEST(DesignSearch, FindsCochransCostOptimalAllocationTwiceTheCheapFlights) {
  const SearchPilot pilot = CochranPilot();
  DesignSearchSpec spec;
  spec.max_replicates = 16;
  spec.pair_max_replicates = 0;
  spec.fractions = false;
  const std::vector<SearchTarget> targets = SearchTargets(pilot, {"A"});
  const std::vector<SearchDesign> designs = ScreenDesigns(pilot, targets, spec, "full", 0.05);
  const SearchDesign* best = nullptr;
  const SearchDesign* best_equal = nullptr;
  for (const SearchDesign& d : designs) {
    if (d.joint_high < 0.8) continue;
    if (!best) best = &d;
    if (!best_equal && d.rules.empty()) best_equal = &d;
  }
  ASSERT_NE(best, nullptr);
  ASSERT_NE(best_equal, nullptr);
  const double cheap = best->counts[0], dear = best->counts[2];  // B low, B high
  EXPECT_EQ(best->counts[0], best->counts[1]) << best->name;
  EXPECT_EQ(best->counts[2], best->counts[3]) << best->name;
  EXPECT_NEAR(cheap / dear, 2.0, 0.35) << best->name;
  EXPECT_LT(best->cost, best_equal->cost) << best->name << " against " << best_equal->name;
  // The continuous optimum at the chosen design's own precision: cost* = 2 (√1 + √4)² / V with
  // V = Σ over a stratum pair 1/n (= 1/cheap + 1/dear); the integer optimum is within 5 % of it.
  const double v = 1.0 / cheap + 1.0 / dear;
  const double continuous = 2.0 * std::pow(1.0 + 2.0, 2.0) / v;
  EXPECT_LE(best->cost, 1.05 * continuous);
  EXPECT_GE(best->cost, continuous - 1e-9);
}

// 2^5 with a strong effect of A alone (δ = 10, σ = 1 in every cell, a minute a flight): the
// fractions of resolution ≥ III are 2^(5−1) (res V, two-way model) and 2^(5−2) (res III, main
// effects only: 8 runs, 6 coefficients, 2 error df); at r = 1 the 2^(5−2) has λ = 8·(δ/2)² = 200
// against F(1, 2) — power ≈ 1 — so it is the cheapest design reaching 0.8 for A, while the A*B
// interaction it aliases with a main effect cannot be tested there (power 0).
TEST(DesignSearch, FractionsOfResolutionThreeAreSearchedWithTheModelTheyEstimate) {
  SearchPilot p;
  p.factors = {"A", "B", "C", "D", "E"};
  p.level_labels.assign(5, {"lo", "hi"});
  p.responses = {"y"};
  p.means.assign(1, {});
  for (int c = 0; c < 32; ++c) {
    std::vector<int> levels;
    for (int f = 0; f < 5; ++f) levels.push_back((c >> f) & 1);
    p.levels.push_back(levels);
    p.minutes.push_back(1.0);
    p.means[0].push_back(10.0 * levels[0]);
  }
  p.variances = {std::vector<double>(32, 1.0)};
  p.counts = {std::vector<int>(32, 0)};
  p.truth = {p.means[0]};
  DesignSearchSpec spec;
  spec.max_replicates = 2;
  spec.pair_max_replicates = 0;
  const std::vector<SearchDesign> designs = ScreenDesigns(p, SearchTargets(p, {"A"}), spec, "auto", 0.05);
  std::map<int, std::string> model_of;
  for (const SearchDesign& d : designs) {
    model_of[d.fraction] = d.model;
    int cells = 0;
    for (int n : d.counts) cells += n > 0 ? 1 : 0;
    EXPECT_EQ(cells, 32 >> d.fraction) << d.name;
    EXPECT_NE(d.name.find(d.fraction == 0 ? "2^5" : d.fraction == 1 ? "2^(5-1) res V" : "2^(5-2) res III"), std::string::npos)
        << d.name;
  }
  EXPECT_EQ(model_of.size(), 3u);  // 2^(5−3) would have resolution II: not searched
  EXPECT_EQ(model_of[1], "2way");
  EXPECT_EQ(model_of[2], "main");
  const SearchDesign* best = nullptr;
  for (const SearchDesign& d : designs) {
    if (!best && d.joint_low >= 0.8) best = &d;
  }
  ASSERT_NE(best, nullptr);
  EXPECT_EQ(best->fraction, 2) << best->name;
  EXPECT_EQ(best->flights, 8) << best->name;
  EXPECT_GT(best->analytic[0], 0.95);
  for (const SearchDesign& d : ScreenDesigns(p, SearchTargets(p, {"A*B"}), spec, "auto", 0.05)) {
    if (d.fraction == 2) {
      EXPECT_EQ(d.analytic[0], 0.0) << d.name;
    }
  }
}

TEST(DesignSearch, ParetoFrontKeepsOnlyDesignsThatBuyPower) {
  SearchDesign a, b, c, d;
  a.cost = 1;  a.joint_low = 0.2;
  b.cost = 2;  b.joint_low = 0.1;   // dearer and weaker than a: off the front
  c.cost = 3;  c.joint_low = 0.5;
  d.cost = 3;  d.joint_low = 0.5;   // ties c: off the front
  const auto front = ParetoFront({a, b, c, d});
  ASSERT_EQ(front.size(), 2u);
  EXPECT_EQ(front[0].cost, 1);
  EXPECT_EQ(front[1].cost, 3);
}

TEST(DesignSearch, ChosenDesignIsWrittenAsAScenarioDesignThatBuildsItsCounts) {
  const Scenario thesis = LoadEmbeddedScenario("thesis");
  SearchPilot pilot;
  for (const Factor& f : thesis.factors) {
    pilot.factors.push_back(f.name);
    pilot.level_labels.push_back(f.labels);
  }
  for (int fraction : {0, 1}) {
    SearchDesign d;
    d.fraction = fraction;
    d.default_replicates = 2;
    d.rules = {{.levels = {{1, 1}}, .replicates = 5}, {.levels = {{2, 1}, {0, 0}}, .replicates = 3}};  // tav 0.6; yf yes & height 1
    const std::string yaml = SearchDesignYaml(pilot, d);
    std::string text = thesis.text;
    text = text.substr(0, text.find("\ndesign:")) + "\n" + yaml;  // the thesis' factors, this design
    const Scenario s = LoadScenarioText(text, "searched.yaml");
    const Design built = BuildScenarioDesign(s);
    std::map<int, int> per_cell, want;
    for (const DesignRun& r : built.runs) {
      const int tav = r.levels[1].level_index, yf = r.levels[2].level_index, height = r.levels[0].level_index;
      want[r.design_point] = yf == 1 && height == 0 ? 3 : tav == 1 ? 5 : 2;
      EXPECT_EQ(++per_cell[r.design_point], r.replicate + 1);
    }
    EXPECT_EQ(per_cell, want) << yaml;
    EXPECT_EQ(built.design_points, fraction ? 8 : 16) << yaml;
  }
}

TEST(DesignSearch, BadSearchSectionNamesTheKey) {
  const std::string base = "factors:\n  - {name: a, levels: [1, 2]}\nstudies:\n  plan:\n    search: ";
  const auto error_of = [&](const std::string& search) {
    try {
      ParseDesignSearch(LoadScenarioText(base + search + "\n", "s.yaml"));
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("{max_replicates: 0}").find("studies.plan.search.max_replicates: expected a whole number from 1"),
            std::string::npos);
  EXPECT_NE(error_of("{cost: {per_flight: 0, per_minute: 0}}").find("studies.plan.search.cost"), std::string::npos);
  EXPECT_NE(error_of("{finalist: 2}").find("finalist"), std::string::npos);
  EXPECT_EQ(ParseDesignSearch(LoadScenarioText(base + "{batch: 10}\n", "s.yaml")).batch, 10);
  // Scenarios without the section (no studies, studies without plan) are not searches, and not errors.
  EXPECT_FALSE(HasDesignSearch(LoadScenarioText("factors:\n  - {name: a, levels: [1, 2]}\n", "s.yaml")));
  EXPECT_FALSE(HasDesignSearch(
      LoadScenarioText("factors:\n  - {name: a, levels: [1, 2]}\nstudies:\n  power: {campaigns: 5}\n", "s.yaml")));
  EXPECT_TRUE(HasDesignSearch(LoadScenarioText(base + "{}\n", "s.yaml")));
}

// The synthetic scenario of tests/doe/synthetic_plan.h: height has the only true effect and r = 2
// (8 flights) is the cheapest equal design reaching 80 % power.
std::string SyntheticSearchYaml() {
  return vodoe::testing::SyntheticPlanScenario(
      "    responses: [N_x]\n"
      "    sources: [height]\n"
      "    search: {max_replicates: 3, pair_max_replicates: 2, pilot_flights: 24, finalists: 2, batch: 20,\n"
      "             max_campaigns: 100}\n");
}

TEST(DesignSearch, SyntheticScenarioSearchReachesTheTargetAtNoMoreThanTwoReplicatesCost) {
  const Scenario s = LoadScenarioText(SyntheticSearchYaml(), "synthetic.yaml");
  const PlanSpec plan = ParsePlan(s);
  const DesignSearchSpec spec = ParseDesignSearch(s);
  const DesignSearch search = RunDesignSearch(s, plan, spec, nullptr);
  ASSERT_GE(search.chosen, 0) << search.verdict;
  const SearchVerification& c = search.finalists[static_cast<std::size_t>(search.chosen)];
  EXPECT_EQ(c.decision, "reaches");
  EXPECT_GE(c.joint_low, 0.8) << search.verdict;
  EXPECT_LE(c.design.flights, 8) << c.design.name;
  // Every finalist verified before it that is cheaper failed (or is undecided), none reached.
  for (const SearchVerification& v : search.finalists) {
    if (v.design.cost < c.design.cost) EXPECT_NE(v.decision, "reaches") << v.design.name;
  }
  EXPECT_NE(search.verdict.find("Fly '"), std::string::npos);
  EXPECT_NE(search.verdict.find("spurious-effect risk"), std::string::npos);
  // cam and height*cam are null sources of N_x: their rates are reported.
  EXPECT_EQ(c.null_sources.size(), c.design.model == "main" ? 1u : 2u);
}

}  // namespace
}  // namespace vodoe::doe
