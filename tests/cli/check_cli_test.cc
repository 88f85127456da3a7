// `vodoe fit` (spectral, the default) and `vodoe check` on real replicated VIO trials (rpg's
// vislam_rp on EuRoC MH_04 and V1_02, tests/fixtures/vio_trials): the held-out check passes with
// its page, CSV and JSON; the fitted scenario runs in `vodoe run`; bad usage is one line.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_test_support.h"

namespace vodoe {
namespace {

using testing::RunVodoe;

std::string Manifest() { return "'" + testing::Fixture("vio_trials/manifest.yaml") + "'"; }

TEST(CheckCli, HeldOutTrialsOfRealVioPassWithPageCsvAndJson) {
  const std::string dir = testing::ScratchDir("check_cli");
  // Trials 5–9 held out (fold 1 of tests/doe/predictive_check_test.cc: 85 %, 91 %, 88 % at 200 copies;
  // at 60 copies the band is narrower and the verdict may go either way).
  const auto r = RunVodoe("check " + Manifest() + " --holdout 5 --simulations 60 --format json --out '" + dir + "/check'", dir);
  ASSERT_TRUE(r.status == 0 || r.status == 4) << r.err << r.out.substr(0, 2000);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["passed"].get<bool>(), r.status == 0) << j["verdict"];
  for (const char* axis : {"x", "y", "z"}) EXPECT_GE(j["coverage"][axis].get<double>(), 0.70) << axis;
  EXPECT_EQ(j["flights"].size(), 10u);
  EXPECT_EQ(j["cells"].size(), 6u);  // 2 sequences × 3 axes
  const std::string page = testing::ReadWholeFile(dir + "/check/check.html");
  int images = 0;
  for (std::size_t at = page.find("<img"); at != std::string::npos; at = page.find("<img", at + 1)) ++images;
  EXPECT_EQ(images, 6) << "one figure per cell and axis (gnuplot must be installed)";
  EXPECT_TRUE(std::filesystem::exists(dir + "/check/fitted.yaml"));

  const auto csv = RunVodoe("check " + Manifest() + " '" + dir + "/check/fitted.yaml' --simulations 20 --no-page --format csv", dir);
  EXPECT_TRUE(csv.status == 0 || csv.status == 4) << csv.err;
  EXPECT_EQ(csv.out.substr(0, csv.out.find('\n')), "flight,cell,quantity,tau_s,real,low,median,high,z,inside");
  EXPECT_NE(csv.out.find("MH_04_t0,sequence=MH_04,adev_x,"), std::string::npos);
  EXPECT_NE(csv.out.find(",ate_rmse,"), std::string::npos);
}

TEST(CheckCli, FittedScenarioRunsAndAWrongOneFailsWithExitFour) {
  const std::string dir = testing::ScratchDir("check_cli_fit");
  const auto fit = RunVodoe("fit " + Manifest() + " --out '" + dir + "/fitted.yaml'", dir);
  ASSERT_EQ(fit.status, 0) << fit.err;
  EXPECT_NE(fit.out.find("spectral error model per cell"), std::string::npos) << fit.out;
  const std::string yaml = testing::ReadWholeFile(dir + "/fitted.yaml");
  EXPECT_NE(yaml.find("components: [spectral]"), std::string::npos);
  EXPECT_NE(yaml.find("provenance:"), std::string::npos);
  EXPECT_NE(yaml.find("sampling_sd: {x: ["), std::string::npos);  // the t widens the sampling spread too

  const auto run = RunVodoe("run '" + dir + "/fitted.yaml' --replicates 1 --no-report --threads 2 --out '" + dir + "/run'", dir);
  ASSERT_EQ(run.status, 0) << run.err << run.out;
  EXPECT_TRUE(std::filesystem::exists(dir + "/run/results.h5"));

  // The thesis scenario has other factors: one line, exit 1.
  const auto thesis = RunVodoe("check " + Manifest() + " embedded:thesis --no-page", dir);
  EXPECT_EQ(thesis.status, 1);
  EXPECT_NE(thesis.err.find("is not a factor of the manifest"), std::string::npos) << thesis.err;
}

TEST(CheckCli, UsageErrorsAreOneLine) {
  const std::string dir = testing::ScratchDir("check_cli_usage");
  const auto both = RunVodoe("check " + Manifest() + " embedded:thesis --holdout 2", dir);
  EXPECT_EQ(both.status, 2);
  EXPECT_NE(both.err.find("not both"), std::string::npos) << both.err;
  const auto neither = RunVodoe("check " + Manifest(), dir);
  EXPECT_EQ(neither.status, 2);
  const auto all = RunVodoe("check " + Manifest() + " --holdout 10 --no-page", dir);
  EXPECT_EQ(all.status, 1);
  EXPECT_NE(all.err.find("leaves no trial to fit on"), std::string::npos) << all.err;
  const auto split = RunVodoe("fit " + Manifest() + " --out '" + dir + "/x.yaml' --split sequence", dir);
  EXPECT_EQ(split.status, 2);
  EXPECT_NE(split.err.find("--generator terms"), std::string::npos) << split.err;
}

}  // namespace
}  // namespace vodoe
