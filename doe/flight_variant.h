// A flight setting the design search explores (studies.plan.search.flight_variants): laps or
// flight duration per factor level, read like the scenario's flight section and flight.cells.
//
//   studies:
//     plan:
//       search:
//         flight_variants:
//           - name: "6 laps at TAV 0.6"
//             cells: [{levels: {tav: 0.6}, trajectory: {laps: 6}}]
//           - {name: "longer circles", trajectory: {circle_time: 62.83}}
//
// A variant's keys other than `name` and `cells` are read over the scenario's flight section (as
// a flight.cells entry is: what a flight is, not how the campaign flies); its `cells` replace the
// scenario's flight.cells (without `cells` the scenario's entries are kept, read over the
// variant's flight section). Variant 0 is the scenario's own flight.
//
// Sharing. A cell flies the same flight under two variants when both give it the same settings
// as written: neither variant sets a flight-section key of its own and the entry that sets the
// cell (or none) is the same text but for its `levels`. Such a cell's flights are flown once:
// its `same_as` names the first variant that flies it. The test is on the text, so two spellings
// of one setting are flown twice (never shared wrongly).
//
// What it changes, for the planner's page: `changes` lists the settings the variant writes, one
// line each with the cells they reach ("trajectory.laps: 6 at tav 0.6 (8 of 16 cells)"), and
// `cell_settings` what each cell flies over the flight section, as key paths and values.
#pragma once

#include <string>
#include <vector>

#include "doe/scenario.h"

namespace vodoe::doe {

struct FlightVariant {
  std::string name;              // "6 laps at TAV 0.6"; variant 0: "the scenario's flight"
  std::string yaml;              // its settings as a scenario flight section ("" for variant 0)
  Scenario scenario;             // the scenario with the variant's flight settings
  std::vector<int> same_as;      // per full-design cell (standard order): the variant flying its flights
  // Where its settings are written, for messages: "studies.plan.search.flight_variants[0]"
  // ("flight" for variant 0), and whether its own `cells` replace flight.cells.
  std::string key = "flight";
  bool own_cells = false;
  // The settings it writes, one line each: "trajectory.laps: 6 at tav 0.6 (8 of 16 cells)",
  // "trajectory.laps: 4 in every cell"; empty for variant 0.
  std::vector<std::string> changes = {};
  // Per full-design cell: what it flies over the scenario's flight section — the variant's own
  // flight-section keys, then its flight.cells entry's — as "trajectory.laps: 6" ("" for none).
  std::vector<std::string> cell_settings = {};
};

// Variant 0 (the scenario's flight) and every entry of studies.plan.search.flight_variants.
// Throws ScenarioError "file:line:column: studies.plan.search.flight_variants[i].KEY: …".
std::vector<FlightVariant> ParseFlightVariants(const Scenario& scenario);

}  // namespace vodoe::doe
