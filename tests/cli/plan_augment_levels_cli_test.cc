// End-to-end tests of the new levels of `vodoe plan SCENARIO --augment PILOT.h5`
// (studies.plan.augment, doe/augment_levels.h): a pilot flown with `vodoe run` on the small
// campaign (tests/doe/small_campaign.h, flight reuse) augmented at a new height; the new-level
// candidates in plan.json, the text and the page with what they assume; the same numbers on one
// and two threads; and a bad key — one line naming it, exit 1, nothing written, checked before
// the pilot is read (the parser's every message: tests/doe/augment_levels_test.cc).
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

std::string Scenario(const std::string& extra) {
  std::string s = std::string(testing::kSmallCampaignYaml);
  s.replace(s.find("design: {type: full}"), 20, "design: {type: full, replicates: 2}");
  s.replace(s.find("flight:\n"), 8, "flight:\n  reuse: cell\n");
  return s + "studies:\n  plan:\n    target: 0.8\n    responses: [N_x]\n    sources: [height]\n" + extra;
}

const char* const kNewHeight = "    augment:\n      levels: [{factor: height, levels: [3]}]\n      curvature_sd: {N_x: 1.0e-6}\n";

// Flies the pilot once per test binary run (2 replicates per cell: 8 flights).
const std::string& Pilot() {
  static const std::string path = [] {
    const std::string dir = testing::ScratchDir("plan_augment_levels_pilot");
    WriteFile(dir + "/pilot.yaml", Scenario(""));
    const auto r = RunVodoe("run '" + dir + "/pilot.yaml' --out '" + dir + "/pilot' --threads 2", dir);
    EXPECT_EQ(r.status, 0) << r.err;
    return dir + "/pilot/results.h5";
  }();
  return path;
}

TEST(PlanAugmentLevelsCli, NewLevelCandidatesWithTheirAssumptionOnOneAndTwoThreads) {
  const std::string dir = testing::ScratchDir("plan_augment_levels_cli");
  WriteFile(dir + "/s.yaml", Scenario(kNewHeight));
  const std::string args = "plan '" + dir + "/s.yaml' --augment '" + Pilot() + "' --draws 30 --per-draw 4 --max-added 2 ";
  const auto r = RunVodoe(args + "--out '" + dir + "/two' --threads 2", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\nnew levels: 'height 3' assumes the pilot's model linear in height from its flown levels 1 and 2 "
                       "to 3 beyond them (a wider spacing), with a departure from that line drawn with sd N_x 1e-06"),
            std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(ReadWholeFile(dir + "/two/plan.json"));
  const nlohmann::json& a = j["augment"];
  ASSERT_EQ(a["level_sets"].size(), 1u);
  EXPECT_EQ(a["level_sets"][0]["name"], "height 3");
  EXPECT_EQ(a["level_sets"][0]["factor"], "height");
  EXPECT_EQ(a["level_sets"][0]["levels"], nlohmann::json({"1", "2", "3"}));
  EXPECT_EQ(a["level_sets"][0]["cells"].size(), 6u);  // 3 heights × 2 TAV
  EXPECT_EQ(a["level_sets"][0]["cell_minutes"].size(), 6u);
  EXPECT_EQ(a["curvature_sd"]["N_x"], 1.0e-6);
  EXPECT_NE(a["assumption"].get<std::string>().find("'height 3' assumes"), std::string::npos);
  int fresh = 0;
  for (const auto& c : a["candidates"]) {
    ASSERT_TRUE(c.contains("level_set"));
    if (c["level_set"].is_null()) {
      EXPECT_EQ(c["added"].size(), 4u);
      continue;
    }
    ++fresh;
    EXPECT_EQ(c["level_set"], "height 3");
    EXPECT_EQ(c["kind"], "new level");
    EXPECT_EQ(c["added"].size(), 6u);
    EXPECT_EQ(c["anova_model"], "2way");
    EXPECT_TRUE(c["assurance"].is_number()) << c["name"];
  }
  EXPECT_EQ(fresh, 2 * 3);  // a = 1, 2 at the new cells × r = 0, 1, 2 more in every pilot cell
  const std::string page = ReadWholeFile(dir + "/two/report.html");
  EXPECT_NE(page.find("New levels (kind \"new level\", triangles in the figure): 'height 3' assumes"), std::string::npos);
  EXPECT_NE(page.find("height 3: add 1 in each of its 2 new cells"), std::string::npos);
  // The same numbers on one thread.
  const auto one = RunVodoe(args + "--out '" + dir + "/one' --threads 1 --format json", dir);
  ASSERT_EQ(one.status, 0) << one.err;
  const nlohmann::json k = nlohmann::json::parse(one.out);
  EXPECT_EQ(k["augment"]["candidates"], a["candidates"]);
  EXPECT_EQ(k["augment"]["level_sets"], a["level_sets"]);
  EXPECT_EQ(k["verdict"], j["verdict"]);
}

// studies.plan.augment is checked before the pilot is read: the pilot named here does not exist.
TEST(PlanAugmentLevelsCli, BadAugmentKeysAreOneLineAndWriteNothing) {
  const std::string dir = testing::ScratchDir("plan_augment_levels_bad");
  const std::string never_read = dir + "/no-such-pilot.h5";
  const auto expect_refused = [&](const std::string& name, const std::string& augment, const std::string& text) {
    WriteFile(dir + "/" + name + ".yaml", Scenario(augment));
    const std::string out = dir + "/" + name;
    const auto r = RunVodoe("plan '" + dir + "/" + name + ".yaml' --augment '" + never_read + "' --out '" + out + "'", dir);
    EXPECT_EQ(r.status, 1) << name << ": " << r.err;
    EXPECT_EQ(testing::CountLines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(text), std::string::npos) << name << ": " << r.err;
    EXPECT_FALSE(fs::exists(out + "/plan.json")) << name;
    EXPECT_FALSE(fs::exists(out + "/report.html")) << name;
  };
  // Every bad value of studies.plan.augment: tests/doe/augment_levels_test.cc; here what the CLI
  // makes of one (each vodoe run costs seconds under the sanitizers).
  expect_refused("flown", "    augment: {levels: [{factor: height, levels: [2]}]}\n",
                 "studies.plan.augment.levels[0].levels[0]: 2 is already a level of 'height' the pilot flies; give a new one");
}

}  // namespace
}  // namespace vodoe
