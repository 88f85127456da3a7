// The design search over other factor levels (studies.plan.search.levels, doe/design_search.h):
// known answers on the synthetic plan scenario with the noise as a model of the height
// (error_model.noise.source: models, tests/doe/synthetic_plan.h's factors and flights).
//   (a) N = |−3e-4 + 2e-4·h|: 1e-4 at 1 m and at 2 m, 0.5e-4 at 1.25 m — an effect only a middle
//       level shows. Every two-level design has power α for height; the search must fly the level
//       set 1, 1.25, 2 and reach the target.
//   (b) N = 0.75e-4 + 0.25e-4·h: the synthetic plan's 1e-4 / 1.25e-4, linear. The two-level r = 2
//       design (8 flights) reaches 80 %; a three-level design needs more flights for the same power,
//       so the search keeps the two-level one.
// Plus the section's errors at their key, the exact reuse of the base pilot's flights in the
// cells a level set shares with the scenario, and the chosen design's printout: pasted into the
// scenario it builds the design's counts, and `vodoe run`'s model choice is the screening's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <map>
#include <string>

#include "doe/campaign_runner.h"
#include "doe/design.h"
#include "doe/design_search.h"
#include "doe/plan.h"
#include "doe/scenario.h"
#include "doe/yaml_reader.h"
#include "synthetic_levels.h"
#include "synthetic_plan.h"

