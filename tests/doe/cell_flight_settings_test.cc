// Per-cell flight settings (flight.cells, doe/scenario_sections.h; FlightOptionsOf in
// doe/flight_setup.h) on the small campaign (tests/doe/small_campaign.h, 2^2 of height × TAV
// 0.4 / 0.6 rad/s, one lap): a cell whose entry sets 3 laps flies exactly the flight of a scenario
// with 3 laps everywhere (same duration, same fitted noise terms, bit for bit), the other cells
// the flight of the 1-lap scenario; the extra two laps at TAV 0.6 add 2 · 2π/0.6 s (the circle's
// closed form); under flight.reuse: cell the shared path is keyed by the entry, so the same
// design point with other settings flies a path of its own; a bad entry is one error at
// file:line:column naming the key.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "doe/campaign_runner.h"
#include "doe/design.h"
#include "doe/design_search.h"
#include "doe/flight_reuse.h"
#include "doe/flight_setup.h"
#include "doe/plan.h"
#include "doe/scenario.h"
#include "doe/yaml_reader.h"
#include "small_campaign.h"
#include "synthetic_plan.h"

namespace vodoe::doe {
namespace {

// The small campaign with `laps` laps and, after its flight section's trajectory, `extra` lines.
std::string SmallWith(const std::string& laps, const std::string& extra) {
  std::string text = vodoe::testing::kSmallCampaignYaml;
  const std::string from = "trajectory: {laps: 1,";
  text.replace(text.find(from), from.size(), "trajectory: {laps: " + laps + ",");
  const std::string at = "error_model:\n";
  text.insert(text.find(at), extra);
  return text;
}

const char* const kThreeLapsAtFast = "  cells:\n    - {levels: {tav: 0.6}, trajectory: {laps: 3}}\n";

std::string ErrorOf(const std::string& extra) {
  try {
    LoadScenarioText(SmallWith("1", extra), "cells.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "no error";
}

TEST(CellFlightSettings, EntriesAreReadOverTheFlightSectionAndMatchTheirCells) {
  const Scenario s = LoadScenarioText(SmallWith("1", kThreeLapsAtFast + std::string("    - {levels: {height: 2, tav: 0.6}, "
                                                                                     "trajectory: {laps: 5}}\n")),
                                      "cells.yaml");
  ASSERT_EQ(s.simulation.cell_flights.size(), 2u);
  const Design d = BuildScenarioDesign(s);
  for (const DesignRun& run : d.runs) {
    const int height = run.levels[0].level_index, tav = run.levels[1].level_index;
    const int want = tav == 0 ? -1 : height == 1 ? 1 : 0;  // the last matching entry
    EXPECT_EQ(CellFlightIndex(s, run), want) << run.design_point;
    const sim::FlightOptions& o = FlightOptionsOf(s, run);
    EXPECT_EQ(o.trajectory.laps, want < 0 ? 1 : want == 0 ? 3 : 5);
    EXPECT_EQ(o.trajectory.hover_time, 0.5);  // the flight section's other keys are kept
    EXPECT_EQ(o.physics_rate, 250);
  }
}

TEST(CellFlightSettings, BadEntriesAreOneErrorAtTheirKey) {
  EXPECT_NE(ErrorOf("  cells:\n    - {levels: {speed: 1}, trajectory: {laps: 3}}\n")
                .find("cells.yaml:12:24: flight.cells[0].levels.speed: 'speed' is not a factor of the scenario (factors: "
                      "height, tav)"),
            std::string::npos)
      << ErrorOf("  cells:\n    - {levels: {speed: 1}, trajectory: {laps: 3}}\n");
  EXPECT_NE(ErrorOf("  cells:\n    - {levels: {tav: 0.5}, trajectory: {laps: 3}}\n")
                .find("flight.cells[0].levels.tav: '0.5' is not a level of factor 'tav' (levels: 0.4, 0.6)"),
            std::string::npos);
  EXPECT_NE(ErrorOf("  cells:\n    - {levels: {tav: 0.6}, reuse: cell}\n")
                .find("flight.cells[0].reuse: a flight.cells entry sets what a cell's flight is, not how the campaign flies"),
            std::string::npos);
  EXPECT_NE(ErrorOf("  cells:\n    - {levels: {tav: 0.6}, vo: {rate: 30}}\n").find("flight.cells[0].vo: the sensor rates"),
            std::string::npos);
  EXPECT_NE(ErrorOf("  cells:\n    - {levels: {tav: 0.6}, trajectry: {laps: 3}}\n").find("trajectry"), std::string::npos);
  EXPECT_NE(ErrorOf("  cells:\n    - {levels: {tav: 0.6}, trajectory: {laps: -1}}\n").find("flight.cells[0].trajectory"),
            std::string::npos)
      << ErrorOf("  cells:\n    - {levels: {tav: 0.6}, trajectory: {laps: -1}}\n");
  EXPECT_NE(ErrorOf("  cells:\n    - {trajectory: {laps: 3}}\n").find("flight.cells[0]"), std::string::npos);
  EXPECT_NE(ErrorOf("  cells: []\n").find("flight.cells: expected a list"), std::string::npos);
}

TEST(CellFlightSettings, ACellFliesTheFlightOfItsSettingsAndTheOthersTheFlightSections) {
  for (const char* reuse : {"", "  reuse: cell\n"}) {
    SCOPED_TRACE(reuse);
    const Scenario mixed = LoadScenarioText(SmallWith("1", reuse + std::string(kThreeLapsAtFast)), "mixed.yaml");
    const Scenario one = LoadScenarioText(SmallWith("1", reuse), "one.yaml");
    const Scenario three = LoadScenarioText(SmallWith("3", reuse), "three.yaml");
    const Design d = BuildScenarioDesign(mixed);
    CampaignRunOptions o;
    o.campaigns = 1;
    o.threads = 2;
    const std::vector<FlightResult> a = RunFlights(mixed, d, o, {}, nullptr), b = RunFlights(one, d, o, {}, nullptr),
                                    c = RunFlights(three, d, o, {}, nullptr);
    ASSERT_EQ(a.size(), 4u);
    for (std::size_t i = 0; i < a.size(); ++i) {
      const bool fast = d.runs[static_cast<std::size_t>(a[i].run - 1)].levels[1].level_index == 1;
      const FlightResult& same = fast ? c[i] : b[i];
      SCOPED_TRACE("design point " + std::to_string(a[i].design_point));
      EXPECT_EQ(a[i].duration, same.duration);
      EXPECT_EQ(a[i].vo_samples, same.vo_samples);
      EXPECT_EQ(a[i].tracking_rms, same.tracking_rms);
      for (int k = 0; k < kAxes; ++k) EXPECT_EQ(a[i].noise[k].fit.n, same.noise[k].fit.n);
      if (fast) {
        // Two more laps of the circle at 0.6 rad/s: 2 · 2π / 0.6 s (to the VO sample interval).
        EXPECT_NEAR(a[i].duration - b[i].duration, 2.0 * 2.0 * std::numbers::pi / 0.6, 0.1);
      }
    }
  }
}

TEST(CellFlightSettings, ASharedPathIsKeyedByTheCellsSettings) {
  const Scenario s = LoadScenarioText(SmallWith("1", "  reuse: cell\n" + std::string(kThreeLapsAtFast)), "cells.yaml");
  const Design d = BuildScenarioDesign(s);
  SharedFlightPaths paths(s.simulation.flight, s.simulation.reuse);
  std::size_t fast = 0;
  while (d.runs[fast].levels[1].level_index != 1) ++fast;
  const sim::FlightSpec spec = CampaignFlightSpec(s, d, {0, static_cast<int>(fast)});
  const auto own = paths.PathOf(spec, FlightOptionsOf(s, d.runs[fast]), CellFlightIndex(s, d.runs[fast]));
  const auto base = paths.PathOf(spec);  // the same design point and replicate, the flight section's settings
  EXPECT_EQ(paths.Flown(), 2);
  EXPECT_NE(own->duration, base->duration);
  EXPECT_EQ(paths.PathOf(spec, FlightOptionsOf(s, d.runs[fast]), 0), own);  // asked again: the one path
  EXPECT_EQ(paths.Flown(), 2);
}

// The design search's pilot flies the cells' settings too, so its costs price them: on the synthetic
// plan scenario (fixed TAV 1 rad/s) the cells at cam 'b' fly 3 laps instead of 1, 2 · 2π s longer.
TEST(CellFlightSettings, TheSearchPilotFliesAndPricesTheCellsSettings) {
  std::string text = vodoe::testing::SyntheticPlanScenario(
      "    responses: [N_x]\n    sources: [height]\n"
      "    search: {max_replicates: 2, pair_max_replicates: 0, pilot_flights: 4, finalists: 1, batch: 10, max_campaigns: 10}\n");
  const std::string at = "error_model:\n";
  text.insert(text.find(at), "  cells:\n    - {levels: {cam: b}, trajectory: {laps: 3}}\n");
  const Scenario s = LoadScenarioText(text, "search.yaml");
  const DesignSearch search = RunDesignSearch(s, ParsePlan(s), ParseDesignSearch(s), nullptr);
  ASSERT_EQ(search.pilot.minutes.size(), 4u);
  for (int c = 0; c < 4; ++c) {
    const bool b = search.pilot.levels[static_cast<std::size_t>(c)][1] == 1;
    if (!b) continue;
    EXPECT_NEAR((search.pilot.minutes[static_cast<std::size_t>(c)] - search.pilot.minutes[static_cast<std::size_t>(c - 2)]) * 60.0,
                2.0 * 2.0 * std::numbers::pi, 0.1)
        << c;
  }
}

}  // namespace
}  // namespace vodoe::doe
