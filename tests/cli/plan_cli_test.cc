// End-to-end tests of `vodoe plan` on the small campaign (tests/doe/small_campaign.h) with two
// candidates, 1 and 2 replicates per cell, and a few campaigns: the table, plan.json with the
// schema of the issue (verdict, candidates with name, flights, flight_minutes and sources with
// response, source, power, mc_se, analytic_power, truth), plan.csv, the report page with its
// power-vs-cost figure; a candidate that cannot be built is one line naming file, line and key.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_test_support.h"
#include "doe/small_campaign.h"
#include "results/csv_table.h"

namespace vodoe {
namespace {

namespace fs = std::filesystem;
using testing::ReadWholeFile;
using testing::RunVodoe;
using testing::WriteFile;

const char* const kPlan =
    "studies:\n"
    "  plan:\n"
    "    campaigns: 3\n"
    "    responses: [N_x, e_max]\n"
    "    candidates:\n"
    "      - {name: one, design: {replicates: 1}}\n"
    "      - {name: two, design: {replicates: 2}}\n";

TEST(PlanCli, WritesTheTableJsonCsvAndReportWithAVerdict) {
  const std::string dir = testing::ScratchDir("plan_cli");
  WriteFile(dir + "/plan.yaml", std::string(testing::kSmallCampaignYaml) + kPlan);
  const auto r = RunVodoe("plan '" + dir + "/plan.yaml' --out '" + dir + "/out'", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("vodoe plan: small, 2 candidates, 3 campaigns each, 24 flights"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nverdict: "), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(ReadWholeFile(dir + "/out/plan.json"));
  ASSERT_TRUE(j["verdict"].is_string());
  ASSERT_EQ(j["candidates"].size(), 2u);
  EXPECT_EQ(j["candidates"][0]["name"], "one");
  EXPECT_EQ(j["candidates"][0]["flights"], 4);
  EXPECT_EQ(j["candidates"][1]["flights"], 8);
  const double one = j["candidates"][0]["flight_minutes"], two = j["candidates"][1]["flight_minutes"];
  EXPECT_GT(one, 4 * 10.0 / 60);  // the small campaign's flights last 20–30 s
  EXPECT_NEAR(two, 2 * one, 1e-9);
  bool height = false;
  for (const auto& s : j["candidates"][1]["sources"]) {
    for (const char* key : {"response", "source", "power", "mc_se", "analytic_power", "truth"}) {
      EXPECT_TRUE(s.contains(key)) << key;
    }
    if (s["response"] == "N_x" && s["source"] == "height") {
      height = true;
      EXPECT_EQ(s["truth"], "yes");
      EXPECT_TRUE(s["named"].get<bool>());
    }
  }
  EXPECT_TRUE(height);
  EXPECT_EQ(j["candidates"][0]["terms"][0]["response"], "N_x");
  const results::CsvTable csv = results::CsvTable::Read(dir + "/out/plan.csv");
  EXPECT_EQ(csv.Header()[0], "candidate");
  EXPECT_GE(csv.Rows(), 4u);
  const std::string page = ReadWholeFile(dir + "/out/report.html");
  EXPECT_NE(page.find(j["verdict"].get<std::string>().substr(0, 20)), std::string::npos);
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    EXPECT_TRUE(fs::exists(dir + "/out/figures/plan_power_cost.png"));
  }
}

TEST(PlanCli, ACandidateThatCannotBeBuiltIsOneLineBeforeAnyFlight) {
  const std::string dir = testing::ScratchDir("plan_cli_bad");
  WriteFile(dir + "/plan.yaml", std::string(testing::kSmallCampaignYaml) +
                                    "studies:\n  plan:\n    candidates:\n      - {name: ok}\n"
                                    "      - {name: half, design: {type: fractional, fraction: 2}}\n");
  const auto r = RunVodoe("plan '" + dir + "/plan.yaml' --out '" + dir + "/out'", dir);
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(testing::CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(dir + "/plan.yaml:23:9: studies.plan.candidates[1]: the candidate 'half' is not a valid campaign: "
                       "design.fraction:"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir + "/out"));
}

}  // namespace
}  // namespace vodoe
