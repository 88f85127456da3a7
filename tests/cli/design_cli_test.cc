// End-to-end: `vodoe design` as a user runs it.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_test_support.h"

namespace vodoe::testing {
namespace {

TEST(DesignCli, DefaultScenarioPrintsTheSixteenThesisRuns) {
  const CliResult r = RunVodoe("design --format csv");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(CountLines(r.out), 17);  // header + 16 runs
  EXPECT_NE(r.out.find("run,std_order,order,block,design_point,replicate,center,height,tav,yf,light"), std::string::npos);
  EXPECT_NE(r.out.find("\n16,16,"), std::string::npos);
  const CliResult table = RunVodoe("design");
  ASSERT_EQ(table.status, 0);
  EXPECT_NE(table.out.find("2^4 full factorial, 16 runs"), std::string::npos) << table.out;
}

TEST(DesignCli, JsonHasTheDocumentedShape) {
  const CliResult r = RunVodoe("design --format json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["runs"].size(), 16u);
  EXPECT_EQ(j["runs"][0]["run"], 1);
  EXPECT_EQ(j["runs"][0]["std_order"], 1);
  EXPECT_DOUBLE_EQ(j["runs"][1]["levels"]["height"].get<double>(), 2.0);
  EXPECT_EQ(j["runs"][4]["levels"]["yf"], "yes");
  EXPECT_TRUE(j["resolution"].is_null());
}

TEST(DesignCli, FractionReportsRelationResolutionPatternAndAliases) {
  const std::string dir = ScratchDir("design_cli_fraction");
  WriteFile(dir + "/f.yaml",
            "factors:\n"
            "  - {name: a, levels: [-1, 1]}\n  - {name: b, levels: [-1, 1]}\n  - {name: c, levels: [-1, 1]}\n"
            "  - {name: d, levels: [-1, 1]}\n  - {name: e, levels: [-1, 1]}\n  - {name: f, levels: [-1, 1]}\n"
            "  - {name: g, levels: [-1, 1]}\n"
            "design: {type: fractional, fraction: 3}\n");
  const CliResult r = RunVodoe("design '" + dir + "/f.yaml' --format json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["resolution"], 4);
  EXPECT_EQ(j["wordlength_pattern"], nlohmann::json::parse("[0, 7, 0, 0, 0]"));
  EXPECT_EQ(j["defining_relation"].size(), 7u);
  EXPECT_EQ(j["aliases"]["A"].size(), 7u);
  EXPECT_EQ(j["runs"].size(), 16u);
}

TEST(DesignCli, BadScenarioGivesOneLineAndNonZeroExit) {
  const std::string dir = ScratchDir("design_cli_bad");
  WriteFile(dir + "/bad.yaml", "factors:\n  - {name: a, levels: [1, 2]}\n  - {name: b, levels: [1]}\n");
  const CliResult r = RunVodoe("design '" + dir + "/bad.yaml'");
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("bad.yaml:3"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());

  WriteFile(dir + "/gen.yaml", "factors:\n  - {name: a, levels: [1, 2]}\n  - {name: b, levels: [1, 2]}\n"
                               "  - {name: c, levels: [1, 2]}\n  - {name: d, levels: [1, 2]}\n"
                               "design: {type: fractional, fraction: 1, generators: [\"d = a*b*z\"]}\n");
  const CliResult g = RunVodoe("design '" + dir + "/gen.yaml'");
  EXPECT_NE(g.status, 0);
  EXPECT_EQ(CountLines(g.err), 1) << g.err;
  EXPECT_NE(g.err.find("gen.yaml:6:"), std::string::npos) << g.err;
  EXPECT_NE(g.err.find("'z'"), std::string::npos) << g.err;

  const CliResult missing = RunVodoe("design /nonexistent/x.yaml");
  EXPECT_NE(missing.status, 0);
  EXPECT_NE(missing.err.find("cannot open scenario file"), std::string::npos);
  const CliResult usage = RunVodoe("design --format xml");
  EXPECT_EQ(usage.status, 2);
}

}  // namespace
}  // namespace vodoe::testing
