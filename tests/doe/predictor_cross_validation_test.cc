// Tests of the Kalman predictors' cross-validation (doe/predictor_cross_validation.h): the flights
// flown again are the ones the stored models were identified on; with the thesis-like innovation
// noise a predictor identified on another flight of the cell predicts a flight worse than the
// flight's own (by a margin measured from these runs); a three-level TAV design validates the
// interpolated model at the level left out of its fit.
#include <cmath>
#include <iostream>
#include <string>

#include <gtest/gtest.h>

#include "doe/campaign_runner.h"
#include "doe/flight_analysis.h"
#include "doe/predictor_cross_validation.h"
#include "doe/scenario.h"

namespace vodoe::doe {
namespace {

// Measured on the 16 (model, flight) pairs of the test below (seed 9, 4 test campaigns): held out /
// in sample = 1.011 for E_abs (1.007–1.015 per axis) with K and Σe fitted by prediction error —
// a flight's own predictor is fitted to its own data, so the held-out one is worse, but only
// slightly: the models generalise within the cell. (With the subspace Riccati K of before,
// whose Σe was 10³ times the residuals' covariance, the ratio was 1.19.)
constexpr double kHeldOutAtLeast = 1.0;
constexpr double kHeldOutAtMost = 1.05;

std::string ScenarioYaml(const std::string& tav_levels, int replicates) {
  return "name: pcv\n"
         "seed: 9\n"
         "factors:\n"
         "  - {name: height, unit: m, levels: [1, 2]}\n"
         "  - {name: tav, unit: rad/s, levels: " + tav_levels + "}\n"
         "design: {type: full, replicates: " + std::to_string(replicates) + "}\n"
         "flight:\n"
         "  physics_rate: 250\n"
         "  trajectory: {laps: 2, hover_time: 0.5, ground_time: 0.5, line_length: 0.5, climb_speed: 1.0,\n"
         "               cruise_speed: 1.0, ramp_time: 1.5}\n"
         "error_model:\n"
         "  components: [state_space]\n"
         "  state_space: {source: thesis, variable: tav, input: vo_position, innovation_std: [0.002, 0.002, 0.002]}\n";
}

struct CampaignRun {
  Scenario scenario;
  CampaignResults results;
};

CampaignRun Campaigns(const std::string& yaml, int campaigns) {
  CampaignRun r{LoadScenarioText(yaml, "pcv.yaml"), {}};
  r.results.design = BuildScenarioDesign(r.scenario);
  r.results.campaigns = campaigns;
  r.results.flights = RunFlights(r.scenario, r.results.design, {.campaigns = campaigns, .threads = 2}, {}, nullptr);
  return r;
}

const PredictorValidation* Find(const PredictorCrossValidation& cv, const std::string& scheme, const std::string& response) {
  for (const PredictorValidation& v : cv.rows) {
    if (v.scheme == scheme && v.response == response) return &v;
  }
  return nullptr;
}

void Print(const PredictorCrossValidation& cv) {
  for (const PredictorValidation& v : cv.rows) {
    std::cout << "  " << v.scheme << " " << v.response << ": held out " << v.held_out << ", in sample " << v.in_sample
              << " (ratio " << v.held_out / v.in_sample << "), truth " << v.truth << ", pairs " << v.pairs << ", unstable "
              << v.unstable << ", campaigns " << v.campaigns << "\n";
  }
}

TEST(PredictorCrossValidation, FlightsFlownAgainAreTheOnesTheModelsWereIdentifiedOn) {
  const CampaignRun r = Campaigns(ScenarioYaml("[0.2, 0.6]", 1), 2);
  sim::FlightOptions options = r.scenario.simulation.flight;
  options.record_mocap = false;
  SharedFlightPaths paths(options, r.scenario.simulation.reuse);
  const FlightResult& stored = r.results.flights[5];
  const sim::FlightRecord again =
      FlyUnit(r.scenario, r.results.design, {.campaign = stored.campaign, .run_index = stored.run - 1}, &paths);
  const FlightResult analysed = AnalyzeFlight(again, r.scenario.analysis);
  ASSERT_TRUE(stored.ident.ok);
  EXPECT_EQ(analysed.ident.A, stored.ident.A);
  EXPECT_EQ(analysed.ident.K, stored.ident.K);
}

TEST(PredictorCrossValidation, APredictorFromAnotherFlightOfTheCellPredictsSlightlyWorseThanTheFlightsOwn) {
  const int campaigns = 5;
  const CampaignRun r = Campaigns(ScenarioYaml("[0.2, 0.6]", 1), campaigns);
  const PredictorCrossValidation cv = RunPredictorCrossValidation(r.results, r.scenario, {.max_campaigns = 0, .threads = 2, .interpolation = {}});
  Print(cv);
  {
    double sum = 0.0;
    int n = 0;
    for (const FlightResult& f : r.results.flights) {
      if (f.campaign > 0 && f.ident.ok) {
        sum += f.ident.predictor_abs_mean[0];
        ++n;
      }
    }
    std::cout << "  stored in-sample E_abs_x (x(0) estimated): " << sum / n << " over " << n << " flights\n";
  }
  EXPECT_EQ(cv.held_out_flight, "previous campaign");
  EXPECT_EQ(cv.campaigns, campaigns - 1);
  EXPECT_EQ(cv.flights_flown, (campaigns - 1) * 4);
  const PredictorValidation* e = Find(cv, "flight", "E_abs");
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->pairs + e->unstable, (campaigns - 1) * 4);
  EXPECT_GT(e->pairs, 0);
  EXPECT_GT(e->held_out, e->in_sample * kHeldOutAtLeast);
  EXPECT_LT(e->held_out, e->in_sample * kHeldOutAtMost);
  for (const std::string axis : {"E_abs_x", "E_abs_y", "E_abs_z"}) {
    const PredictorValidation* a = Find(cv, "flight", axis);
    ASSERT_NE(a, nullptr);
    EXPECT_GT(a->held_out, 0.0);
    EXPECT_GT(a->in_sample, 0.0);
    EXPECT_LT(a->in_sample, e->in_sample);  // one axis' error is below the norm over three
  }
  EXPECT_EQ(Find(cv, "tav_level", "E_abs"), nullptr);  // two TAV levels: nothing to hold out
}

TEST(PredictorCrossValidation, ReplicatesOfTheCellServeAsHeldOutFlights) {
  const CampaignRun r = Campaigns(ScenarioYaml("[0.2, 0.6]", 2), 1);
  const PredictorCrossValidation cv = RunPredictorCrossValidation(r.results, r.scenario, {.max_campaigns = 4, .threads = 2, .interpolation = {}});
  Print(cv);
  EXPECT_EQ(cv.held_out_flight, "replicate");
  EXPECT_EQ(cv.campaigns, 1);
  const PredictorValidation* e = Find(cv, "flight", "E_abs");
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->pairs + e->unstable, 8);
}

