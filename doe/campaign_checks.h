// Checks of a campaign run made before anything of it exists — no output directory, lock or
// journal — so that a refused `vodoe run` (or sweep) leaves nothing that blocks the corrected
// command: every run's flight and error model, and the scenario's resource limits.
//
//   CheckCampaignInputs(scenario, design, options);             // std::invalid_argument
//   ResourceLimits limits = ScenarioLimits(scenario);           // its `limits:` or the defaults
//   std::string line = LocateInScenario(scenario, e.what());    // "file:line:column: …"
#pragma once

#include <string>
#include <vector>

#include "doe/campaign_runner.h"
#include "doe/design.h"
#include "doe/resource_limits.h"
#include "doe/scenario.h"

namespace vodoe::doe {

// Every run's flight spec (the factors the flight and the error model name, the coefficients)
// and trajectory, and that the last campaign's stream index fits. Throws std::invalid_argument
// naming the run and what is wrong (as RunFlights would, after its journal exists).
void CheckCampaignInputs(const Scenario& scenario, const Design& design, const CampaignRunOptions& options);

// Where the flight settings a scenario flies are written, for the messages of CheckFlightWork:
// the sections read over one another, the most specific first, and the list of per-cell entries.
// The scenario's own are {"flight"} and "flight.cells"; a design search's flight variant
// (doe/flight_variant.h) is read over the flight section, with its own cells when it has them:
// {"studies.plan.search.flight_variants[0]", "flight"} and "studies.plan.search.flight_variants[0].cells".
struct FlightSettingsKeys {
  std::vector<std::string> sections = {"flight"};
  std::string cells = "flight.cells";
};

// The work of the design's longest flight (doe/resource_limits.h FlightWork), from each run's
// planned trajectory (with its flight.cells entry's settings) — built, but not yet checked, since
// the checks step through the whole flight. Throws ResourceLimitError "file:line:column:
// flight.trajectory.laps: …" naming the key that makes the flight longest when it plans more than
// limits.max_flight_seconds, where it is written: the run's flight.cells entry
// ("flight.cells[1].trajectory.laps") when the entry sets it, else the flight section (`keys`
// for settings written elsewhere). Call it before CheckCampaignInputs, which would otherwise
// spend that time.
FlightWork CheckFlightWork(const Scenario& scenario, const Design& design, const ResourceLimits& limits,
                           const FlightSettingsKeys& keys = {});

// The scenario's `limits:` section (doe/resource_limits.h), or the defaults without one.
ResourceLimits ScenarioLimits(const Scenario& scenario);

// `message` (from a check of the flights, e.g. "error_model.noise.cells gives no coefficients
// …") prefixed with "file:line:column: " of the first dotted key path of the scenario it names
// (list items by index: "flight.cells[1].trajectory.laps"), or with "file: " when it names none
// that the file holds.
std::string LocateInScenario(const Scenario& scenario, const std::string& message);

}  // namespace vodoe::doe
