// Helpers for the end-to-end tests of sweeps (tests/cli/sweep_cli_test.cc,
// tests/cli/slurm_sweep_test.cc): two sweep directories hold the same results, bit for bit.
#pragma once

#include <string>

#include <gtest/gtest.h>

#include "cli/cli_test_support.h"
#include "doe/scenario.h"
#include "doe/sweep.h"
#include "results/campaign_store.h"
#include "results/random_results.h"

namespace vodoe::testing {

// Every variant's results.h5 (flights, design, ANOVAs: every double compared by its bits) and
// summary.csv (17 significant digits: equal text is equal doubles) are the same in both.
inline void ExpectSameSweep(const std::string& scenario_path, const std::string& a, const std::string& b) {
  const doe::Sweep sweep = doe::ExpandSweep(doe::LoadScenarioFile(scenario_path));
  for (const doe::SweepVariant& v : sweep.variants) {
    SCOPED_TRACE("variant " + v.name);
    results::testing::ExpectSameResults(results::ReadCampaignHdf5(a + "/" + v.name + "/results.h5"),
                                        results::ReadCampaignHdf5(b + "/" + v.name + "/results.h5"));
  }
  const std::string csv_a = ReadWholeFile(a + "/summary.csv"), csv_b = ReadWholeFile(b + "/summary.csv");
  EXPECT_FALSE(csv_a.empty());
  EXPECT_EQ(csv_a, csv_b);
}

}  // namespace vodoe::testing