TEST(PredictorCrossValidation, ThreeTavLevelsValidateTheInterpolationAtTheLevelLeftOut) {
  const CampaignRun r = Campaigns(ScenarioYaml("[0.2, 0.4, 0.6]", 1), 2);
  const PredictorCrossValidation cv = RunPredictorCrossValidation(r.results, r.scenario, {.max_campaigns = 0, .threads = 2, .interpolation = {}});
  Print(cv);
  EXPECT_EQ(cv.tav_basis, "output");
  const PredictorValidation* e = Find(cv, "tav_level", "E_abs");
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->k, 3);
  EXPECT_GT(e->pairs + e->unstable, 0);
  EXPECT_LE(e->pairs + e->unstable, 6);  // the flights of the one test campaign
  ASSERT_GT(e->pairs, 0);
  EXPECT_TRUE(std::isfinite(e->held_out));
  EXPECT_TRUE(std::isfinite(e->in_sample));
  // The true model's predictor is the floor (measured: 0.0032 m against 0.082 m in sample). It is
  // defined when no averaged pair lies at TAV 0.2, where the thesis' true A − K C is unstable.
  if (std::isfinite(e->truth)) {
    EXPECT_LT(e->truth, e->in_sample);
    EXPECT_LT(e->truth, e->held_out);
  }
}

TEST(PredictorCrossValidation, RejectsANegativeCampaignCount) {
  const CampaignRun r = Campaigns(ScenarioYaml("[0.2, 0.6]", 1), 1);
  EXPECT_THROW(RunPredictorCrossValidation(r.results, r.scenario, {.max_campaigns = -1, .threads = 0, .interpolation = {}}), std::invalid_argument);
  EXPECT_TRUE(RunPredictorCrossValidation(r.results, r.scenario, {}).rows.empty());  // one campaign, no replicates
}

}  // namespace
}  // namespace vodoe::doe
