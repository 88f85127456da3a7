// `vodoe power` end to end on a tiny 2^2 campaign of short flights: the table, power.csv (one row
// per response × source × replicate count), power.json (parsable, the same study) and the figure;
// bad options exit 2 naming the option, an unknown response exits 1 naming it; a test with a
// measured limit is named in a warning line.
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_test_support.h"

namespace vodoe::testing {
namespace {

// N grows with height in cells 1 and 3; K with TAV in cells 2 and 3.
const char* const kTinyScenario =
    "name: tiny\n"
    "seed: 5\n"
    "factors:\n"
    "  - {name: height, unit: m, levels: [1, 2]}\n"
    "  - {name: tav, unit: rad/s, levels: [0.2, 0.6]}\n"
    "design: {type: full}\n"
    "flight:\n"
    "  trajectory: {laps: 1, hover_time: 1.0}\n"
    "error_model:\n"
    "  noise:\n"
    "    source: cells\n"
    "    cells:\n"
    "      - {design_point: 0, N: [3.0e-4, 3.0e-4, 1.0e-4], K: [1.0e-2, 1.0e-2, 1.0e-2]}\n"
    "      - {design_point: 1, N: [6.0e-4, 6.0e-4, 2.0e-4], K: [1.0e-2, 1.0e-2, 1.0e-2]}\n"
    "      - {design_point: 2, N: [3.0e-4, 3.0e-4, 1.0e-4], K: [2.0e-2, 2.0e-2, 2.0e-2]}\n"
    "      - {design_point: 3, N: [6.0e-4, 6.0e-4, 2.0e-4], K: [2.0e-2, 2.0e-2, 2.0e-2]}\n";

class PowerCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ScratchDir("power_cli");
    WriteFile(dir_ + "/tiny.yaml", kTinyScenario);
  }
  std::string dir_;
};

