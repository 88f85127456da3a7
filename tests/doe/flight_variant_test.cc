// The flight variants of the design search (doe/flight_variant.h): a variant's settings read over
// the scenario's flight section and replacing its flight.cells, the cells it flies as an earlier
// variant does marked for sharing, the variant's flight: section, and bad entries named at their
// key with file:line:column.
#include <gtest/gtest.h>

#include <string>

#include "doe/flight_setup.h"
#include "doe/flight_variant.h"
#include "doe/scenario.h"
#include "doe/yaml_reader.h"

namespace vodoe::doe {
namespace {

// Two two-level factors (height first: cells 1 and 3 are at 2 m), flight.cells giving 3 laps at 2 m.
std::string Scenario(const std::string& variants) {
  return "factors:\n"
         "  - {name: height, unit: m, levels: [1, 2]}\n"
         "  - {name: tav, unit: rad/s, levels: [0.2, 0.6]}\n"
         "flight:\n"
         "  trajectory: {laps: 2}\n"
         "  cells:\n"
         "    - {levels: {height: 2}, trajectory: {laps: 3}}\n"
         "studies:\n"
         "  plan:\n"
         "    search:\n"
         "      flight_variants:\n" +
         variants;
}

TEST(FlightVariant, SettingsOverTheFlightSectionAndTheCellsTheyShare) {
  const doe::Scenario s = LoadScenarioText(
      Scenario("        - {name: \"6 laps at TAV 0.6\", cells: [{levels: {tav: 0.6}, trajectory: {laps: 6}}]}\n"
               "        - {name: \"3 laps\", trajectory: {laps: 3}}\n"
               "        - {name: same cells, cells: [{levels: {height: 2}, trajectory: {laps: 3}}]}\n"),
      "v.yaml");
  const std::vector<FlightVariant> v = ParseFlightVariants(s);
  ASSERT_EQ(v.size(), 4u);
  EXPECT_EQ(v[0].name, "the scenario's flight");
  EXPECT_EQ(v[0].yaml, "");
  // Variant 1 replaces flight.cells: 6 laps at TAV 0.6 (cells 2, 3), the flight section's 2 elsewhere.
  const Design d = BuildDesign(s.factors, s.design, s.seed);
  for (const DesignRun& run : d.runs) {
    const int cell = run.levels[0].level_index + 2 * run.levels[1].level_index;
    const int laps0 = FlightOptionsOf(v[0].scenario, run).trajectory.laps;
    const int laps1 = FlightOptionsOf(v[1].scenario, run).trajectory.laps;
    const int laps2 = FlightOptionsOf(v[2].scenario, run).trajectory.laps;
    EXPECT_EQ(laps0, run.levels[0].level_index == 1 ? 3 : 2) << cell;
    EXPECT_EQ(laps1, run.levels[1].level_index == 1 ? 6 : 2) << cell;
    // Variant 2 keeps the scenario's cells (3 laps at 2 m) over its own flight section (3 laps).
    EXPECT_EQ(laps2, 3) << cell;
  }
  // Sharing: variant 1 flies cell 0 (1 m, TAV 0.2) as the scenario does; cell 1 (2 m, TAV 0.2)
  // flies 2 laps there against the scenario's 3, so it is its own. Variant 2 sets a flight-section
  // key: nothing shared. Variant 3 spells the scenario's flight.cells: every cell shared.
  EXPECT_EQ(v[0].same_as, (std::vector<int>{0, 0, 0, 0}));
  EXPECT_EQ(v[1].same_as, (std::vector<int>{0, 1, 1, 1}));
  EXPECT_EQ(v[2].same_as, (std::vector<int>{2, 2, 2, 2}));
  EXPECT_EQ(v[3].same_as, (std::vector<int>{0, 0, 0, 0}));
  // The variant as a flight section to paste.
  EXPECT_NE(v[1].yaml.find("flight:"), std::string::npos);
  EXPECT_NE(v[1].yaml.find("    - {levels: {tav: 0.6}, trajectory: {laps: 6}}"), std::string::npos) << v[1].yaml;
  EXPECT_NE(v[2].yaml.find("  trajectory: {laps: 3}"), std::string::npos) << v[2].yaml;
}

// What the planner's page says a variant changes: its own keys and entries with the cells they
// reach, and per cell what it flies over the flight section (the entry's keys over the variant's).
TEST(FlightVariant, ChangesAndCellSettingsNameTheKeysAndTheCellsTheyReach) {
  const doe::Scenario s = LoadScenarioText(
      Scenario("        - {name: \"6 laps at TAV 0.6\", cells: [{levels: {tav: 0.6}, trajectory: {laps: 6}}]}\n"
               "        - {name: \"4 laps\", trajectory: {laps: 4, hover_time: 2}}\n"),
      "v.yaml");
  const std::vector<FlightVariant> v = ParseFlightVariants(s);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_TRUE(v[0].changes.empty());
  EXPECT_EQ(v[0].key, "flight");
  // Cells in standard order (height fastest): 1 and 3 are at 2 m, 2 and 3 at TAV 0.6.
  EXPECT_EQ(v[0].cell_settings, (std::vector<std::string>{"", "trajectory.laps: 3", "", "trajectory.laps: 3"}));
  EXPECT_EQ(v[1].key, "studies.plan.search.flight_variants[0]");
  EXPECT_TRUE(v[1].own_cells);
  EXPECT_EQ(v[1].changes, (std::vector<std::string>{"trajectory.laps: 6 at tav 0.6 (2 of 4 cells)",
                                                     "the scenario's flight.cells replaced by these"}));
  EXPECT_EQ(v[1].cell_settings, (std::vector<std::string>{"", "", "trajectory.laps: 6", "trajectory.laps: 6"}));
  // Variant 2 keeps the scenario's entry (3 laps at 2 m), read over its own keys.
  EXPECT_FALSE(v[2].own_cells);
  EXPECT_EQ(v[2].changes,
            (std::vector<std::string>{"trajectory.laps: 4, trajectory.hover_time: 2 in every cell (over the flight section)"}));
  EXPECT_EQ(v[2].cell_settings[0], "trajectory.laps: 4, trajectory.hover_time: 2");
  EXPECT_EQ(v[2].cell_settings[1], "trajectory.laps: 3, trajectory.hover_time: 2");
}

TEST(FlightVariant, BadEntryNamesTheKeyWithFileLineAndColumn) {
  const auto error_of = [](const std::string& variants) {
    try {
      ParseFlightVariants(LoadScenarioText(Scenario(variants), "v.yaml"));
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // Line 12, the first entry; the key's column.
  EXPECT_EQ(error_of("        - {name: a, trajectroy: {laps: 6}}\n").rfind("v.yaml:12:", 0), 0u);
  EXPECT_NE(error_of("        - {name: a, trajectroy: {laps: 6}}\n").find("unknown key 'trajectroy'"), std::string::npos);
  EXPECT_NE(error_of("        - {name: a, trajectory: {laps: 0}}\n").find("flight_variants[0].trajectory"),
            std::string::npos);
  EXPECT_NE(error_of("        - {trajectory: {laps: 6}}\n").find("flight_variants[0]: the required key 'name'"),
            std::string::npos)
      << error_of("        - {trajectory: {laps: 6}}\n");
  EXPECT_NE(error_of("        - {name: a, trajectory: {laps: 6}}\n        - {name: a, trajectory: {laps: 4}}\n")
                .find("flight_variants[1].name: expected a name no other variant has"),
            std::string::npos);
  EXPECT_NE(error_of("        - {name: a, reuse: none}\n").find("reuse in the flight section"), std::string::npos);
  EXPECT_NE(error_of("        - {name: a, cells: [{levels: {speed: 1}, trajectory: {laps: 6}}]}\n")
                .find("flight_variants[0].cells[0].levels.speed: 'speed' is not a factor"),
            std::string::npos)
      << error_of("        - {name: a, cells: [{levels: {speed: 1}, trajectory: {laps: 6}}]}\n");
  EXPECT_NE(error_of("        - {name: a}\n").find("expected flight settings over the scenario's"), std::string::npos);
}

}  // namespace
}  // namespace vodoe::doe
