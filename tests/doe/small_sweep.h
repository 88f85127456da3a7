// A small sweep for the tests that run sweeps (tests/doe/sweep_test.cc, tests/cli/sweep_cli_test.cc,
// tests/cli/slurm_sweep_test.cc): the small campaign of tests/doe/small_campaign.h (a 2^2 design
// of short flights with per-cell noise coefficients) swept over the laps of its trajectory and its
// replicates per cell — four variants of 4, 8, 4 and 8 flights per campaign.
#pragma once

#include <string>

#include "doe/small_campaign.h"

namespace vodoe::testing {

inline std::string SmallSweepYaml() {
  return std::string(kSmallCampaignYaml) +
         "sweep:\n"
         "  axes:\n"
         "    - {key: flight.trajectory.laps, values: [1, 2]}\n"
         "    - {key: design.replicates, values: [1, 2]}\n";
}

}  // namespace vodoe::testing
