// Scenario files: the embedded thesis scenario, and one clear error naming the place for
// every malformed or inconsistent file.
#include <gtest/gtest.h>

#include "doe/scenario.h"
#include "doe/yaml_reader.h"

namespace vodoe::doe {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    LoadScenarioText(text, "bad.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

const char* const kGood =
    "seed: 5\n"
    "factors:\n"
    "  - {name: height, unit: m, levels: [1, 2]}\n"
    "  - {name: yf, levels: [\"no\", \"yes\"]}\n"
    "design:\n"
    "  type: full\n"
    "  replicates: 2\n";

TEST(Scenario, EmbeddedThesisScenarioHasTheFourFactorsOfTable11) {
  const Scenario s = LoadEmbeddedScenario("thesis");
  ASSERT_EQ(s.factors.size(), 4u);
  EXPECT_EQ(s.factors[0].name, "height");
  EXPECT_EQ(s.factors[0].unit, "m");
  EXPECT_EQ(s.factors[1].values, (std::vector<double>{0.2, 0.6}));
  EXPECT_EQ(s.factors[2].kind, FactorKind::kQualitative);
  EXPECT_EQ(s.factors[2].labels, (std::vector<std::string>{"no", "yes"}));
  EXPECT_EQ(s.factors[3].unit, "lx");
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.design.type, DesignType::kFull);
  EXPECT_TRUE(s.design.randomize);
}

TEST(Scenario, ValidFileLoadsWithItsValues) {
  const Scenario s = LoadScenarioText(kGood, "good.yaml");
  EXPECT_EQ(s.seed, 5u);
  EXPECT_EQ(s.design.replicates, 2);
  EXPECT_EQ(s.factors[1].kind, FactorKind::kQualitative);
}

TEST(Scenario, StudiesSectionIsReadAndAbsentMeansNoStudy) {
  EXPECT_FALSE(LoadScenarioText(kGood, "good.yaml").studies.power.has_value());
  const Scenario s = LoadScenarioText(std::string(kGood) + "studies:\n  power: {campaigns: 7, replicates: [2, 3]}\n",
                                      "studies.yaml");
  ASSERT_TRUE(s.studies.power.has_value());
  EXPECT_EQ(s.studies.power->campaigns, 7);
  EXPECT_EQ(s.studies.power->replicates, (std::vector<int>{2, 3}));
}

TEST(Scenario, QuotedNumbersAreQualitativeLevels) {
  const Scenario s = LoadScenarioText("factors:\n  - {name: cam, levels: [\"1\", \"2\"]}\n", "q.yaml");
  EXPECT_EQ(s.factors[0].kind, FactorKind::kQualitative);
}

TEST(ScenarioErrors, UnknownKeyNamesFileLineColumnAndKey) {
  const std::string e = ErrorOf(std::string(kGood) + "  replicate: 3\n");
  EXPECT_NE(e.find("bad.yaml:8:3"), std::string::npos) << e;
  EXPECT_NE(e.find("design"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'replicate'"), std::string::npos) << e;
  const std::string top = ErrorOf(std::string(kGood) + "sed: 3\n");
  EXPECT_NE(top.find("bad.yaml:8:1: unknown key 'sed'"), std::string::npos) << top;
}

TEST(ScenarioErrors, OneLevelFactorIsRefused) {
  const std::string e = ErrorOf("factors:\n  - {name: height, levels: [1]}\n");
  EXPECT_NE(e.find("bad.yaml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("factors[0].levels"), std::string::npos) << e;
  EXPECT_NE(e.find("two or more"), std::string::npos) << e;
}

TEST(ScenarioErrors, DuplicateFactorIsRefused) {
  const std::string e = ErrorOf("factors:\n  - {name: a, levels: [1, 2]}\n  - {name: a, levels: [3, 4]}\n");
  EXPECT_NE(e.find("bad.yaml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("defined twice"), std::string::npos) << e;
}

TEST(ScenarioErrors, MalformedYamlGivesTheLine) {
  const std::string e = ErrorOf("seed: 1\nfactors: [\n  {name: a\n");
  EXPECT_NE(e.find("bad.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("malformed YAML"), std::string::npos) << e;
}

TEST(ScenarioErrors, WrongTypesAndInconsistentDesignsNameTheKey) {
  EXPECT_NE(ErrorOf("seed: one\nfactors:\n  - {name: a, levels: [1, 2]}\n").find("seed: expected a non-negative whole number"),
            std::string::npos);
  EXPECT_NE(ErrorOf("factors:\n  - {name: a, levels: [1, 2]}\ndesign: {type: half}\n").find("design.type"),
            std::string::npos);
  EXPECT_NE(ErrorOf("factors:\n  - {name: a, levels: [1, 2]}\n  - {name: b, levels: [1, 2]}\n"
                    "design: {type: fractional, fraction: 1, generators: [\"B = A\", \"C = A\"]}\n")
                .find("needs 1 generators"),
            std::string::npos);
  EXPECT_NE(ErrorOf("factors:\n  - {name: a, levels: [1, 2], kind: quantitative}\n  - {name: b, levels: [x, 2], kind: quantitative}\n")
                .find("numeric levels"),
            std::string::npos);
  EXPECT_NE(ErrorOf("factors:\n  - {name: a, levels: [1, 2]}\ndesign: {replicates: 0}\n").find("design.replicates"),
            std::string::npos);
}

TEST(Scenario, PerCellReplicatesAreReadByLabelOrValue) {
  const Scenario s = LoadScenarioText(
      "factors:\n  - {name: height, unit: m, levels: [1, 2]}\n  - {name: tav, unit: rad/s, levels: [0.2, 0.6]}\n"
      "design:\n  replicates:\n    default: 2\n    cells:\n      - {levels: {tav: 0.60}, replicates: 4}\n"
      "      - {levels: {tav: 0.6, height: 2}, replicates: 3}\n",
      "cells.yaml");
  EXPECT_EQ(s.design.replicates, 2);
  ASSERT_EQ(s.design.cell_replicates.size(), 2u);
  EXPECT_EQ(s.design.cell_replicates[0].levels, (std::vector<std::pair<int, int>>{{1, 1}}));
  EXPECT_EQ(s.design.cell_replicates[1].levels, (std::vector<std::pair<int, int>>{{1, 1}, {0, 1}}));
  EXPECT_EQ(BuildScenarioDesign(s).runs.size(), 2u * 2u + 4u + 3u);
}

TEST(ScenarioErrors, PerCellReplicatesNameTheFactorOrLevelThatIsWrong) {
  const std::string head = "factors:\n  - {name: height, levels: [1, 2]}\n  - {name: tav, levels: [0.2, 0.6]}\n";
  const std::string unknown_factor =
      ErrorOf(head + "design:\n  replicates: {default: 1, cells: [{levels: {tva: 0.6}, replicates: 2}]}\n");
  EXPECT_NE(unknown_factor.find("bad.yaml:5:"), std::string::npos) << unknown_factor;
  EXPECT_NE(unknown_factor.find("'tva' is not a factor of the scenario (factors: height, tav)"), std::string::npos)
      << unknown_factor;
  const std::string unknown_level =
      ErrorOf(head + "design:\n  replicates: {default: 1, cells: [{levels: {tav: 0.4}, replicates: 2}]}\n");
  EXPECT_NE(unknown_level.find("'0.4' is not a level of factor 'tav' (levels: 0.2, 0.6)"), std::string::npos) << unknown_level;
  EXPECT_NE(ErrorOf(head + "design:\n  replicates: {default: 1, cells: [{levels: {tav: 0.6}, replicates: 0}]}\n")
                .find("design.replicates.cells[0].replicates: must be 1 or more"),
            std::string::npos);
  EXPECT_NE(ErrorOf(head + "design:\n  replicates: {default: 1, cell: []}\n").find("design.replicates"), std::string::npos);
}

TEST(ScenarioErrors, NoFactorsIsRefused) {
  EXPECT_NE(ErrorOf("seed: 1\n").find("factors"), std::string::npos);
  EXPECT_NE(ErrorOf("- 1\n- 2\n").find("must be a YAML mapping"), std::string::npos);
}

}  // namespace
}  // namespace vodoe::doe
