// What a rejection of a null source means (doe/null_source_checks.h): the cell-centred F tests
// hold alpha on normal homoscedastic data; the fitted-mean contrast and its z equal the closed
// form; and, "Checked by" (c) of issue 22, on a synthetic campaign with known answers the flags
// separate a null source with an estimator artefact (fitted N shifted along TAV, truth flat), a
// null source without one (cam: not flagged), and a miscalibrated test (one cell with 400 times
// the variance of the others, whose F tests reject ≈ 0.19 at alpha 0.05 however the means are) —
// the study names each cause. A log transform of a response with zeros is refused in one line.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "doe/campaign_runner.h"
#include "doe/null_source_checks.h"
#include "doe/power_study.h"
#include "doe/scenario.h"

namespace vodoe::doe {
namespace {

bool Quick() { return std::getenv("VODOE_TEST_QUICK") != nullptr; }

// A 2^3 scenario (height, tav, cam); its flights are never flown here, only its design is used.
const char* const kTwoCubed =
    "name: two-cubed\n"
    "seed: 5\n"
    "factors:\n"
    "  - {name: height, unit: m, levels: [1, 2]}\n"
    "  - {name: tav, unit: rad/s, levels: [0.2, 0.6]}\n"
    "  - {name: cam, levels: ['a', 'b']}\n"
    "design: {type: full}\n";

// Four binomial standard errors of a rate p over n campaigns.
double Tolerance(double p, int n) { return 4.0 * std::sqrt(std::max(p * (1.0 - p), 0.01) / n); }

int Level(const DesignRun& run, std::size_t factor) { return run.levels[factor].level_index; }

// N_x: truth 10 + 1 at height 2 (a real effect), the fit = truth + 1 at TAV 0.6 (the artefact:
// TAV changes the estimate, not the noise) + N(0, 1). N_y: truth 5 everywhere, the fit = truth +
// N(0, σ_c²) with σ² = 400 in design point 0 and 1 elsewhere (no mean difference anywhere).
constexpr double kArtefact = 1.0;
std::vector<FlightResult> SyntheticFlights(const Design& d, int campaigns, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<FlightResult> flights;
  for (int c = 0; c < campaigns; ++c) {
    for (const DesignRun& run : d.runs) {
      FlightResult f;
      f.campaign = c;
      f.run = run.run;
      f.design_point = run.design_point;
      f.replicate = run.replicate;
      f.status = "completed";
      for (int a = 0; a < kAxes; ++a) {
        f.noise[a].tau = {1.0};
        f.noise[a].truth_known = true;
        f.noise[a].truth.n = 1.0;
        f.noise[a].fit.n = 1.0;
      }
      f.noise[0].truth.n = 10.0 + (Level(run, 0) == 1 ? 1.0 : 0.0);
      f.noise[0].fit.n = f.noise[0].truth.n + (Level(run, 1) == 1 ? kArtefact : 0.0) + normal(engine);
      f.noise[1].truth.n = 5.0;
      f.noise[1].fit.n = 5.0 + (run.design_point == 0 ? 20.0 : 1.0) * normal(engine);
      f.ident.ok = true;
      f.ident.e_max = 1.0;
      flights.push_back(std::move(f));
    }
  }
  return flights;
}

class NullSourceStudy : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scenario_ = new Scenario(LoadScenarioText(kTwoCubed, "two-cubed.yaml"));
    options_.replicates = {1, 2};
    options_.campaigns = Quick() ? 200 : 400;
    options_.responses = {"N_x", "N_y"};
    options_.analytic_max_replicates = 4;
    std::vector<Design> designs;
    for (int r : options_.replicates) designs.push_back(ReplicatedDesign(*scenario_, r));
    std::vector<std::vector<FlightResult>> flights(2);
    flights[1] = SyntheticFlights(designs[1], options_.campaigns, 17);
    flights[0] = RegroupFlights(designs[1], flights[1], designs[0], options_.campaigns);
    study_ = new PowerStudy(AnalyzePowerStudy(*scenario_, options_, designs, flights));
  }
  static void TearDownTestSuite() {
    delete study_;
    delete scenario_;
  }
  static const SourcePower& Source(const std::string& response, const std::string& name) {
    for (const ResponsePower& r : study_->responses) {
      if (r.response != response) continue;
      for (const SourcePower& s : r.sources) {
        if (s.source == name) return s;
      }
    }
    throw std::out_of_range(response + " " + name);
  }
  static Scenario* scenario_;
  static PowerStudyOptions options_;
  static PowerStudy* study_;
};
Scenario* NullSourceStudy::scenario_ = nullptr;
PowerStudyOptions NullSourceStudy::options_;
PowerStudy* NullSourceStudy::study_ = nullptr;

