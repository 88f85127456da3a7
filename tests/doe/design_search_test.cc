// The design search (doe/design_search.h): the cost-optimal allocation of a case with a closed
// form (Cochran's n_c ∝ σ_c/√cost_c), the Pareto front, the chosen design written as a scenario
// design section that builds the same run counts, the section's errors at their key, and on the
// synthetic plan scenario (one true effect, r = 2 reaches 80 % analytically) the flown search:
// its choice costs no more than r = 2 and its Monte Carlo joint power clears the target.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <tuple>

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
    if (v.design.cost < c.design.cost) {
      EXPECT_NE(v.decision, "reaches") << v.design.name;
    }
  }
  EXPECT_NE(search.verdict.find("Fly '"), std::string::npos);
  EXPECT_NE(search.verdict.find("spurious-effect risk"), std::string::npos);
  // cam and height*cam are null sources of N_x: their rates are reported.
  EXPECT_EQ(c.null_sources.size(), c.design.model == "main" ? 1u : 2u);
}

// The synthetic scenario with two flight variants — 6 laps at 2 m (cells 1 and 3; the 1 m cells
// fly as the scenario does) and 6 laps everywhere — and a cost per flight or per minute.
std::string VariantSearchYaml(const std::string& cost) {
  const bool quick = std::getenv("VODOE_TEST_QUICK") != nullptr;
  return vodoe::testing::SyntheticPlanScenario(
      "    responses: [N_x]\n"
      "    sources: [height]\n"
      "    search:\n"
      "      max_replicates: 4\n"
      "      pair_max_replicates: 0\n"
      "      fractions: false\n"
      "      pilot_flights: 12\n"
      "      batch: 25\n"
      "      max_campaigns: " + std::string(quick ? "50" : "100") + "\n"
      "      cost: " + cost + "\n"
      "      flight_variants:\n"
      "        - {name: \"6 laps at 2 m\", cells: [{levels: {height: 2}, trajectory: {laps: 6}}]}\n"
      "        - {name: \"6 laps\", trajectory: {laps: 6}}\n");
}

// The F test's noncentrality is Σ over the contrast of n_c δ²/σ²_c: at equal allocation it grows
// as r / mean_c σ²_c, and the cost of r per cell is r Σ_c (per_flight + per_minute · m_c). So the
// flight setting that buys power cheapest is the one of least mean_c σ²_c · mean_c cost_c, and the
// search must fly that variant. The fitted N's variance falls as 1/duration here (σ²·minutes
// within 3 % from 1 to 6 laps), so per minute alone the variants tie and integer allocation
// decides; with a cost per flight the longer flights buy power cheaper, by 1.5.
std::size_t CheapestPowerVariant(const DesignSearch& s, double per_flight, double per_minute) {
  std::size_t best = 0;
  double best_value = 0.0, second = std::numeric_limits<double>::infinity();
  for (std::size_t v = 0; v < s.variant_pilots.size(); ++v) {
    const SearchPilot& p = s.variant_pilots[v];
    double variance = 0.0, cost = 0.0;
    for (std::size_t c = 0; c < p.minutes.size(); ++c) {
      variance += p.variances[0][c];
      cost += per_flight + per_minute * p.minutes[c];
    }
    const double value = variance * cost;
    if (v == 0 || value < best_value) {
      if (v > 0) second = std::min(second, best_value);
      best = v;
      best_value = value;
    } else {
      second = std::min(second, value);
    }
  }
  // The scenario must separate the variants clearly for the answer to be known.
  EXPECT_GT(second / best_value, 1.3) << "variant " << best;
  return best;
}

TEST(DesignSearch, FlightVariantThatBuysPowerCheapestIsChosen) {
  // ({per_flight: 2, per_minute: 1} chooses the same, by 1.4: one case keeps the test short.)
  for (const auto& [cost, per_flight, per_minute] :
       {std::tuple<std::string, double, double>{"{per_flight: 1, per_minute: 0}", 1.0, 0.0}}) {
    const Scenario s = LoadScenarioText(VariantSearchYaml(cost), "variants.yaml");
    const DesignSearchSpec spec = ParseDesignSearch(s);
    ASSERT_EQ(spec.variants.size(), 3u);
    const DesignSearch search = RunDesignSearch(s, ParsePlan(s), spec, nullptr);
    ASSERT_EQ(search.variant_pilots.size(), 3u);
    ASSERT_GE(search.chosen, 0) << search.verdict;
    const SearchVerification& c = search.finalists[static_cast<std::size_t>(search.chosen)];
    const std::size_t want = CheapestPowerVariant(search, per_flight, per_minute);
    EXPECT_EQ(static_cast<std::size_t>(c.design.variant), want) << cost << ": " << search.verdict;
    EXPECT_GE(c.joint_low, 0.8) << search.verdict;
    EXPECT_EQ(c.design.variant_name, spec.variants[want].name);
    EXPECT_NE(c.design.name.find(", flight: " + spec.variants[want].name), std::string::npos) << c.design.name;
    // The chosen design is printed with its variant's flight settings (none to add for variant 0).
    EXPECT_NE(search.design_yaml.find("design:"), std::string::npos);
    EXPECT_EQ(search.design_yaml.find("flight:") != std::string::npos, want != 0) << search.design_yaml;
    // Every variant's designs are screened: three times the space of one flight setting.
    EXPECT_EQ(search.screened % 3, 0u);
    // Longer flights cost their minutes.
    EXPECT_GT(search.variant_pilots[2].minutes[0], 2.0 * search.variant_pilots[0].minutes[0]);
  }
}

