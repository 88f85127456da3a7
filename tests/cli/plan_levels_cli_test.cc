// `vodoe plan --search` with studies.plan.search.levels, end to end on the middle-level scenario of
// tests/doe/synthetic_levels.h (N equal at 1 m and 2 m, half at 1.25 m): plan.json says which
// levels every design flies (level_set, levels), the chosen design's design_yaml carries the
// factors: section to paste, and the page lists the level set and a "levels flown" column.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_test_support.h"
#include "doe/synthetic_levels.h"

namespace vodoe {
namespace {

using testing::ReadWholeFile;
using testing::RunVodoe;
using testing::WriteFile;

TEST(PlanLevelsCli, PlanJsonAndThePageShowTheLevelsEachDesignFlies) {
  const std::string dir = testing::ScratchDir("plan_levels_cli");
  WriteFile(dir + "/levels.yaml", testing::LevelsScenario(-3.0e-4, 2.0e-4, "[1, 1.25, 2]"));
  const auto r = RunVodoe("plan '" + dir + "/levels.yaml' --search --out '" + dir + "/out' --threads 2", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("levels: height 1, 1.25, 2"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(ReadWholeFile(dir + "/out/plan.json"));
  const nlohmann::json& s = j["search"];
  int three_level = 0;
  for (const auto& d : s["front"]) {
    ASSERT_TRUE(d.contains("level_set")) << d.dump();
    ASSERT_TRUE(d.contains("levels")) << d.dump();
    if (d["level_set"].is_null()) {
      EXPECT_EQ(d["levels"]["height"], nlohmann::json::array({"1", "2"}));
      EXPECT_EQ(d["counts"].size(), 4u);
    } else {
      ++three_level;
      EXPECT_EQ(d["level_set"], "height 1, 1.25, 2");
      EXPECT_EQ(d["levels"]["height"], nlohmann::json::array({"1", "1.25", "2"}));
      EXPECT_EQ(d["levels"]["cam"], nlohmann::json::array({"a", "b"}));
      EXPECT_EQ(d["counts"].size(), 6u);  // the 3 × 2 cells
    }
  }
  EXPECT_GT(three_level, 0);
  ASSERT_FALSE(j["chosen"].is_null()) << j["verdict"];
  EXPECT_NE(j["chosen"].get<std::string>().find("levels: height 1, 1.25, 2"), std::string::npos) << j["chosen"];
  const std::string yaml = s["design_yaml"];
  EXPECT_NE(yaml.find("factors:"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("levels: [1, 1.25, 2]"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("design:"), std::string::npos) << yaml;
  const std::string page = ReadWholeFile(dir + "/out/report.html");
  EXPECT_NE(page.find("levels flown"), std::string::npos);
  EXPECT_NE(page.find("height 1, 1.25, 2"), std::string::npos);
  EXPECT_NE(page.find("Levels searched besides the scenario"), std::string::npos);
}

}  // namespace
}  // namespace vodoe