TEST_F(NullSourceStudy, OnlyNullSourcesAreChecked) {
  EXPECT_EQ(Source("N_x", "height").truth, TrueEffect::kYes);
  EXPECT_FALSE(Source("N_x", "height").points[1].null_check.computed);
  EXPECT_EQ(Source("N_x", "tav").truth, TrueEffect::kNo);
  EXPECT_TRUE(Source("N_x", "tav").points[1].null_check.computed);
  EXPECT_TRUE(Source("N_y", "cam").points[1].null_check.computed);
}

TEST_F(NullSourceStudy, AnArtefactIsFlaggedAsTheEstimatorsAndTheTestStaysCalibrated) {
  const NullSourceCheck& tav = Source("N_x", "tav").points[1].null_check;
  EXPECT_TRUE(tav.flagged) << tav.explanation;
  EXPECT_EQ(tav.cause, NullSourceCause::kArtefact) << tav.explanation;
  // The fitted TAV contrast is the artefact (true contrast 0), its z large.
  EXPECT_NEAR(tav.artefact.contrast, kArtefact, 4.0 * tav.artefact.se);
  EXPECT_NEAR(tav.artefact.true_contrast, 0.0, 1e-12);
  EXPECT_GT(tav.artefact.z, 10.0);
  // On cell-centred data the (normal, homoscedastic) test holds alpha.
  EXPECT_NEAR(tav.calibration, study_->alpha, Tolerance(study_->alpha, tav.centred.analysed));
  EXPECT_NE(tav.explanation.find("estimator artefact"), std::string::npos) << tav.explanation;
  // It ends with the artefact's usual cause, and the cause measured on the thesis (K along TAV).
  EXPECT_EQ(tav.explanation.substr(tav.explanation.size() - ArtefactCause().size()), ArtefactCause());
  EXPECT_NE(ArtefactCause().find("K along TAV"), std::string::npos);
  // The noncentral F of the fitted means predicts the rate the artefact causes: λ = 16 (1/2)² = 4.
  const PowerPoint& p = Source("N_x", "tav").points[1];
  EXPECT_NEAR(p.mc_power, NoncentralFPower(1, 9, 4.0, study_->alpha), Tolerance(p.mc_power, p.analysed));
}

TEST_F(NullSourceStudy, ANullSourceWithoutArtefactIsNotFlagged) {
  for (const std::string name : {"cam", "height*cam", "tav*cam"}) {
    const NullSourceCheck& c = Source("N_x", name).points[1].null_check;
    SCOPED_TRACE(name);
    EXPECT_FALSE(c.flagged) << c.explanation;
    EXPECT_EQ(c.cause, NullSourceCause::kNone);
    EXPECT_LT(std::abs(c.artefact.z), 3.0);
    EXPECT_NEAR(c.rate, study_->alpha, Tolerance(study_->alpha, options_.campaigns));
  }
}