TEST(DesignSearch, FlightVariantPilotReusesTheFlightsOfCellsItDoesNotChange) {
  const Scenario s = LoadScenarioText(VariantSearchYaml("{per_flight: 0, per_minute: 1}"), "variants.yaml");
  const DesignSearchSpec spec = ParseDesignSearch(s);
  // Cells 0 and 2 (1 m) of "6 laps at 2 m" fly as the scenario does: 12 pilot flights per cell of
  // 4 + 2 + 4 cells, not 3 × 4.
  EXPECT_EQ(spec.variants[1].same_as, (std::vector<int>{0, 1, 0, 1}));
  EXPECT_EQ(SearchPilotFlightCount(s, spec), 12u * (4 + 2 + 4));
  std::size_t flown = 0;
  const DesignSearch search = RunDesignSearch(s, ParsePlan(s), spec, [&](const FlightResult&) { ++flown; });
  // Every flight is flown once: the callback counts the store.
  EXPECT_EQ(flown, search.flights_flown);
  const SearchPilot& p0 = search.variant_pilots[0];
  const SearchPilot& p1 = search.variant_pilots[1];
  for (std::size_t c : {0u, 2u}) {  // the same flights
    EXPECT_EQ(p1.means[0][c], p0.means[0][c]) << c;
    EXPECT_EQ(p1.variances[0][c], p0.variances[0][c]) << c;
    EXPECT_EQ(p1.minutes[c], p0.minutes[c]) << c;
  }
  for (std::size_t c : {1u, 3u}) EXPECT_GT(p1.minutes[c], 2.0 * p0.minutes[c]) << c;  // their own, longer
  // The variant's own flights at 2 m are those of the all-6-laps variant's there (same settings,
  // same stream keys) though flown apart: a flight is a function of its cell, settings and stream.
  for (std::size_t c : {1u, 3u}) EXPECT_EQ(p1.means[0][c], search.variant_pilots[2].means[0][c]) << c;
  // The planner's summary of each variant (doe/flight_variant_outcome.h): its sharing as flown, its
  // best design one of its own, screened on its own pilot.
  ASSERT_EQ(search.variant_outcomes.size(), 3u);
  for (std::size_t v = 0; v < 3; ++v) {
    const FlightVariantOutcome& o = search.variant_outcomes[v];
    EXPECT_EQ(o.name, spec.variants[v].name);
    EXPECT_EQ(o.same_as, spec.variants[v].same_as);
    ASSERT_TRUE(o.best.found) << v;
    EXPECT_NE(o.best.name.find(", flight: " + spec.variants[v].name), std::string::npos) << o.best.name;
    EXPECT_EQ(o.base_design.found, v > 0) << v;
    EXPECT_FALSE(o.summary.empty());
  }
  EXPECT_EQ(search.variant_outcomes[1].cell_settings, (std::vector<std::string>{"", "trajectory.laps: 6", "", "trajectory.laps: 6"}));
  // On one thread (the search above ran on every core) the whole search is the same, to the bit:
  // the flights are keyed by (cell, settings, stream), the decisions by their counts.
  DesignSearchSpec one_thread = spec;
  one_thread.threads = 1;
  const DesignSearch again = RunDesignSearch(s, ParsePlan(s), one_thread, nullptr);
  EXPECT_EQ(again.verdict, search.verdict);
  EXPECT_EQ(again.chosen, search.chosen);
  EXPECT_EQ(again.screened, search.screened);
  EXPECT_EQ(again.flights_flown, search.flights_flown);
  ASSERT_EQ(again.finalists.size(), search.finalists.size());
  for (std::size_t i = 0; i < search.finalists.size(); ++i) {
    EXPECT_EQ(again.finalists[i].design.name, search.finalists[i].design.name) << i;
    EXPECT_EQ(again.finalists[i].analysed, search.finalists[i].analysed) << i;
    EXPECT_EQ(again.finalists[i].joint, search.finalists[i].joint) << i;
  }
  for (std::size_t v = 0; v < search.variant_pilots.size(); ++v) {
    EXPECT_EQ(again.variant_outcomes[v].summary, search.variant_outcomes[v].summary) << v;
    EXPECT_EQ(again.variant_pilots[v].means, search.variant_pilots[v].means) << v;
    EXPECT_EQ(again.variant_pilots[v].variances, search.variant_pilots[v].variances) << v;
  }
}

}  // namespace
}  // namespace vodoe::doe
