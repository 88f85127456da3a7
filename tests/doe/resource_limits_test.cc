// The up-front estimate and limits of a campaign run (doe/resource_limits.h): the estimate is
// linear in the flights of the shard, the default limits let the thesis main job through, each
// exceeded limit is refused naming the estimate and where the limit is set, and the `limits:`
// section of a scenario is read with its checks.
#include <string>

#include <gtest/gtest.h>

#include "doe/campaign_checks.h"
#include "doe/resource_limits.h"
#include "doe/scenario.h"
#include "doe/yaml_reader.h"

namespace vodoe::doe {
namespace {

std::string ErrorOf(const CampaignNeeds& needs, const ResourceLimits& limits) {
  try {
    CheckCampaignNeeds(needs, limits, ".");
  } catch (const ResourceLimitError& e) {
    return e.what();
  }
  return "";
}

TEST(ResourceLimits, EstimateIsLinearInTheShardsFlights) {
  const CampaignNeeds one = EstimateCampaignNeeds(16, 100, 1, 2), two = EstimateCampaignNeeds(16, 200, 1, 2);
  EXPECT_EQ(one.flights, 1600);
  EXPECT_DOUBLE_EQ(two.disk_bytes - one.disk_bytes, 1600 * kDiskPerFlightBytes);
  EXPECT_DOUBLE_EQ(two.memory_bytes - one.memory_bytes, 1600 * kMemoryPerFlightBytes);
  // `vodoe run` streams its results: without a report only an offset and the responses a flight.
  const CampaignNeeds one_streamed = EstimateCampaignNeeds(16, 100, 1, 2, false, true),
                      two_streamed = EstimateCampaignNeeds(16, 200, 1, 2, false, true);
  EXPECT_DOUBLE_EQ(two_streamed.memory_bytes - one_streamed.memory_bytes, 1600 * kMemoryPerStreamedFlightBytes);
  EXPECT_DOUBLE_EQ(EstimateCampaignNeeds(16, 100, 1, 2, true, true).memory_bytes, one.memory_bytes);
  EXPECT_EQ(EstimateCampaignNeeds(16, 100, 3, 2).flights, 534);  // ceil(1600 / 3)
  // A billion campaigns of a million runs does not overflow.
  EXPECT_GT(EstimateCampaignNeeds(1000000, 1000000000, 1, 2).flights, 1000000);
}

TEST(ResourceLimits, TheMainJobFitsTheDefaults) {
  ResourceLimits limits;
  limits.max_disk_mb = 1e6;  // the test must not depend on this machine's free space
  EXPECT_EQ(ErrorOf(EstimateCampaignNeeds(16, 20, 1, 2), limits), "");
}

TEST(ResourceLimits, EachExceededLimitIsNamed) {
  ResourceLimits limits;
  limits.max_flights = 100;
  limits.max_disk_mb = 1e6;
  EXPECT_NE(ErrorOf(EstimateCampaignNeeds(16, 7, 1, 1), limits)
                .find("The run would fly 112 flights (7 campaigns x 16 runs in this shard), beyond the limit of 100"),
            std::string::npos);
  limits.max_flights = 1000000;
  limits.max_memory_mb = 50;
  EXPECT_NE(ErrorOf(EstimateCampaignNeeds(16, 7, 1, 1), limits).find("of memory, beyond the limit of 50 MB"), std::string::npos);
  limits.max_memory_mb = 0;
  limits.max_disk_mb = 1;
  EXPECT_NE(ErrorOf(EstimateCampaignNeeds(16, 700, 1, 1), limits).find("of disk in '.', beyond the limit of 1 MB"),
            std::string::npos);
}

TEST(ResourceLimits, ScenarioSectionIsReadAndChecked) {
  const std::string base = "factors:\n  - {name: a, levels: [1, 2]}\n";
  const Scenario s = LoadScenarioText(base + "limits: {max_flights: 5, max_memory_mb: 100, max_disk_mb: 7}\n", "s.yaml");
  const ResourceLimits limits = ScenarioLimits(s);
  EXPECT_EQ(limits.max_flights, 5);
  EXPECT_EQ(limits.max_memory_mb, 100);
  EXPECT_EQ(limits.max_disk_mb, 7);
  EXPECT_EQ(ScenarioLimits(LoadScenarioText(base, "s.yaml")).max_flights, ResourceLimits{}.max_flights);
  try {
    LoadScenarioText(base + "limits: {max_flights: 0}\n", "s.yaml");
    ADD_FAILURE() << "max_flights 0 was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("s.yaml:3:23: limits.max_flights: must be 1 or more"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vodoe::doe