namespace vodoe::doe {
namespace {

using vodoe::testing::LevelsScenario;

TEST(DesignSearchLevels, AnEffectOnlyAMiddleLevelShowsIsFoundByFlyingTheAddedLevel) {
  // One search for every check (under ASan each ctest process would fly it again).
  const Scenario s = LoadScenarioText(LevelsScenario(-3.0e-4, 2.0e-4, "[1, 1.25, 2]"), "middle.yaml");
  const DesignSearch search = RunDesignSearch(s, ParsePlan(s), ParseDesignSearch(s), nullptr);
  std::cout << search.verdict << "\n";
  ASSERT_EQ(search.level_pilots.size(), 1u);
  // The truth: N equal at the extremes, so height is a null source of every two-level design.
  const SearchPilot& base = search.pilot;
  ASSERT_FALSE(base.truth[0].empty());
  EXPECT_NEAR(base.truth[0][0], base.truth[0][1], 1e-12);
  // Two-level designs have power near α for height: none reaches the target analytically.
  for (const SearchDesign& d : search.front) {
    if (d.level_set < 0) {
      EXPECT_LT(d.joint_high, 0.3) << d.name;
    }
  }
  ASSERT_GE(search.chosen, 0) << search.verdict;
  const SearchVerification& c = search.finalists[static_cast<std::size_t>(search.chosen)];
  EXPECT_EQ(c.design.level_set, 0) << c.design.name;
  EXPECT_EQ(c.design.levels_name, "height 1, 1.25, 2");
  EXPECT_NE(c.design.name.find(", levels: height 1, 1.25, 2"), std::string::npos) << c.design.name;
  EXPECT_EQ(c.decision, "reaches");
  EXPECT_GE(c.joint_low, 0.8) << search.verdict;

  // The printout: a factors: section with the three levels and a design: section; pasted over the
  // scenario's, it builds the design's counts, and `vodoe run` resolves the same ANOVA model.
  EXPECT_NE(search.design_yaml.find("factors:"), std::string::npos) << search.design_yaml;
  EXPECT_NE(search.design_yaml.find("{name: height, unit: m, levels: [1, 1.25, 2]}"), std::string::npos) << search.design_yaml;
  std::string text = s.text;
  const std::size_t factors_at = text.find("factors:\n"), design_at = text.find("design:");
  text = text.substr(0, factors_at) + search.design_yaml + text.substr(text.find('\n', design_at) + 1);
  const Scenario pasted = LoadScenarioText(text, "pasted.yaml");
  const Design built = BuildScenarioDesign(pasted);
  const SearchPilot& own = search.level_pilots[0];
  std::map<std::vector<int>, int> per_cell;
  for (const DesignRun& r : built.runs) {
    std::vector<int> levels;
    for (const FactorSetting& f : r.levels) levels.push_back(f.level_index);
    ++per_cell[levels];
  }
  for (std::size_t cell = 0; cell < own.levels.size(); ++cell) {
    EXPECT_EQ(per_cell[own.levels[cell]], c.design.counts[cell]) << cell << "\n" << search.design_yaml;
  }
  EXPECT_EQ(ResolveAnovaModel(pasted, built), c.design.model);
  EXPECT_EQ(CampaignAnovaModel(pasted, built, c.design.model).TermDf()[0], 2.0);  // height: three levels, 2 df

  // The level set's pilot: in the cells it shares with the scenario (1 m and 2 m) the base pilot's
  // flights exactly (same stream keys), at 1.25 m its own.
  ASSERT_EQ(own.levels.size(), 6u);  // 3 heights × 2 cameras, height fastest
  for (int cam = 0; cam < 2; ++cam) {
    for (const auto& [level, base_level] : {std::pair{0, 0}, std::pair{2, 1}}) {
      const std::size_t at = static_cast<std::size_t>(level + 3 * cam), b = static_cast<std::size_t>(base_level + 2 * cam);
      EXPECT_EQ(own.means[0][at], base.means[0][b]) << at;
      EXPECT_EQ(own.variances[0][at], base.variances[0][b]) << at;
      EXPECT_EQ(own.minutes[at], base.minutes[b]) << at;
    }
    // The middle level's own flights: N half the extremes'.
    const std::size_t mid = static_cast<std::size_t>(1 + 3 * cam);
    EXPECT_NEAR(own.truth[0][mid], 0.5 * own.truth[0][static_cast<std::size_t>(3 * cam)], 1e-12);
    EXPECT_LT(own.means[0][mid], 0.8 * own.means[0][static_cast<std::size_t>(3 * cam)]);
  }
}

TEST(DesignSearchLevels, ALinearEffectKeepsTheCheaperTwoLevelDesign) {
  const Scenario s = LoadScenarioText(LevelsScenario(0.75e-4, 0.25e-4, "[1, 1.5, 2]"), "linear.yaml");
  const DesignSearch search = RunDesignSearch(s, ParsePlan(s), ParseDesignSearch(s), nullptr);
  std::cout << search.verdict << "\n";
  ASSERT_GE(search.chosen, 0) << search.verdict;
  const SearchVerification& c = search.finalists[static_cast<std::size_t>(search.chosen)];
  EXPECT_EQ(c.design.level_set, -1) << c.design.name;
  EXPECT_LE(c.design.flights, 8) << c.design.name;
  EXPECT_GE(c.joint_low, 0.8) << search.verdict;
  EXPECT_EQ(search.design_yaml.find("factors:"), std::string::npos) << search.design_yaml;
  // The level set was flown and screened: the cheapest of its designs whose analytic power
  // reaches the target costs more than the two-level design chosen.
  ASSERT_EQ(search.level_pilots.size(), 1u);
  const std::vector<SearchDesign> three = ScreenDesigns(search.level_pilots[0], search.targets, ParseDesignSearch(s), "auto", 0.05);
  const auto reaching = std::find_if(three.begin(), three.end(), [](const SearchDesign& d) { return d.joint_low >= 0.8; });
  ASSERT_NE(reaching, three.end()) << "no three-level design reaches the target: the case tests nothing";
  EXPECT_GT(reaching->cost, c.design.cost) << reaching->name;
  EXPECT_EQ(reaching->name.rfind("3x2, ", 0), 0u) << reaching->name;
}

TEST(DesignSearchLevels, BadLevelsEntryNamesTheKey) {
  const auto error_of = [&](const std::string& entry, bool cells_source = false) {
    const std::string text =
        cells_source ? vodoe::testing::SyntheticPlanScenario("    search: {levels: [" + entry + "]}\n")
                     : LevelsScenario(1e-4, 0.0, "[1, 2]").substr(0, LevelsScenario(1e-4, 0.0, "[1, 2]").find("studies:")) +
                           "studies:\n  plan:\n    search: {levels: [" + entry + "]}\n";
    try {
      ParseDesignSearch(LoadScenarioText(text, "s.yaml"));
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("{factor: cam, levels: [1, 2, 3]}").find("studies.plan.search.levels[0].factor: 'cam' is qualitative"),
            std::string::npos)
      << error_of("{factor: cam, levels: [1, 2, 3]}");
  EXPECT_NE(error_of("{factor: mass, levels: [1, 2]}").find("'mass' is not a factor"), std::string::npos);
  EXPECT_NE(error_of("{factor: height, levels: [1, x, 2]}").find("expected a finite number, found 'x'"), std::string::npos);
  EXPECT_NE(error_of("{factor: height, levels: [2, 1.5]}").find("ascending"), std::string::npos);
  EXPECT_NE(error_of("{factor: height, levels: [1]}").find("two or more numbers"), std::string::npos);
  EXPECT_NE(error_of("{factor: height, levels: [1, 2]}").find("the scenario's own levels"), std::string::npos);
  EXPECT_NE(error_of("{factor: height, levels: [1, 1.5, 2], extra: 1}").find("extra"), std::string::npos);
  EXPECT_NE(error_of("{factor: height, levels: [1, 1.5, 2]}", true).find("source is cells"), std::string::npos)
      << error_of("{factor: height, levels: [1, 1.5, 2]}", true);
  const Scenario ok = LoadScenarioText(LevelsScenario(1e-4, 0.0, "[1, 1.5, 2]"), "s.yaml");
  const DesignSearchSpec spec = ParseDesignSearch(ok);
  ASSERT_EQ(spec.level_sets.size(), 1u);
  EXPECT_EQ(spec.level_sets[0].name, "height 1, 1.5, 2");
  EXPECT_EQ(spec.level_sets[0].values, (std::vector<double>{1.0, 1.5, 2.0}));
  // pilot_flights in each of the 4 base cells and the 2 new ones (height 1.5).
  EXPECT_EQ(SearchPilotFlightCount(ok, spec), static_cast<std::size_t>(spec.pilot_flights) * 6);
}

}  // namespace
}  // namespace vodoe::doe
