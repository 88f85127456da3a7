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
#include "doe/synthetic_plan.h"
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
  // --no-search: whatever the candidates reach, no design search runs (the next test runs one).
  const auto r = RunVodoe("plan '" + dir + "/plan.yaml' --out '" + dir + "/out' --no-search", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(ReadWholeFile(dir + "/out/plan.json"))["search"].is_null());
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

namespace vodoe {
namespace {

// `vodoe plan --search` on the small campaign (N doubles with height): plan.json with the search's
// documented shape, the page with its front figure, and --campaigns refused in search mode.
TEST(PlanCli, SearchWritesTheFrontTheFinalistsAndAVerdict) {
  const std::string dir = testing::ScratchDir("plan_search_cli");
  WriteFile(dir + "/search.yaml", std::string(testing::kSmallCampaignYaml) +
                                      "studies:\n  plan:\n    responses: [N_x]\n    sources: [height]\n"
                                      "    search: {max_replicates: 2, pair_max_replicates: 0, pilot_flights: 4,\n"
                                      "             finalists: 2, batch: 10, max_campaigns: 20}\n");
  const auto r = RunVodoe("plan '" + dir + "/search.yaml' --out '" + dir + "/out' --threads 2", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("vodoe plan --search: small, "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nverdict: "), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(ReadWholeFile(dir + "/out/plan.json"));
  ASSERT_TRUE(j["verdict"].is_string());
  const nlohmann::json& s = j["search"];
  EXPECT_EQ(s["pilot_flights_per_cell"], 4);
  EXPECT_GT(s["screened"].get<int>(), 0);
  ASSERT_EQ(s["targets"].size(), 1u);
  EXPECT_EQ(s["targets"][0]["source"], "height");
  ASSERT_FALSE(s["front"].empty());
  for (const auto& d : s["front"]) {
    for (const char* key : {"name", "fraction", "anova_model", "flights", "flight_minutes", "cost", "counts",
                            "analytic_power", "analytic_joint_low", "analytic_joint_high"}) {
      EXPECT_TRUE(d.contains(key)) << key;
    }
    EXPECT_EQ(d["counts"].size(), 4u);
  }
  ASSERT_FALSE(s["finalists"].empty());
  for (const auto& f : s["finalists"]) {
    const std::string decision = f["decision"];
    EXPECT_TRUE(decision == "reaches" || decision == "fails" || decision == "undecided" || decision == "stopped") << decision;
    for (const char* key : {"analysed", "rejected", "rate", "low", "high"}) EXPECT_TRUE(f["joint"].contains(key)) << key;
    EXPECT_TRUE(f["any_null_significant"].contains("rate"));
    ASSERT_EQ(f["targets"].size(), 1u);
    EXPECT_LE(f["joint"]["rejected"].get<int>(), f["targets"][0]["rejected"].get<int>());  // joint ⊆ the one target
  }
  if (!j["chosen"].is_null()) {
    EXPECT_NE(s["design_yaml"].get<std::string>().find("design:"), std::string::npos);
  }
  const std::string page = ReadWholeFile(dir + "/out/report.html");
  EXPECT_NE(page.find("Pareto front"), std::string::npos);
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    EXPECT_TRUE(fs::exists(dir + "/out/figures/plan_search_front.png"));
  }
  const auto refused = RunVodoe("plan '" + dir + "/search.yaml' --search --campaigns 5 --out '" + dir + "/out2'", dir);
  EXPECT_NE(refused.status, 0);
  EXPECT_NE(refused.err.find("--campaigns sets the campaigns of listed candidates"), std::string::npos) << refused.err;
}

}  // namespace
}  // namespace vodoe

namespace vodoe {
namespace {

// Listed candidates none of which reaches the target (r = 1 on the synthetic plan scenario, power
// ≈ 0.22): the design search runs with the scenario's studies.plan.search settings and the table,
// plan.json and the page show the cheapest design it found (at most the 8 flights of r = 2).
TEST(PlanCli, WhenNoCandidateReachesTheTargetThePlanShowsTheSearchsCheapestDesign) {
  const std::string dir = testing::ScratchDir("plan_fallback_cli");
  WriteFile(dir + "/plan.yaml", vodoe::testing::SyntheticPlanScenario(
                                    "    campaigns: 20\n    responses: [N_x]\n    sources: [height]\n"
                                    "    search: {max_replicates: 3, pair_max_replicates: 0, pilot_flights: 24,\n"
                                    "             finalists: 2, batch: 20, max_campaigns: 100}\n"
                                    "    candidates:\n      - {name: r1, design: {replicates: 1}}\n"));
  const auto r = RunVodoe("plan '" + dir + "/plan.yaml' --out '" + dir + "/out' --threads 2", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("vodoe plan: synthetic, 1 candidates"), std::string::npos) << r.out;  // candidates ranked first
  EXPECT_NE(r.out.find("The cheapest design the search found that reaches it: '"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the design search's choice:\ndesign:"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(ReadWholeFile(dir + "/out/plan.json"));
  EXPECT_TRUE(j["chosen"].is_null());  // no candidate
  ASSERT_TRUE(j["search"].is_object()) << j["search_error"];
  EXPECT_TRUE(j["search_error"].is_null());
  ASSERT_TRUE(j["search"]["chosen"].is_string()) << j["search"]["verdict"];
  const std::string chosen = j["search"]["chosen"];
  bool found = false;
  for (const auto& f : j["search"]["finalists"]) {
    if (f["name"] != chosen) continue;
    found = true;
    EXPECT_EQ(f["decision"], "reaches");
    EXPECT_LE(f["flights"].get<int>(), 8);
    EXPECT_GE(f["joint"]["low"].get<double>(), 0.8);
  }
  EXPECT_TRUE(found);
  EXPECT_NE(j["verdict"].get<std::string>().find(chosen), std::string::npos);
  const std::string page = ReadWholeFile(dir + "/out/report.html");
  EXPECT_NE(page.find("The cheapest design the search found"), std::string::npos);
  EXPECT_NE(page.find("Pareto front"), std::string::npos);
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    EXPECT_TRUE(fs::exists(dir + "/out/figures/plan_search_front.png"));
  }
  // The search that may follow is bounded before any flight, as the candidates are.
  WriteFile(dir + "/huge.yaml", vodoe::testing::SyntheticPlanScenario(
                                    "    campaigns: 3\n    responses: [N_x]\n    search: {max_campaigns: 1000000}\n"
                                    "    candidates:\n      - {name: r1, design: {replicates: 1}}\n"));
  const auto huge = RunVodoe("plan '" + dir + "/huge.yaml' --out '" + dir + "/out3'", dir);
  EXPECT_EQ(huge.status, 1);
  EXPECT_EQ(testing::CountLines(huge.err), 1) << huge.err;
  EXPECT_NE(huge.err.find("of every candidate and the design search run when none reaches the target"), std::string::npos)
      << huge.err;
  EXPECT_FALSE(fs::exists(dir + "/out3"));
  const auto both = RunVodoe("plan '" + dir + "/plan.yaml' --search --no-search --out '" + dir + "/out2'", dir);
  EXPECT_NE(both.status, 0);
  EXPECT_NE(both.err.find("--search and --no-search exclude each other"), std::string::npos) << both.err;
}

}  // namespace
}  // namespace vodoe