TEST_F(NullSourceStudy, AHeteroscedasticCellIsFlaggedAsAMiscalibratedTest) {
  // With σ² = 400 in one cell of the r = 2 design the F ratio of every contrast tends to
  // 9 Z1² / (8 Z2² + Z1²) (the big cell's mean against its own pure error): P(F(1, 9) > 5.12) =
  // P(|Cauchy| > 3.25) = 0.186.
  const NullSourceCheck& cam = Source("N_y", "cam").points[1].null_check;
  EXPECT_TRUE(cam.flagged) << cam.explanation;
  EXPECT_EQ(cam.cause, NullSourceCause::kMiscalibrated) << cam.explanation;
  EXPECT_NEAR(cam.calibration, 0.186, Tolerance(0.186, cam.centred.analysed));
  EXPECT_LT(std::abs(cam.artefact.z), 3.0);
  EXPECT_EQ(cam.explanation.find(ArtefactCause()), std::string::npos);  // a miscalibration has no artefact's cause
  EXPECT_NE(cam.explanation.find("test miscalibrated"), std::string::npos) << cam.explanation;
}

TEST_F(NullSourceStudy, TheChanceOfAtLeastOneSpuriousEffectCountsEveryNullSource) {
  ASSERT_EQ(study_->any_null.size(), 2u);
  const RejectionCount& any = study_->any_null[1];
  EXPECT_EQ(any.analysed, options_.campaigns);
  // At least the artefact's rate, and below the sum of the null sources' rates.
  double sum = 0.0, largest = 0.0;
  for (const ResponsePower& r : study_->responses) {
    for (const SourcePower& s : r.sources) {
      if (s.truth != TrueEffect::kNo) continue;
      sum += s.points[1].mc_power;
      largest = std::max(largest, s.points[1].mc_power);
    }
  }
  const double rate = static_cast<double>(any.rejected) / any.analysed;
  EXPECT_GE(rate, largest);
  EXPECT_LE(rate, sum);
}

// ---- the parts against closed forms

