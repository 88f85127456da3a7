// WriteReport on a synthetic two-campaign run: the page and its tables, the figures as PNGs
// when gnuplot is there, the list of missing figures when it is not, and the errors.
#include "results/report.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "estimation/allan/noise_terms.h"
#include "results/report_statistics.h"
#include "synthetic_campaign.h"

namespace vodoe::results {
namespace {

namespace fs = std::filesystem;

using testing::AddAnova;
using testing::Code;
using testing::MakeCampaign;
using testing::TwoLevelDesign;

const std::vector<std::string> kFigures = {"allan_first_flight",      "main_effects_noise",
                                           "main_effects_characteristics", "effects_normal_plot",
                                           "rejection_rates",         "bias_distributions",
                                           "characteristics_per_run"};
// The figures these synthetic results cannot have: the model building and the matrix interpolation
// re-run need the scenario a campaign was simulated from (their scenario text is not one); the
// Chromium test (tests/browser) checks them drawn on a real run.
const std::string kNotDrawnHere = "model_selection: nothing to draw";
const std::string kAlsoNotDrawnHere = "interpolation_stability: nothing to draw";
// … nor the true dynamics of a state-space error model, nor a scenario to cross-validate with.
const std::string kNoTruthHere = "identification_bias: nothing to draw";
const std::string kNoCrossValidationHere = "cross_validation: nothing to draw";
// A drawn figure of this report is tens of kB; an empty or truncated PNG is far smaller.
constexpr std::uintmax_t kMinPngBytes = 10000;

// A 2^3 campaign (height, tav, yf), 2 Monte Carlo campaigns: the true N grows with height, the
// fits scatter a few per cent around the truth, and one flight of campaign 2 crashed.
doe::CampaignResults TwoCampaigns() {
  const doe::Design design = TwoLevelDesign({"height", "tav", "yf"});
  doe::CampaignResults r = MakeCampaign(design, 2, [](doe::FlightResult& f, const doe::DesignRun& run) {
    for (int axis = 0; axis < doe::kAxes; ++axis) {
      doe::AxisNoiseResult& a = f.noise[static_cast<std::size_t>(axis)];
      a.truth_known = true;
      a.truth = {.n = 1e-3 * (1.0 + 0.5 * Code(run, 0)) * (1.0 + 0.2 * axis), .k = 2e-4, .t_b = 5.0, .q_b = 1e-6};
      const double wobble = 0.03 * std::sin(run.run + 7.0 * f.campaign + axis);
      a.fit = {.n = a.truth.n * (1.0 + wobble), .k = a.truth.k * (1.0 - 2.0 * wobble), .t_b = 5.0 * (1.0 + 3.0 * wobble),
               .q_b = a.truth.q_b * (1.0 + wobble)};
      a.tau.clear();
      a.adev.clear();
      a.ci_low.clear();
      a.ci_high.clear();
      for (int i = 0; i < 11; ++i) {
        const double tau = 0.05 * std::pow(2.0, i);
        const double adev = std::sqrt(estimation::ModelAvar(a.truth, tau)) * (1.0 + 0.05 * std::sin(i + f.campaign));
        a.tau.push_back(tau);
        a.adev.push_back(adev);
        a.ci_low.push_back(adev * (0.9 - 0.02 * i));
        a.ci_high.push_back(adev * (1.1 + 0.03 * i));
      }
    }
    f.ident.order = 4;
    f.ident.dsigma_B = 0.1 + 0.02 * run.run + 0.01 * f.campaign;
    f.ident.sigma_G_max = {1.0 + 0.1 * Code(run, 1), 0.5 + 0.01 * run.run, 0.2};
    f.ident.e_max = 0.3 + 0.05 * Code(run, 1) + 0.01 * f.campaign + 0.002 * run.run;
  });
  doe::FlightResult& crashed = r.flights[8 + 2];  // campaign 2, run 3
  crashed.status = "wall collision";
  crashed.ident.ok = false;
  crashed.ident.error = "identification needs 200 samples, got 12 <short>";
  r.scenario_name = "synthetic & co";
  r.scenario_text = "seed: 7\n# <b>not bold</b>\n";
  AddAnova(r);
  return r;
}

std::string Read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

ReportOptions WithGnuplot(const std::string& gnuplot, double alpha = 0.05) {
  ReportOptions o;
  o.gnuplot = gnuplot;
  o.alpha = alpha;
  return o;
}

bool GnuplotAvailable() { return std::system("command -v gnuplot > /dev/null 2>&1") == 0; }

class ReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("vodoe_report_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

std::string Format(const char* format, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

TEST_F(ReportTest, PageHoldsTheTablesWithEscapedText) {
  const doe::CampaignResults r = TwoCampaigns();
  const std::string html_path = WriteReport(r, dir_.string(), WithGnuplot(""));
  EXPECT_EQ(html_path, (dir_ / "report.html").string());
  const std::string html = Read(html_path);
  EXPECT_NE(html.find("<title>vodoe campaign: synthetic &amp; co</title>"), std::string::npos);
  EXPECT_NE(html.find("# &lt;b&gt;not bold&lt;/b&gt;"), std::string::npos);  // the scenario file, escaped
  EXPECT_EQ(html.find("<b>not bold</b>"), std::string::npos);
  for (const char* section : {"Scenario and provenance", "Run sheet", "ANOVA of campaign 0",
                              "Rejection rates over the campaigns", "Noise-term fits against the truth",
                              "Identified models", "Failed flights"}) {
    EXPECT_NE(html.find(section), std::string::npos) << section;
  }
  // The ANOVA of N_x in campaign 1: height drives the true N, so it is significant and marked.
  const doe::ResponseAnova& nx = r.anova[0].responses[0];
  ASSERT_TRUE(nx.ok);
  ASSERT_EQ(nx.sources[0].name, "height");
  ASSERT_LT(nx.sources[0].p, 0.05);
  EXPECT_NE(html.find("<td class=\"text\">height *</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>" + Format("%.3g", nx.sources[0].f) + "</td>"), std::string::npos);
  // Rejection rates: 2 campaigns; the characteristics of campaign 2 were not analysed (a crash).
  EXPECT_NE(html.find("Share of the 2 campaigns"), std::string::npos);
  EXPECT_NE(html.find("1 not analysed"), std::string::npos);
  EXPECT_NE(html.find("class=\"power\""), std::string::npos);   // height on N: the truth has it
  EXPECT_NE(html.find("class=\"typeI\""), std::string::npos);   // tav on N: it has not
  // Bias of N_x over the 15 completed flights.
  const BiasSummary bias = NoiseTermBias(r)[0];
  ASSERT_EQ(bias.relative_errors.size(), 15u);
  EXPECT_NE(html.find("<td>15</td><td>1</td><td>" + Format("%.4g", bias.mean) + "</td>"), std::string::npos);
  // The failed flight, its identification error escaped.
  EXPECT_NE(html.find("wall collision"), std::string::npos);
  EXPECT_NE(html.find("got 12 &lt;short&gt;"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "report.html.partial"));
}

TEST_F(ReportTest, FiguresAreValidPngsReferencedByThePage) {
  if (!GnuplotAvailable()) GTEST_SKIP() << "gnuplot is not on PATH (scripts/install-deps.sh installs gnuplot-nox)";
  const ReportFiles files = WriteReportFiles(TwoCampaigns(), dir_.string());
  std::string missing;
  for (const auto& m : files.missing_figures) missing += m + "\n";
  ASSERT_EQ(files.missing_figures.size(), 4u) << missing;
  EXPECT_EQ(files.missing_figures[0].rfind(kNotDrawnHere, 0), 0u) << missing;
  EXPECT_EQ(files.missing_figures[1].rfind(kAlsoNotDrawnHere, 0), 0u) << missing;
  EXPECT_EQ(files.missing_figures[2].rfind(kNoTruthHere, 0), 0u) << missing;
  EXPECT_EQ(files.missing_figures[3].rfind(kNoCrossValidationHere, 0), 0u) << missing;
  ASSERT_EQ(files.figures.size(), kFigures.size());
  const std::string html = Read(files.html);
  for (const std::string& name : kFigures) {
    const fs::path png = dir_ / "figures" / (name + ".png");
    ASSERT_TRUE(fs::exists(png)) << png;
    EXPECT_GT(fs::file_size(png), kMinPngBytes) << png;
    const std::string bytes = Read(png);
    EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << png;
    EXPECT_FALSE(fs::exists(png.string() + ".partial")) << png;
    EXPECT_NE(html.find("<img src=\"figures/" + name + ".png\" alt=\""), std::string::npos) << name;
  }
  EXPECT_NE(html.find("<li><b>model_selection.png</b>"), std::string::npos);
  EXPECT_NE(html.find("<li><b>interpolation_stability.png</b>"), std::string::npos);
  EXPECT_NE(html.find("<li><b>identification_bias.png</b>"), std::string::npos);
  EXPECT_NE(html.find("<li><b>cross_validation.png</b>"), std::string::npos);
}

TEST_F(ReportTest, SelfContainedPageEmbedsEveryFigureAndWritesNoOtherFile) {
  if (!GnuplotAvailable()) GTEST_SKIP() << "gnuplot is not on PATH (scripts/install-deps.sh installs gnuplot-nox)";
  ReportOptions options;
  options.self_contained = true;
  const ReportFiles files = WriteReportFiles(TwoCampaigns(), dir_.string(), options);
  ASSERT_EQ(files.missing_figures.size(), 4u);
  EXPECT_EQ(files.missing_figures[0].rfind(kNotDrawnHere, 0), 0u) << files.missing_figures[0];
  EXPECT_EQ(files.missing_figures[1].rfind(kAlsoNotDrawnHere, 0), 0u) << files.missing_figures[1];
  EXPECT_EQ(files.missing_figures[2].rfind(kNoTruthHere, 0), 0u) << files.missing_figures[2];
  EXPECT_EQ(files.missing_figures[3].rfind(kNoCrossValidationHere, 0), 0u) << files.missing_figures[3];
  ASSERT_EQ(files.figures.size(), kFigures.size());
  // One file: no figures/ directory, nothing else beside the page.
  std::vector<std::string> written;
  for (const auto& entry : fs::directory_iterator(dir_)) written.push_back(entry.path().filename().string());
  ASSERT_EQ(written, std::vector<std::string>{"report.html"});
  const std::string html = Read(files.html);
  EXPECT_EQ(html.find("src=\"figures/"), std::string::npos);
  for (std::size_t i = 0; i < kFigures.size(); ++i) {
    const std::string& name = kFigures[i];
    EXPECT_EQ(files.figures[i], files.html + "#fig-" + name);
    // A base64 PNG begins with the encoded signature 89 50 4E 47 0D 0A 1A 0A.
    const std::string img = "<figure id=\"fig-" + name + "\"><img src=\"data:image/png;base64,iVBORw0KGgo";
    const std::size_t at = html.find(img);
    ASSERT_NE(at, std::string::npos) << name;
    const std::size_t end = html.find('"', at + img.size());
    EXPECT_GT(end - at, kMinPngBytes * 4 / 3) << name << ": the embedded figure is too small to be a drawn PNG";
  }
}

TEST_F(ReportTest, WithoutGnuplotThePageListsTheMissingFigures) {
  const doe::CampaignResults r = TwoCampaigns();
  if (GnuplotAvailable()) WriteReport(r, dir_.string());  // leaves figures a later page must not keep
  const ReportFiles files = WriteReportFiles(r, dir_.string(), WithGnuplot("no-such-gnuplot"));
  EXPECT_TRUE(files.figures.empty());
  // and model_selection, interpolation_stability, identification_bias, cross_validation
  ASSERT_EQ(files.missing_figures.size(), kFigures.size() + 4);
  const std::string html = Read(files.html);
  EXPECT_NE(html.find("Figures not drawn"), std::string::npos);
  for (const std::string& name : kFigures) {
    EXPECT_NE(html.find("<li><b>" + name + ".png</b>"), std::string::npos) << name;
    EXPECT_FALSE(fs::exists(dir_ / "figures" / (name + ".png"))) << name << " of the earlier report was kept";
  }
  EXPECT_NE(html.find("the gnuplot executable &#39;no-such-gnuplot&#39; was not found on PATH"), std::string::npos);
  EXPECT_EQ(html.find("<img"), std::string::npos);
  EXPECT_NE(html.find("ANOVA of campaign 0"), std::string::npos);  // the tables are still there
}

TEST_F(ReportTest, OneCampaignSaysRejectionRatesNeedMore) {
  doe::CampaignResults r = TwoCampaigns();
  r.campaigns = 1;
  r.flights.resize(8);
  r.anova.resize(1);
  const ReportFiles files = WriteReportFiles(r, dir_.string(), WithGnuplot(GnuplotAvailable() ? "gnuplot" : ""));
  const std::string html = Read(files.html);
  EXPECT_NE(html.find("rejection rates need two or more Monte Carlo campaigns"), std::string::npos);
  if (GnuplotAvailable()) {
    ASSERT_EQ(files.missing_figures.size(), 5u);
    EXPECT_EQ(files.missing_figures[0].rfind("rejection_rates: nothing to draw", 0), 0u) << files.missing_figures[0];
    EXPECT_EQ(files.missing_figures[1].rfind(kNotDrawnHere, 0), 0u) << files.missing_figures[1];
    EXPECT_EQ(files.missing_figures[2].rfind(kAlsoNotDrawnHere, 0), 0u) << files.missing_figures[2];
    EXPECT_EQ(files.missing_figures[3].rfind(kNoTruthHere, 0), 0u) << files.missing_figures[3];
    EXPECT_EQ(files.missing_figures[4].rfind(kNoCrossValidationHere, 0), 0u) << files.missing_figures[4];
  }
}

// Flights of the state-space error component alone carry the true dynamics: the identification
// bias figure is drawn from their variants (the Chromium test's thesis run has none).
TEST_F(ReportTest, StateSpaceTruthDrawsTheIdentificationBiasFigure) {
  if (!GnuplotAvailable()) GTEST_SKIP() << "gnuplot is not on PATH (scripts/install-deps.sh installs gnuplot-nox)";
  doe::CampaignResults r = TwoCampaigns();
  int i = 0;
  for (doe::FlightResult& f : r.flights) {
    f.ident_variants.clear();
    for (const char* input : {"vo_position", "true_position"}) {
      doe::IdentVariant v;
      v.method = "po-moesp";
      v.input = input;
      v.ident = f.ident;
      v.truth_known = true;
      const double scale = std::string(input) == "vo_position" ? 1.0 : 0.05;
      v.eig_abs_true = {0.998, 0.99, 0.97};
      v.eig_abs = {0.998 - scale * 0.002, 0.99 - scale * 0.01, 0.97 - scale * (0.2 + 0.01 * (i % 3))};
      v.rel_h2_error = scale * (0.8 + 0.1 * (i % 4));
      v.rel_h2_noise_error = scale * (2.0 + 0.2 * (i % 5));
      v.rel_freq_error = scale * (1.5 + 0.1 * (i % 2));
      f.ident_variants.push_back(v);
    }
    ++i;
  }
  const ReportFiles files = WriteReportFiles(r, dir_.string());
  for (const std::string& m : files.missing_figures) EXPECT_EQ(m.rfind("identification_bias", 0), std::string::npos) << m;
  const fs::path png = dir_ / "figures" / "identification_bias.png";
  ASSERT_TRUE(fs::exists(png));
  EXPECT_GT(fs::file_size(png), kMinPngBytes);
  EXPECT_NE(Read(files.html).find("<img src=\"figures/identification_bias.png\""), std::string::npos);
}

TEST_F(ReportTest, UnwritableDirectoryIsAnErrorNamingIt) {
  fs::create_directories(dir_);
  const fs::path file = dir_ / "a_file";
  std::ofstream(file) << "not a directory";
  const std::string target = (file / "report").string();
  try {
    WriteReport(TwoCampaigns(), target, WithGnuplot(""));
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(target), std::string::npos) << e.what();
  }
  EXPECT_THROW(WriteReport(TwoCampaigns(), dir_.string(), WithGnuplot("", 1.0)), std::invalid_argument);
}

}  // namespace
}  // namespace vodoe::results
