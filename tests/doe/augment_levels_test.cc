// studies.plan.augment (doe/augment_levels.h): the new levels and the curvature prior as parsed,
// and every bad value one ScenarioError naming the file, the key and the rule it broke.
#include <gtest/gtest.h>

#include <string>

#include "doe/augment_levels.h"
#include "doe/scenario.h"
#include "doe/yaml_reader.h"

namespace vodoe::doe {
namespace {

std::string Text(const std::string& augment) {
  return "name: t\nfactors:\n  - {name: height, unit: m, levels: [1, 2]}\n  - {name: light, unit: lx, levels: [100, 250]}\n"
         "  - {name: yf, levels: [\"no\", \"yes\"]}\nstudies:\n  plan:\n    responses: [N_x, N_y]\n    sources: [height]\n" +
         augment;
}

AugmentLevels Parse(const std::string& augment) {
  return ParseAugmentLevels(LoadScenarioText(Text(augment), "s.yaml"), {"N_x", "N_y"});
}

TEST(AugmentLevels, NewLevelsAndTheCurvaturePriorAsWritten) {
  EXPECT_TRUE(Parse("").sets.empty());
  EXPECT_EQ(Parse("").curvature_sd, std::vector<double>({0.0, 0.0}));
  const AugmentLevels l = Parse("    augment:\n      levels: [{factor: light, levels: [400, 550]}, {factor: height, levels: [1.5]}]\n"
                                "      curvature_sd: {N_y: 2.5e-5}\n");
  ASSERT_EQ(l.sets.size(), 2u);
  EXPECT_EQ(l.sets[0].factor, 1u);
  EXPECT_EQ(l.sets[0].values, std::vector<double>({400, 550}));
  EXPECT_EQ(l.sets[0].labels, std::vector<std::string>({"400", "550"}));
  EXPECT_EQ(l.sets[0].low, 100.0);
  EXPECT_EQ(l.sets[0].high, 250.0);
  EXPECT_EQ(l.sets[0].name, "light 400, 550");
  EXPECT_EQ(l.sets[0].factors[1].labels, std::vector<std::string>({"100", "250", "400", "550"}));
  EXPECT_EQ(l.sets[1].name, "height 1.5");
  EXPECT_EQ(l.sets[1].factors[0].labels, std::vector<std::string>({"1", "1.5", "2"}));  // ascending, for the factors: section
  EXPECT_EQ(l.curvature_sd, std::vector<double>({0.0, 2.5e-5}));
}

TEST(AugmentLevels, BadValuesNameTheKey) {
  const auto refused = [](const std::string& augment, const std::string& text) {
    try {
      Parse("    augment: " + augment + "\n");
      ADD_FAILURE() << "accepted " << augment;
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find("s.yaml:"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  refused("{levels: [{factor: speed, levels: [3]}]}", "studies.plan.augment.levels[0].factor: 'speed' is not a factor of the scenario");
  refused("{levels: [{factor: yf, levels: [1]}]}",
          "studies.plan.augment.levels[0].factor: 'yf' is qualitative; a new level needs a number to place it on the pilot's "
          "straight line");
  refused("{levels: [{factor: height, levels: [1.5, 2]}]}",
          "studies.plan.augment.levels[0].levels[1]: 2 is already a level of 'height' the pilot flies; give a new one");
  refused("{levels: [{factor: light, levels: [dark]}]}", "studies.plan.augment.levels[0].levels[0]: expected a finite number, found 'dark'");
  refused("{levels: [{factor: light, levels: [500, 400]}]}",
          "studies.plan.augment.levels[0].levels[1]: expected levels in ascending order, each once; 400 follows 500");
  refused("{levels: [{factor: light, levels: []}]}",
          "studies.plan.augment.levels[0].levels: expected a list of one or more new levels, e.g. [1.5]");
  refused("{levels: [{factor: light}]}", "studies.plan.augment.levels[0]: the required key 'levels' is missing");
  refused("{levels: [{factor: light, levels: [400]}, {factor: light, levels: [400]}]}", "the new levels light 400 are listed twice");
  refused("{levels: []}", "studies.plan.augment.levels: expected a list of {factor: NAME, levels: [v1, …]} entries");
  refused("{curvature_sd: {N_x: 1}}", "studies.plan.augment.levels: expected a list of {factor: NAME, levels: [v1, …]} entries");
  refused("{levels: [{factor: light, levels: [400]}], curvature_sd: {K_x: 1}}",
          "studies.plan.augment.curvature_sd.K_x: 'K_x' is not one of studies.plan.responses (N_x, N_y)");
  refused("{levels: [{factor: light, levels: [400]}], curvature_sd: {N_x: -1}}",
          "studies.plan.augment.curvature_sd.N_x: expected a finite standard deviation ≥ 0 in the response's units");
  refused("{levels: [{factor: light, levels: [400]}], curvature_sd: {N_x: wide}}", "studies.plan.augment.curvature_sd.N_x: expected");
  refused("{levels: [{factor: light, levels: [400]}], curvature: 1}", "studies.plan.augment: unknown key 'curvature'");
  refused("[1, 2]", "studies.plan.augment: expected a mapping");
}

}  // namespace
}  // namespace vodoe::doe