TEST_F(PowerCli, WritesTheTableTheCsvTheJsonAndTheFigure) {
  const CliResult r = RunVodoe("power '" + dir_ + "/tiny.yaml' --campaigns 2 --replicates 1,2 --threads 2 "
                               "--responses N_x,K_x,e_max --out '" + dir_ + "/out'", dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("vodoe power: tiny, seed 5, 2 campaigns per replicate count, 16 flights"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("r=1 main (error df 1) r=2 2way (error df 4)"), std::string::npos) << r.out;
  // N_x depends on height only: height has a true effect, tav and the interaction none.
  EXPECT_NE(r.out.find("N_x          height      yes"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("N_x          tav         no"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("e_max        height      unknown"), std::string::npos) << r.out;

  const std::string csv = ReadWholeFile(dir_ + "/out/power.csv");
  EXPECT_EQ(CountLines(csv), 1 + 3 * 3 * 2) << csv;  // 3 responses × 3 sources × 2 counts
  EXPECT_EQ(csv.rfind("response,source,true_effect,", 0), 0u);
  EXPECT_NE(csv.find("N_x,height*tav,no,"), std::string::npos);
  EXPECT_NE(csv.find("not a term of the main model at r = 1"), std::string::npos);

  const nlohmann::json j = nlohmann::json::parse(ReadWholeFile(dir_ + "/out/power.json"));
  EXPECT_EQ(j["campaigns"], 2);
  EXPECT_EQ(j["replicates"], nlohmann::json::array({1, 2}));
  EXPECT_EQ(j["flights"], 16);  // the r = 1 campaigns reuse the r = 2 flights
  ASSERT_EQ(j["responses"].size(), 3u);
  const nlohmann::json& height = j["responses"][0]["sources"][0];
  EXPECT_EQ(height["source"], "height");
  EXPECT_EQ(height["true_effect"], "yes");
  EXPECT_EQ(height["points"][1]["analysed"], 2);
  EXPECT_GT(height["points"][1]["lambda_true"].get<double>(), 0.0);
  EXPECT_TRUE(j["responses"][2]["pilot"]["true_values"].empty());  // e_max: no truth
  // What a null source's rate means: checked for tav (no true effect), not for height or e_max.
  EXPECT_TRUE(height["points"][1]["null_check"].is_null());
  const nlohmann::json& tav = j["responses"][0]["sources"][1]["points"][1]["null_check"];
  ASSERT_TRUE(tav.is_object()) << tav;
  EXPECT_EQ(tav["calibration"]["analysed"], 2);
  EXPECT_TRUE(tav["artefact"]["z"].is_number()) << tav;
  EXPECT_FALSE(tav["explanation"].get<std::string>().empty());
  EXPECT_TRUE(j["responses"][2]["sources"][1]["points"][1]["null_check"].is_null());
  ASSERT_EQ(j["any_null_significant"].size(), 2u);
  EXPECT_EQ(j["any_null_significant"][1]["analysed"], 2);
  EXPECT_NE(csv.find(",null_flagged,null_cause,calibration,"), std::string::npos);
  EXPECT_NE(r.out.find("P(at least one null source significant in a campaign): r=1 "), std::string::npos) << r.out;
  if (!j["paths"]["figure"].is_null()) {
    EXPECT_GT(ReadWholeFile(dir_ + "/out/power_curves.png").size(), 1000u);
  }
  // The page beside power.csv: the test named, the spurious-effect risk, one figure and table per
  // response (or the reason the figure is missing).
  EXPECT_EQ(j["test"], "f");
  EXPECT_EQ(j["paths"]["page"], dir_ + "/out/power.html");
  const std::string page = ReadWholeFile(dir_ + "/out/power.html");
  EXPECT_NE(page.find("F tests, Type III sums of squares at α = 0.050"), std::string::npos) << page;
  EXPECT_NE(page.find("<h2>Spurious-effect risk</h2>"), std::string::npos);
  for (const char* response : {"N_x", "K_x", "e_max"}) {
    EXPECT_NE(page.find("<h2>" + std::string(response) + "</h2>"), std::string::npos) << response;
    const bool drawn = page.find("src=\"figures/power_" + std::string(response) + ".png\"") != std::string::npos;
    EXPECT_TRUE(drawn || page.find("Figure not drawn") != std::string::npos) << response;
    if (drawn) EXPECT_GT(ReadWholeFile(dir_ + "/out/figures/power_" + std::string(response) + ".png").size(), 1000u);
  }
  EXPECT_NE(page.find("<td class=\"text\">height*tav</td><td class=\"text\">no</td>"), std::string::npos) << page;
}

TEST_F(PowerCli, TheScenariosTestIsTheOneTheStudyUses) {
  WriteFile(dir_ + "/perm.yaml", std::string(kTinyScenario) + "analysis: {anova: {test: permutation, permutations: 99}}\n");
  const CliResult r = RunVodoe("power '" + dir_ + "/perm.yaml' --campaigns 2 --replicates 2 --threads 2 "
                               "--responses N_x --out '" + dir_ + "/perm' --format json", dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["test"], "permutation");
  // A permutation p-value of 99 permutations is a multiple of 1/100: the rates are of those.
  EXPECT_EQ(j["responses"][0]["sources"][0]["points"][0]["analysed"], 2);
  EXPECT_NE(ReadWholeFile(dir_ + "/perm/power.html").find("Freedman-Lane permutation tests (99 permutations)"),
            std::string::npos);
}

// A test measured to reject true nulls above alpha on fitted noise terms (doe/anova_test_caveat.h)
// is named in one warning line on stderr before the study starts; stdout stays the JSON, and the
// tests without a known limit print none.
TEST_F(PowerCli, AWeightedStudyWarnsInOneLineAndThePermutationOneDoesNot) {
  WriteFile(dir_ + "/perm.yaml", std::string(kTinyScenario) + "analysis: {anova: {test: permutation, permutations: 19}}\n");
  WriteFile(dir_ + "/wls.yaml", std::string(kTinyScenario) + "analysis: {anova: {weights: fit_se}}\n");
  const CliResult quiet = RunVodoe("power '" + dir_ + "/perm.yaml' --campaigns 2 --replicates 2 --threads 2 "
                                   "--responses N_x --out '" + dir_ + "/perm' --format json", dir_);
  ASSERT_EQ(quiet.status, 0) << quiet.err;
  EXPECT_EQ(quiet.err.find("warning"), std::string::npos) << quiet.err;
  const CliResult r = RunVodoe("power '" + dir_ + "/wls.yaml' --campaigns 2 --replicates 2 --threads 2 "
                               "--responses N_x --out '" + dir_ + "/wls' --format json", dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string head = "vodoe power: warning: analysis.anova.weights: fit_se ";
  const std::size_t at = r.err.find(head);
  ASSERT_NE(at, std::string::npos) << r.err;
  const std::size_t end = r.err.find('\n', at);
  EXPECT_NE(r.err.substr(at, end - at).find("use weights: none."), std::string::npos) << r.err;  // one line
  EXPECT_EQ(nlohmann::json::parse(r.out)["weights"], "fit_se");
}

TEST_F(PowerCli, BadOptionsAreNamed) {
  CliResult r = RunVodoe("power --replicates 1,0", dir_);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--replicates '1,0'"), std::string::npos) << r.err;
  r = RunVodoe("power --target 1.5", dir_);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--target"), std::string::npos) << r.err;
  r = RunVodoe("power '" + dir_ + "/tiny.yaml' --campaigns 1 --replicates 1 --responses N_q --out '" + dir_ + "/bad'",
               dir_);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("'N_q' is not one of the campaign analysis' responses"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace vodoe::testing
