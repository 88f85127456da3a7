// The pilot of an augmentation (doe/pilot_augmentation.h) read from the results of a campaign
// already flown — the results file `vodoe analyze` writes for real logs or `vodoe run` for a
// simulated campaign (both results/campaign_store.h: the run sheet with every factor's levels, and
// per flight its run and its fitted responses) — checked against the scenario to be augmented.
//
//   doe::CampaignResults r = results::ReadCampaignHdf5("pilot/results.h5");
//   PilotData pilot = PilotFromResults(r, scenario, {"N_x", "N_y"}, "pilot/results.h5");
//
// The pilot is the file's campaign 0 (a `vodoe run` of several Monte Carlo campaigns holds that
// many pilots; the first is the one "flown"). Centre-point runs are left out (the augmentation
// works on the two-level cells), and so is a flight whose named responses are not all finite
// (a failed fit): PilotFromResults says how many in `left_out`.
#pragma once

#include <string>
#include <vector>

#include "doe/campaign_result.h"
#include "doe/pilot_bootstrap.h"
#include "doe/scenario.h"

namespace vodoe::doe {

struct PilotReading {
  PilotData data;
  int left_out = 0;        // flights of campaign 0 without every named response finite, or at a centre point
  int campaigns = 1;       // campaigns in the file (only the first is used)
};

// Throws std::invalid_argument, one sentence naming `source`, when the scenario has a factor that
// is not two-level, the pilot's factors (names or level labels) differ from the scenario's, a
// response is not one of the pilot's, or no flight of campaign 0 is left.
PilotReading PilotFromResults(const CampaignResults& results, const Scenario& scenario,
                              const std::vector<std::string>& responses, const std::string& source);

}  // namespace vodoe::doe
