// The model-building study (issue 10, part 2): the thesis' chapter 4 re-run on every Monte Carlo
// campaign of a run whose noise comes from known per-factor models, checked against them — a
// true term is selected in most campaigns, a null term at about the rule's α, the coefficients
// and the cell predictions are unbiased within their Monte Carlo error; without model truth
// (noise.source: cells) only the cell predictions are compared.
#include "doe/model_building_study.h"

#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "doe/campaign_runner.h"
#include "doe/scenario.h"
#include "small_campaign.h"

namespace vodoe::doe {
namespace {

// N_x = 2e-3 + 4e-3·height (3e-3 + 4e-3·height with yaw following); every other coefficient
// constant per level of yf; tav has no effect anywhere. The replicates of a cell share one flown
// path (reuse: cell) and draw their own VO error on it: the study is of the fitted noise terms, not
// of the paths, and under ASan + UBSan the test binary takes 44 CPU s instead of 64.
std::string ModelsScenario() {
  return "name: model-building\n"
         "seed: 21\n"
         "factors:\n"
         "  - {name: height, unit: m, levels: [1, 2]}\n"
         "  - {name: tav, unit: rad/s, levels: [0.4, 0.6]}\n"
         "  - {name: yf, levels: [\"no\", \"yes\"]}\n"
         "design: {type: full, replicates: 2, randomize: false}\n"
         "flight:\n"
         "  physics_rate: 250\n"
         "  reuse: cell\n"
         "  factors: {height: height, tav: tav, yaw_following: yf, yaw_following_on: \"yes\"}\n"
         "  trajectory: {laps: 1, hover_time: 0.5, ground_time: 0.5, line_length: 0.5, climb_speed: 1.0,\n"
         "               cruise_speed: 1.0, ramp_time: 1.5}\n"
         "error_model:\n"
         "  components: [noise]\n"
         "  noise:\n"
         "    source: models\n"
         "    models:\n"
         "      without_yf:\n"
         "        N: {x: {terms: [height], coef: [0.002, 0.004]}, y: {terms: [], coef: [0.003]}, z: {terms: [], coef: [0.002]}}\n"
         "        K: {x: {terms: [], coef: [0.004]}, y: {terms: [], coef: [0.004]}, z: {terms: [], coef: [0.003]}}\n"
         "      with_yf:\n"
         "        N: {x: {terms: [height], coef: [0.003, 0.004]}, y: {terms: [], coef: [0.005]}, z: {terms: [], coef: [0.003]}}\n"
         "        K: {x: {terms: [], coef: [0.006]}, y: {terms: [], coef: [0.005]}, z: {terms: [], coef: [0.004]}}\n"
         "analysis: {noise_model: nk}\n";
}

CampaignResults RunCampaigns(const Scenario& s, int campaigns) {
  CampaignResults r;
  r.design = BuildScenarioDesign(s);
  r.campaigns = campaigns;
  r.noise_model = s.analysis.noise_model;
  r.flights = RunFlights(s, r.design, {.campaigns = campaigns}, {}, nullptr);
  return r;
}

const TermRecovery& Row(const ModelBuildingStudy& s, const std::string& response, const std::string& level,
                        const std::string& term) {
  for (const TermRecovery& t : s.terms) {
    if (t.response == response && t.split_level == level && t.term == term) return t;
  }
  throw std::runtime_error("no row " + response + " " + level + " " + term);
}

constexpr int kCampaigns = 16;

// One run of the study for every check (256 flights; under ASan each ctest process would fly
// them again, so the checks below are parts of one test).
const ModelBuildingStudy& Study() {
  static const Scenario scenario = LoadScenarioText(ModelsScenario(), "models.yaml");
  static const CampaignResults results = RunCampaigns(scenario, kCampaigns);
  static const ModelBuildingStudy study = RunModelBuildingStudy(results, scenario, {});
  return study;
}

void SplitsByTheYawFollowingFactorAndUsesEveryCampaign(const ModelBuildingStudy& study) {
  EXPECT_EQ(study.split_factor, "yf");
  EXPECT_EQ(study.rule, "p<0.05");
  EXPECT_EQ(study.campaigns, kCampaigns);
  EXPECT_EQ(study.skipped_campaigns, 0);
  EXPECT_TRUE(study.coefficient_truth_known);
  // N and K × 3 axes × 2 levels, each with the intercept and the two candidates height, tav.
  EXPECT_EQ(study.terms.size(), 2u * 3u * 2u * 3u);
  EXPECT_EQ(study.cells.size(), 2u * 3u * 8u);
}

void TheTrueHeightTermIsFoundAndItsCoefficientRecovered(const ModelBuildingStudy& study) {
  for (const char* level : {"no", "yes"}) {
    SCOPED_TRACE(level);
    const TermRecovery& h = Row(study, "N_x", level, "height");
    EXPECT_TRUE(h.truth_in_model);
    EXPECT_DOUBLE_EQ(h.truth, 0.004);
    EXPECT_EQ(h.campaigns, kCampaigns);
    EXPECT_GE(h.selected_rate, 0.9);
    std::printf("N_x height, yf %s: selected in %d of %d campaigns, bias %.3g, rmse %.3g\n", level, h.selected, h.campaigns, h.bias, h.rmse);
    // Unbiased within its Monte Carlo error (the spread over campaigns is about the RMSE).
    EXPECT_LT(std::abs(h.bias), 4.0 * h.rmse / std::sqrt(static_cast<double>(h.campaigns)) + 1e-12) << h.bias;
    const TermRecovery& i = Row(study, "N_x", level, "(Intercept)");
    EXPECT_DOUBLE_EQ(i.truth, std::string(level) == "no" ? 0.002 : 0.003);
    EXPECT_EQ(i.selected, i.campaigns);
  }
}

void NullTermsAreSelectedAtAboutTheRulesAlpha(const ModelBuildingStudy& study) {
  int trials = 0, selected = 0;
  for (const TermRecovery& t : study.terms) {
    if (t.term == "(Intercept)" || t.truth_in_model) continue;
    EXPECT_EQ(t.truth, 0.0) << t.response << " " << t.term;
    trials += t.campaigns;
    selected += t.selected;
  }
  // 22 null rows (tav everywhere, height off N_x) × 16 campaigns: the binomial's 99.9 % band
  // around 0.05 reaches about 0.09. A true effect leaking into the null terms would exceed it.
  ASSERT_GT(trials, 300);
  const double rate = static_cast<double>(selected) / trials;
  EXPECT_LT(rate, 0.09) << selected << " of " << trials;
  std::printf("null terms selected in %d of %d models (%.3f)\n", selected, trials, rate);
}

void CellPredictionsAreUnbiasedAgainstTheGeneratedTruth(const ModelBuildingStudy& study) {
  for (const CellPrediction& p : study.cells) {
    SCOPED_TRACE(p.response + " at " + p.cell);
    ASSERT_TRUE(std::isfinite(p.truth));
    EXPECT_EQ(p.campaigns, kCampaigns);
    // A model fitted on 4 runs per level: its prediction's spread is about the RMSE.
    EXPECT_LT(std::abs(p.bias), 4.0 * p.rmse / std::sqrt(static_cast<double>(p.campaigns)) + 0.02 * p.truth);
  }
}

void CrossValidationIsMeasuredAgainstTheNextCampaignsError(const ModelBuildingStudy& study) {
  // N, K × 3 axes × 2 levels, each by leave-one-out and 4-fold.
  ASSERT_EQ(study.cross_validation.size(), 2u * 3u * 2u * 2u);
  for (const CrossValidation& v : study.cross_validation) {
    SCOPED_TRACE(v.response + " yf=" + v.split_level + " " + v.scheme);
    EXPECT_EQ(v.k, v.scheme == "loo" ? 8 : 4);  // 8 runs per level of yf (2 replicates of 4 cells)
    ASSERT_EQ(v.campaigns, kCampaigns);
    // PRESS residuals e/(1 − h) are never smaller than the residuals: CV ≥ in-sample, exactly.
    if (v.scheme == "loo") {
      EXPECT_GE(v.cv_rmse, v.in_sample_rmse);
    }
    // The in-sample error is optimistic against a new campaign of the same design; CV estimates
    // that error (a factor 1.5 allows for 16 campaigns' Monte Carlo error of an RMS).
    EXPECT_LT(v.in_sample_rmse, v.actual_rmse);
    EXPECT_GT(v.cv_rmse, v.actual_rmse / 1.5);
    EXPECT_LT(v.cv_rmse, v.actual_rmse * 1.5);
    std::printf("%s yf=%s %s: cv %.3g in-sample %.3g actual %.3g\n", v.response.c_str(), v.split_level.c_str(),
                v.scheme.c_str(), v.cv_rmse, v.in_sample_rmse, v.actual_rmse);
  }
}

TEST(ModelBuildingStudy, ChapterFourOnEveryCampaignRecoversTheGeneratingModels) {
  const ModelBuildingStudy& study = Study();
  {
    SCOPED_TRACE("SplitsByTheYawFollowingFactorAndUsesEveryCampaign");
    SplitsByTheYawFollowingFactorAndUsesEveryCampaign(study);
  }
  {
    SCOPED_TRACE("TheTrueHeightTermIsFoundAndItsCoefficientRecovered");
    TheTrueHeightTermIsFoundAndItsCoefficientRecovered(study);
  }
  {
    SCOPED_TRACE("NullTermsAreSelectedAtAboutTheRulesAlpha");
    NullTermsAreSelectedAtAboutTheRulesAlpha(study);
  }
  {
    SCOPED_TRACE("CellPredictionsAreUnbiasedAgainstTheGeneratedTruth");
    CellPredictionsAreUnbiasedAgainstTheGeneratedTruth(study);
  }
  {
    SCOPED_TRACE("CrossValidationIsMeasuredAgainstTheNextCampaignsError");
    CrossValidationIsMeasuredAgainstTheNextCampaignsError(study);
  }
}

TEST(ModelBuildingStudy, TheTrueTermIsSelectedMoreOftenWithMoreReplicates) {
  // The same campaign with one replicate per cell: 4 runs per level of yf, one residual degree
  // of freedom per model, so the F test of height has little power.
  std::string text = ModelsScenario();
  const std::string two = "replicates: 2";
  text.replace(text.find(two), two.size(), "replicates: 1");
  const Scenario one = LoadScenarioText(text, "models_r1.yaml");
  const ModelBuildingStudy single = RunModelBuildingStudy(RunCampaigns(one, kCampaigns), one, {});
  const ModelBuildingStudy& doubled = Study();
  int fewer = 0;
  for (const char* level : {"no", "yes"}) {
    const double r1 = Row(single, "N_x", level, "height").selected_rate;
    const double r2 = Row(doubled, "N_x", level, "height").selected_rate;
    std::printf("N_x height, yf %s: selected in %.3f of the campaigns with 1 replicate, %.3f with 2\n", level, r1, r2);
    EXPECT_LE(r1, r2) << level;
    fewer += r1 < r2;
  }
  EXPECT_GE(fewer, 1);
}

TEST(ModelBuildingStudy, WithoutModelTruthOnlyTheCellsAreCompared) {
  const Scenario s = LoadScenarioText(testing::kSmallCampaignYaml, "small.yaml");
  const CampaignResults r = RunCampaigns(s, 3);
  const ModelBuildingStudy study = RunModelBuildingStudy(r, s, {});
  EXPECT_FALSE(study.coefficient_truth_known);
  EXPECT_EQ(study.split_factor, "");  // the small campaign has no yaw-following factor
  EXPECT_EQ(study.campaigns, 3);
  ASSERT_FALSE(study.terms.empty());
  for (const TermRecovery& t : study.terms) EXPECT_TRUE(std::isnan(t.truth)) << t.response << " " << t.term;
  ASSERT_FALSE(study.cells.empty());
  for (const CellPrediction& p : study.cells) EXPECT_TRUE(std::isfinite(p.truth)) << p.response;
  ModelBuildingOptions by_light;
  by_light.split_by = "light";
  EXPECT_THROW(RunModelBuildingStudy(r, s, by_light), std::invalid_argument);
  ModelBuildingOptions one_fold;
  one_fold.folds = 1;
  EXPECT_THROW(RunModelBuildingStudy(r, s, one_fold), std::invalid_argument);
}

}  // namespace
}  // namespace vodoe::doe