TEST(CellCentredRejections, HoldAlphaOnNormalHomoscedasticData) {
  const Scenario s = LoadScenarioText(kTwoCubed, "two-cubed.yaml");
  const Design d = ReplicatedDesign(s, 2);
  const estimation::AnovaModel model = CampaignAnovaModel(s, d, "2way");
  std::vector<std::size_t> cell_of_run;
  for (const DesignRun& run : d.runs) cell_of_run.push_back(static_cast<std::size_t>(run.design_point));
  const int campaigns = 2000;
  std::mt19937_64 engine(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd y(static_cast<Eigen::Index>(d.runs.size()), campaigns);
  for (Eigen::Index k = 0; k < campaigns; ++k) {
    for (Eigen::Index i = 0; i < y.rows(); ++i) y(i, k) = 3.0 * cell_of_run[static_cast<std::size_t>(i)] + normal(engine);
  }
  y(0, 7) = std::nan("");  // a campaign that cannot be analysed is skipped
  const std::vector<RejectionCount> counts = CellCentredRejections(model, cell_of_run, y, 0.05);
  ASSERT_EQ(counts.size(), model.TermNames().size());
  for (std::size_t t = 0; t < counts.size(); ++t) {
    SCOPED_TRACE(model.TermNames()[t]);
    EXPECT_EQ(counts[t].analysed, campaigns - 1);
    // The cell means (0, 3, …, 21) are large effects; centred, every source is null.
    EXPECT_NEAR(static_cast<double>(counts[t].rejected) / counts[t].analysed, 0.05, Tolerance(0.05, campaigns));
  }
}

TEST(FittedMeanContrast, IsTheTwoLevelEffectWithUnequalVariances) {
  const Scenario s = LoadScenarioText(kTwoCubed, "two-cubed.yaml");
  const Design d = ReplicatedDesign(s, 1);
  const estimation::AnovaModel model = CampaignAnovaModel(s, d, "main");
  std::vector<std::size_t> cell_of_run;
  CellSummary cells;
  cells.means.assign(8, 0.0);
  cells.variances.assign(8, 0.0);
  cells.counts.assign(8, 10);
  cells.true_values.assign(8, 0.0);
  double high = 0.0, low = 0.0, var = 0.0;
  for (const DesignRun& run : d.runs) {
    const std::size_t c = static_cast<std::size_t>(run.design_point);
    cell_of_run.push_back(c);
    cells.means[c] = 1.0 + 0.5 * c;
    cells.variances[c] = 1.0 + c;
    cells.true_values[c] = 0.25 * c;
    (Level(run, 1) == 1 ? high : low) += cells.means[c] - cells.true_values[c];
    var += (1.0 + c) / 10.0 / 16.0;  // (1/4)² of each cell's s²/n
  }
  const FittedContrast tav = FittedMeanContrast(model, 1, cell_of_run, cells);  // term 1 = tav
  EXPECT_EQ(tav.df, 1);
  EXPECT_NEAR(tav.contrast - tav.true_contrast, (high - low) / 4.0, 1e-12);
  EXPECT_NEAR(tav.se, std::sqrt(var), 1e-12);
  EXPECT_NEAR(tav.z, (high - low) / 4.0 / std::sqrt(var), 1e-9);
  EXPECT_GT(tav.contrast, 0.0);  // high minus low: the means grow with the design point
  cells.true_values.clear();      // an artefact is a difference from the truth: none without it
  EXPECT_TRUE(std::isnan(FittedMeanContrast(model, 1, cell_of_run, cells).z));
}

TEST(DiagnoseNullSource, NamesTheCauseOnlyWhenTheRateExcludesAlpha) {
  FittedContrast none{.df = 1, .contrast = 0.0, .true_contrast = 0.0, .se = 1.0, .z = 0.5, .wald_p = 0.6};
  FittedContrast big = none;
  big.z = 8.0;
  EXPECT_FALSE(DiagnoseNullSource("N_x: tav", 400, 22, {400, 20}, big, 0.05).flagged);
  EXPECT_EQ(DiagnoseNullSource("N_x: tav", 400, 100, {400, 20}, big, 0.05).cause, NullSourceCause::kArtefact);
  EXPECT_EQ(DiagnoseNullSource("N_x: tav", 400, 100, {400, 80}, none, 0.05).cause, NullSourceCause::kMiscalibrated);
  EXPECT_EQ(DiagnoseNullSource("N_x: tav", 400, 100, {400, 80}, big, 0.05).cause, NullSourceCause::kBoth);
  EXPECT_EQ(DiagnoseNullSource("N_x: tav", 400, 100, {400, 20}, none, 0.05).cause, NullSourceCause::kUnexplained);
  // A conservative test (rate below alpha) cannot be an artefact of the means.
  EXPECT_EQ(DiagnoseNullSource("N_x: tav", 400, 2, {400, 20}, big, 0.05).cause, NullSourceCause::kUnexplained);
}

TEST(PowerStudyTransform, ALogOfResponsesAtTheirBoundIsRefusedInOneLine) {
  Scenario s = LoadScenarioText(std::string(kTwoCubed) + "analysis: {anova: {transform: log}}\n", "log.yaml");
  PowerStudyOptions o;
  o.replicates = {1};
  o.campaigns = 20;
  o.responses = {"N_x"};
  const std::vector<Design> designs = {ReplicatedDesign(s, 1)};
  std::vector<std::vector<FlightResult>> flights = {SyntheticFlights(designs[0], o.campaigns, 1)};
  flights[0][3].noise[0].fit.n = 0.0;  // one fit at its bound
  try {
    AnalyzePowerStudy(s, o, designs, flights);
    FAIL() << "a log of a zero was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("log.yaml:8:"), std::string::npos) << m;
    EXPECT_NE(m.find("analysis.anova.transform: log cannot be applied to N_x: 1 of its 160"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace vodoe::doe
