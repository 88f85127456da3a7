// End-to-end tests of `vodoe plan SCENARIO --augment PILOT.h5` (cli/plan_augment.h): a pilot
// flown with `vodoe run` on the small campaign (tests/doe/small_campaign.h, flight reuse), the
// augmentation's plan.json with its documented shape, the page with its figure, the same numbers
// on one and two threads; and the bad inputs — a pilot whose factors are not the scenario's, a
// truncated results file, a pilot too small for the scenario's ANOVA model, no named source —
// each one line and a non-zero exit, with nothing written.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_test_support.h"
#include "doe/small_campaign.h"

namespace vodoe {
namespace {

namespace fs = std::filesystem;
using testing::ReadWholeFile;
using testing::RunVodoe;
using testing::WriteFile;

std::string Scenario(const std::string& replicates, const std::string& extra = "") {
  std::string s = std::string(testing::kSmallCampaignYaml);
  s.replace(s.find("design: {type: full}"), 20, "design: {type: full, replicates: " + replicates + "}");
  s.replace(s.find("flight:\n"), 8, "flight:\n  reuse: cell\n");
  return s + extra;
}

const char* const kPlan = "studies:\n  plan:\n    target: 0.8\n    responses: [N_x]\n    sources: [height]\n";

// Flies the pilot once per test binary run (2 replicates per cell: 8 flights).
const std::string& Pilot() {
  static const std::string path = [] {
    const std::string dir = testing::ScratchDir("plan_augment_pilot");
    WriteFile(dir + "/pilot.yaml", Scenario("2", kPlan));
    const auto r = RunVodoe("run '" + dir + "/pilot.yaml' --out '" + dir + "/pilot' --threads 2", dir);
    EXPECT_EQ(r.status, 0) << r.err;
    return dir + "/pilot/results.h5";
  }();
  return path;
}

TEST(PlanAugmentCli, RecommendsRunsToAddWithPlanJsonAndPage) {
  const std::string dir = testing::ScratchDir("plan_augment_cli");
  WriteFile(dir + "/s.yaml", Scenario("2", kPlan));
  const std::string args = "plan '" + dir + "/s.yaml' --augment '" + Pilot() + "' --draws 40 --per-draw 5 --max-added 3 ";
  const auto r = RunVodoe(args + "--out '" + dir + "/out' --threads 2", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("vodoe plan --augment: small, pilot "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nverdict: The pilot (8 flights) alone"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(ReadWholeFile(dir + "/out/plan.json"));
  const nlohmann::json& a = j["augment"];
  EXPECT_EQ(a["pilot_flights"], 8);
  EXPECT_EQ(a["pilot_counts"], nlohmann::json({2, 2, 2, 2}));
  EXPECT_EQ(a["draws"], 40);
  EXPECT_EQ(a["fits"][0]["model"], "2way");
  EXPECT_EQ(a["targets"][0]["source"], "height");
  ASSERT_GT(a["candidates"].size(), 10u);
  double cost = -1.0;
  for (const auto& c : a["candidates"]) {
    for (const char* key : {"name", "kind", "added", "flights", "flight_minutes", "cost", "anova_model", "assurance",
                            "assurance_se", "power_p10", "target_assurance", "target_size", "valid", "note"}) {
      ASSERT_TRUE(c.contains(key)) << key;
    }
    EXPECT_GE(c["cost"].get<double>(), cost);  // by cost
    cost = c["cost"];
    if (c["assurance"].is_number()) {
      EXPECT_GE(c["assurance"].get<double>(), 0.0);
      EXPECT_LE(c["assurance"].get<double>(), 1.0);
    }
  }
  if (!j["chosen"].is_null()) {
    EXPECT_NE(a["added_runs_yaml"].get<std::string>().find("added_runs:"), std::string::npos);
  }
  const std::string page = ReadWholeFile(dir + "/out/report.html");
  EXPECT_NE(page.find("vodoe plan --augment: small"), std::string::npos);
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    EXPECT_TRUE(fs::exists(dir + "/out/figures/plan_augment_assurance.png"));
  }
  // The same numbers on one thread.
  const auto one = RunVodoe(args + "--out '" + dir + "/one' --threads 1 --format json", dir);
  ASSERT_EQ(one.status, 0) << one.err;
  const nlohmann::json k = nlohmann::json::parse(one.out);
  EXPECT_EQ(k["augment"]["candidates"], a["candidates"]);
  EXPECT_EQ(k["verdict"], j["verdict"]);
}

// A pilot of real logs: `vodoe analyze` of ten replicated VI-SLAM trials on each of two EuRoC
// sequences (tests/fixtures/vio_trials), augmented for the sequence effect on N_x.
TEST(PlanAugmentCli, APilotOfRealLogsFromVodoeAnalyze) {
  const std::string dir = testing::ScratchDir("plan_augment_cli_real");
  const std::string manifest = std::string(testing::SourceDir()) + "/tests/fixtures/vio_trials/manifest.yaml";
  const auto analysed = RunVodoe("analyze '" + manifest + "' --out '" + dir + "/an' --no-report --threads 2", dir);
  ASSERT_EQ(analysed.status, 0) << analysed.err;
  WriteFile(dir + "/s.yaml", "name: vio\nfactors:\n  - {name: sequence, levels: [MH_04, V1_02]}\nstudies:\n  plan:\n"
                             "    responses: [N_x]\n    sources: [sequence]\n");
  const auto r = RunVodoe("plan '" + dir + "/s.yaml' --augment '" + dir + "/an/results.h5' --draws 40 --per-draw 5 "
                          "--format json --out '" + dir + "/out' --threads 2", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["augment"]["pilot_flights"], 20);
  EXPECT_EQ(j["augment"]["pilot_counts"], nlohmann::json({10, 10}));
  EXPECT_EQ(j["augment"]["fits"][0]["own_variance"], nlohmann::json({true, true}));  // ten flights per cell
  EXPECT_GT(j["augment"]["candidates"].size(), 5u);
  // The options of --augment are refused without it.
  const auto refused = RunVodoe("plan '" + dir + "/s.yaml' --draws 10 --out '" + dir + "/x'", dir);
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.err.find("--draws applies to --augment only"), std::string::npos) << refused.err;
}

void ExpectOneLine(const testing::CliResult& r, const std::string& text, const std::string& out) {
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(testing::CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(text), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out + "/plan.json"));
}

TEST(PlanAugmentCli, BadPilotsAreOneLine) {
  const std::string dir = testing::ScratchDir("plan_augment_cli_bad");
  std::string renamed = Scenario("2", kPlan);
  renamed.replace(renamed.find("name: tav"), 9, "name: speed");
  WriteFile(dir + "/speed.yaml", renamed);
  ExpectOneLine(RunVodoe("plan '" + dir + "/speed.yaml' --augment '" + Pilot() + "' --out '" + dir + "/a'", dir),
                ": the pilot's factors [height, tav] are not the scenario's [height, speed]", dir + "/a");

  const std::string whole = ReadWholeFile(Pilot());
  WriteFile(dir + "/cut.h5", whole.substr(0, whole.size() / 3));
  WriteFile(dir + "/s.yaml", Scenario("2", kPlan));
  ExpectOneLine(RunVodoe("plan '" + dir + "/s.yaml' --augment '" + dir + "/cut.h5' --out '" + dir + "/b'", dir),
                "cut.h5' cannot be opened: it is truncated or damaged", dir + "/b");

  // One flight per cell cannot fit the scenario's full model (4 parameters) with an error df.
  WriteFile(dir + "/full.yaml", Scenario("2", std::string(kPlan) + "analysis: {anova: {model: full}}\n"));
  std::string one_each = Scenario("1", kPlan);
  WriteFile(dir + "/one.yaml", one_each);
  const auto flown = RunVodoe("run '" + dir + "/one.yaml' --out '" + dir + "/one' --threads 2", dir);
  ASSERT_EQ(flown.status, 0) << flown.err;
  ExpectOneLine(RunVodoe("plan '" + dir + "/full.yaml' --augment '" + dir + "/one/results.h5' --out '" + dir + "/c'", dir),
                "the pilot's 4 flights in 4 of the 4 cells are too few to fit the full ANOVA model of N_x", dir + "/c");

  WriteFile(dir + "/nosource.yaml", Scenario("2", "studies:\n  plan:\n    responses: [N_x]\n"));
  ExpectOneLine(RunVodoe("plan '" + dir + "/nosource.yaml' --augment '" + Pilot() + "' --out '" + dir + "/d'", dir),
                "studies.plan.sources: name the sources that must become significant", dir + "/d");
}

}  // namespace
}  // namespace vodoe
