// The checks made before a campaign flies (doe/campaign_checks.h): a too-long flight is named at
// the key that makes it long where that key is written — a flight.cells entry, a design search's
// flight variant, or the flight section a cell inherits — with file:line:column; the work of the
// longest flight is each cell's own (6 laps in one cell: 5 · 2π/TAV s longer than 1 lap, the
// thesis trajectory's turn time); LocateInScenario follows list indices.
#include "doe/campaign_checks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "doe/flight_variant.h"
#include "doe/small_campaign.h"

namespace vodoe::doe {
namespace {

// The small campaign (height 1/2 m first, TAV 0.4/0.6 rad/s; 1 lap) with `cells` as its flight.cells
// (inserted after the trajectory, so its first entry is on line 12) and `tail` after it.
std::string Small(const std::string& cells, const std::string& tail = "") {
  std::string y = testing::kSmallCampaignYaml;
  const std::string end = "ramp_time: 1.5}\n";
  y.insert(y.find(end) + end.size(), cells.empty() ? std::string() : "  cells:\n" + cells);
  return y + tail;
}

std::string LimitErrorOf(const Scenario& s, const FlightSettingsKeys& keys = {}) {
  try {
    CheckFlightWork(s, BuildScenarioDesign(s), ScenarioLimits(s), keys);
  } catch (const ResourceLimitError& e) {
    return e.what();
  }
  return "no error";
}

TEST(CampaignChecks, TooLongFlightOfACellIsNamedAtItsEntry) {
  const Scenario s = LoadScenarioText(Small("    - {levels: {height: 2}, trajectory: {laps: 1e9}}\n"), "cells.yaml");
  const std::string e = LimitErrorOf(s);
  // Run 2 is the first at 2 m; the key "laps" of the entry on line 12, column 42.
  EXPECT_EQ(e.rfind("cells.yaml:12:42: flight.cells[0].trajectory.laps: the flight of run 2 would last", 0), 0u) << e;
  EXPECT_NE(e.find("(mostly from laps 1e+09 at TAV 0.4 rad/s)"), std::string::npos) << e;
}

TEST(CampaignChecks, TooLongKeyACellInheritsIsNamedInTheFlightSection) {
  // The entry sets laps only; the hover time that makes every flight long is the flight section's.
  std::string y = Small("    - {levels: {height: 2}, trajectory: {laps: 2}}\n");
  y.replace(y.find("hover_time: 0.5"), 15, "hover_time: 1e9");
  const std::string e = LimitErrorOf(LoadScenarioText(y, "hover.yaml"));
  EXPECT_EQ(e.rfind("hover.yaml:9:25: flight.trajectory.hover_time: the flight of run 1 would last", 0), 0u) << e;
}

TEST(CampaignChecks, TooLongFlightOfAFlightVariantIsNamedAtTheVariant) {
  const Scenario s = LoadScenarioText(
      Small("", "studies:\n  plan:\n    search:\n      flight_variants:\n"
                "        - {name: ok, trajectory: {laps: 2}}\n"
                "        - {name: long, cells: [{levels: {tav: 0.6}, trajectory: {laps: 1e9}}]}\n"
                "        - {name: hover, trajectory: {hover_time: 1e9}}\n"),
      "variants.yaml");
  const std::vector<FlightVariant> v = ParseFlightVariants(s);
  ASSERT_EQ(v.size(), 4u);
  const auto keys = [](const FlightVariant& fv) {
    return FlightSettingsKeys{.sections = {fv.key, "flight"}, .cells = fv.own_cells ? fv.key + ".cells" : "flight.cells"};
  };
  EXPECT_EQ(LimitErrorOf(v[1].scenario, keys(v[1])), "no error");
  const std::string cells = LimitErrorOf(v[2].scenario, keys(v[2]));
  EXPECT_EQ(cells.rfind("variants.yaml:24:66: studies.plan.search.flight_variants[1].cells[0].trajectory.laps: the flight of "
                        "run 3 would last",
                        0),
            0u)
      << cells;
  const std::string hover = LimitErrorOf(v[3].scenario, keys(v[3]));
  EXPECT_EQ(hover.rfind("variants.yaml:25:38: studies.plan.search.flight_variants[2].trajectory.hover_time:", 0), 0u) << hover;
}

TEST(CampaignChecks, FlightWorkIsThatOfEachCellsOwnFlight) {
  const Scenario one = LoadScenarioText(Small(""), "one.yaml");
  const Scenario six = LoadScenarioText(Small("    - {levels: {height: 2}, trajectory: {laps: 6}}\n"), "six.yaml");
  const FlightWork a = CheckFlightWork(one, BuildScenarioDesign(one), ScenarioLimits(one));
  const FlightWork b = CheckFlightWork(six, BuildScenarioDesign(six), ScenarioLimits(six));
  // The longest flight is at 2 m and TAV 0.4 in both: five more turns of 2π/0.4 s.
  constexpr double kPi = 3.141592653589793;
  EXPECT_NEAR(b.seconds - a.seconds, 5.0 * 2.0 * kPi / 0.4, 1e-6);
  EXPECT_NEAR(b.vo_samples / a.vo_samples, b.seconds / a.seconds, 1e-12);
}

TEST(CampaignChecks, LocateInScenarioFollowsListIndices) {
  const Scenario s = LoadScenarioText(Small("    - {levels: {height: 2}, trajectory: {laps: 3}}\n"
                                            "    - {levels: {tav: 0.6}, trajectory: {laps: 4}}\n"),
                                      "loc.yaml");
  EXPECT_EQ(LocateInScenario(s, "flight.cells[1].trajectory.laps: too long."), "loc.yaml:13:41: flight.cells[1].trajectory.laps: too long.");
  // An index the file lacks: the list's key, as before indices were read.
  EXPECT_EQ(LocateInScenario(s, "flight.cells[7].trajectory.laps: x"), "loc.yaml:11:3: flight.cells[7].trajectory.laps: x");
  EXPECT_EQ(LocateInScenario(s, "nothing.here: x"), "loc.yaml: nothing.here: x");
}

}  // namespace
}  // namespace vodoe::doe
