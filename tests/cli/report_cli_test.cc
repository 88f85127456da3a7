// End-to-end tests of `vodoe report`: a results file written by the store, the page beside it,
// the JSON of what was drawn, and the errors a user meets.
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../results/synthetic_campaign.h"
#include "cli_test_support.h"
#include "results/campaign_store.h"

namespace vodoe {
namespace {

namespace fs = std::filesystem;
using vodoe::testing::RunVodoe;
using vodoe::testing::ScratchDir;

// Two campaigns of a 2^3 design with a fit near a truth that grows with the first factor.
std::string WriteResults(const std::string& dir) {
  doe::CampaignResults r = results::testing::MakeCampaign(
      results::testing::TwoLevelDesign({"height", "tav", "yf"}), 2, [](doe::FlightResult& f, const doe::DesignRun& run) {
        for (auto& a : f.noise) {
          a.truth_known = true;
          a.truth = {.n = 1e-3 * (1.5 + 0.5 * results::testing::Code(run, 0)), .k = 2e-4, .t_b = 5.0, .q_b = 1e-6};
          a.fit = a.truth;
          a.fit.n *= 1.0 + 0.01 * std::sin(run.run + 3.0 * f.campaign);
        }
        f.ident.dsigma_B = 0.1 + 0.01 * run.run;
        f.ident.sigma_G_max = {1.0, 0.5, 0.2 + 0.01 * f.campaign};
        f.ident.e_max = 0.3 + 0.01 * run.run + 0.02 * f.campaign;
      });
  results::testing::AddAnova(r);
  const std::string path = dir + "/results.h5";
  results::WriteCampaignHdf5(path, r);
  return path;
}

TEST(ReportCli, WritesThePageBesideTheResultsAndSaysWhatIsMissing) {
  const std::string dir = ScratchDir("report_cli_beside");
  const std::string h5 = WriteResults(dir);
  const auto r = RunVodoe("report '" + h5 + "' --gnuplot '' --format json", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["report"], (fs::path(dir) / "report.html").string());
  EXPECT_TRUE(j["figures"].empty());
  ASSERT_EQ(j["missing_figures"].size(), 11u);
  EXPECT_NE(j["missing_figures"][0].get<std::string>().find("no gnuplot executable was given"), std::string::npos);
  const std::string html = vodoe::testing::ReadWholeFile(dir + "/report.html");
  EXPECT_NE(html.find("ANOVA of campaign 0"), std::string::npos);
  EXPECT_NE(html.find("Share of the 2 campaigns"), std::string::npos);
}

TEST(ReportCli, DrawsTheFiguresIntoOut) {
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) GTEST_SKIP() << "gnuplot is not on PATH";
  const std::string dir = ScratchDir("report_cli_out");
  const std::string h5 = WriteResults(dir);
  const auto r = RunVodoe("report '" + h5 + "' --out '" + dir + "/page'", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  // Only the model building's and the interpolation's figures are missing: these synthetic
  // results hold no scenario.
  EXPECT_EQ(r.out, dir + "/page/report.html\nmissing figure model_selection: nothing to draw: the results hold no "
                         "simulation scenario (logged flights have no generator to compare with)\nmissing figure "
                         "interpolation_stability: nothing to draw: the results hold no simulation scenario (logged "
                         "flights)\nmissing figure identification_bias: nothing to draw: no flight carries the "
                         "generator's state-space dynamics (error_model.components: [state_space] alone gives them)\n"
                         "missing figure cross_validation: nothing to draw: the results hold no simulation scenario "
                         "(the actual error needs an independent campaign)\n");
  EXPECT_TRUE(fs::exists(dir + "/page/figures/allan_first_flight.png"));
}

TEST(ReportCli, ErrorsNameTheFileOrTheOption) {
  const std::string dir = ScratchDir("report_cli_errors");
  auto r = RunVodoe("report '" + dir + "/no_such.h5'", dir);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("no_such.h5"), std::string::npos) << r.err;
  r = RunVodoe("report", dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("RESULTS.h5"), std::string::npos) << r.err;
  r = RunVodoe("report '" + dir + "/no_such.h5' --alpha 2", dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--alpha"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace vodoe
