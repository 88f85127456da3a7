// The identified noise model on the flights users fly (issue 20): on the thesis campaign (the
// main job's scenario) and on flights whose VO error is the thesis' state-space model alone,
// every identification's Σe is the covariance of its own predictor's one-step residuals
// (checked here with the thesis' predictor of kalman_predictor.h, not the fit's own code); the
// noise channel is scored against the minimum-phase truth, which a consistent method can reach;
// and in the closed loop u = VO position = p + y, indirect-po-moesp is consistent as the flights
// grow where PO-MOESP on u is not.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "doe/campaign_runner.h"
#include "doe/flight_analysis.h"
#include "doe/scenario.h"
#include "estimation/subspace/kalman_predictor.h"
#include "estimation/subspace/model_invariants.h"
#include "estimation/subspace/residual_tests.h"
#include "estimation/subspace/subspace_identification.h"

namespace vodoe::doe {
namespace {

bool Quick() { return std::getenv("VODOE_TEST_QUICK") != nullptr; }

constexpr double kInvariantTolerance = 0.05;  // the bound, per output

std::string StateSpaceThesis(int laps) {
  return "name: ss\n"
         "seed: 5\n"
         "factors:\n"
         "  - {name: height, unit: m, levels: [1, 2]}\n"
         "  - {name: tav, unit: rad/s, levels: [0.2, 0.6]}\n"
         "design: {type: full}\n"
         "flight:\n"
         "  trajectory: {laps: " + std::to_string(laps) + "}\n"
         "error_model:\n"
         "  components: [state_space]\n"
         "  state_space: {source: thesis, variable: tav, input: vo_position, innovation_std: [0.002, 0.002, 0.002]}\n";
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// Σe against the residual power of the thesis' complete predictor run from the fit's x̂(0).
void ExpectInvariant(const sim::FlightRecord& record, const AnalysisSpec& spec, const std::string& label) {
  estimation::SubspaceOptions options;
  options.method = spec.ident.method;
  options.order = spec.ident.order;
  options.block_rows = spec.ident.block_rows;
  options.feedthrough = spec.ident.feedthrough;
  const estimation::SubspaceResult r =
      estimation::IdentifySubspace(record.vo_position, record.vo_error, options);
  ASSERT_TRUE(r.noise_model_available) << label << ": " << r.noise_model_note;
  const estimation::PredictorSystem predictor = estimation::CompletePredictor(r.model, r.K);
  const Eigen::MatrixXd residuals =
      record.vo_error - estimation::PredictOneStep(predictor, record.vo_position, record.vo_error, r.predictor_x0);
  const Eigen::VectorXd power = residuals.colwise().squaredNorm().transpose() / static_cast<double>(residuals.rows());
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(r.innovation_cov(k, k) / power[k], 1.0, kInvariantTolerance) << label << " output " << k;
  }
}

TEST(IdentifiedNoiseModel, SigmaIsTheResidualCovarianceOnEveryFlightOfTheThesisCampaign) {
  const Scenario s = LoadEmbeddedScenario("thesis");
  const Design d = BuildScenarioDesign(s);
  const int runs = Quick() ? 4 : static_cast<int>(d.runs.size());
  for (int run = 0; run < runs; ++run) {
    const sim::FlightRecord record = FlyUnit(s, d, {.campaign = 0, .run_index = run});
    ExpectInvariant(record, s.analysis, "thesis run " + std::to_string(run + 1));
    const FlightResult f = AnalyzeFlight(record, s.analysis);
    ASSERT_TRUE(f.ident.ok) << f.ident.error;
    EXPECT_TRUE(f.ident.noise_consistent);
    for (int k = 0; k < kAxes; ++k) {
      EXPECT_NEAR(f.ident.innovation_cov_ratio[k], 1.0, 1e-6) << "run " << run + 1;
      EXPECT_GE(f.ident.ljung_box_p[k], 0.0);
      EXPECT_LE(f.ident.ljung_box_p[k], 1.0);
    }
  }
}

TEST(IdentifiedNoiseModel, SigmaIsTheResidualCovarianceOnStateSpaceThesisFlights) {
  const Scenario s = LoadScenarioText(StateSpaceThesis(2), "ss.yaml");
  const Design d = BuildScenarioDesign(s);
  const int campaigns = Quick() ? 1 : 3;
  for (int c = 0; c < campaigns; ++c) {
    for (int run = 0; run < static_cast<int>(d.runs.size()); ++run) {
      ExpectInvariant(FlyUnit(s, d, {.campaign = c, .run_index = run}), s.analysis,
                      "state-space campaign " + std::to_string(c) + " run " + std::to_string(run + 1));
    }
  }
}

TEST(IdentifiedNoiseModel, NoiseChannelIsScoredAgainstTheMinimumPhaseTruth) {
  // At TAV 0.2 the thesis' noise model is not minimum phase (ρ(A − K C) = 1.009): the stored
  // reachable truth has a stable predictor, and the fitted models are close to it — far closer
  // than to the generator's own K, which no predictor fitted to data can reach. Measured on these
  // flights (2 mm innovations, 2 laps, 3 campaigns × 4 cells, seed 5): see the printed medians.
  const Scenario s = LoadScenarioText(StateSpaceThesis(2), "ss.yaml");
  const Design d = BuildScenarioDesign(s);
  std::vector<double> reachable, generator, eabs_ratio;
  int true_tests = 0, true_whiteness_rejected = 0, true_input_rejected = 0, identified_whiteness_rejected = 0;
  const int campaigns = Quick() ? 1 : 3;
  for (int c = 0; c < campaigns; ++c) {
    for (int run = 0; run < static_cast<int>(d.runs.size()); ++run) {
      const sim::FlightRecord record = FlyUnit(s, d, {.campaign = c, .run_index = run});
      const FlightResult f = AnalyzeFlight(record, s.analysis);
      const StateSpaceTruth& t = f.state_space_truth;
      ASSERT_TRUE(t.alone);
      const double rho_generator = estimation::SpectralRadius(t.A - t.K * t.C);
      const double rho_reachable = estimation::SpectralRadius(t.A - t.K_min_phase * t.C);
      EXPECT_LT(rho_reachable, 1.0);
      if (std::abs(t.tav - 0.2) < 1e-9) {
        EXPECT_GT(rho_generator, 1.0);
      }
      const IdentVariant& v = f.ident_variants.front();
      ASSERT_TRUE(v.ident.ok) << v.ident.error;
      reachable.push_back(v.rel_h2_noise_error);
      generator.push_back(v.rel_h2_noise_error_generator);
      // E_abs of the identified predictor against the reachable truth's predictor on the flight.
      const estimation::InnovationForm truth = ReachableModelForInput(t, IdentInput::kVoPosition);
      const estimation::PredictorSystem p = estimation::CompletePredictor(truth.model, truth.K);
      const Eigen::MatrixXd y_hat =
          estimation::PredictOneStep(p, record.vo_position, record.vo_error, Eigen::VectorXd::Zero(truth.model.Order()));
      const estimation::ResidualTests rt = estimation::TestResiduals(record.vo_error - y_hat, record.vo_position, 20);
      for (int k = 0; k < kAxes; ++k) {
        const double true_mean = estimation::AbsoluteErrorStatistics(record.vo_error.col(k), y_hat.col(k)).mean;
        eabs_ratio.push_back(v.ident.predictor_abs_mean[k] / true_mean);
        // The true predictor's residuals are the innovations: the tests' calibration on flights.
        ++true_tests;
        true_whiteness_rejected += rt.ljung_box_p[k] < 0.05;
        true_input_rejected += rt.cross_p[k] < 0.05;
        identified_whiteness_rejected += v.ident.ljung_box_p[k] < 0.05;
      }
    }
  }
  std::cout << "noise channel rel H2 error, median: against the minimum-phase truth " << Median(reachable)
            << ", against the generator's form " << Median(generator) << "; identified / true predictor E_abs "
            << Median(eabs_ratio) << "\n"
            << "residual tests rejected at 5 % (of " << true_tests << " flight axes): true predictor whiteness "
            << true_whiteness_rejected << ", past-input " << true_input_rejected << "; identified whiteness "
            << identified_whiteness_rejected << "\n";
  EXPECT_LT(Median(reachable), Median(generator));
  // The identified predictor fits its own flight: in-sample E_abs at most a few % above the
  // true predictor's (which does not know the flight's noise), never far below it.
  EXPECT_NEAR(Median(eabs_ratio), 1.0, 0.10);
  // The residual tests are calibrated on flights: the true predictor's residuals (the innovations)
  // are rejected at about 5 % (measured 2 and 3 of 36); the identified models' are not white on
  // most axes (measured 30 of 36): 100-s flights leave the slow poles (|λ| ≈ 0.998) poorly
  // determined, and the tests see what E_abs, 5 % above the truth's, hides.
  EXPECT_LE(true_whiteness_rejected, true_tests / 4);
  EXPECT_LE(true_input_rejected, true_tests / 4);
  EXPECT_GT(identified_whiteness_rejected, 2 * true_whiteness_rejected);
}

// A long flight through random waypoints (deterministic seed) in the thesis arena.
std::string RandomWaypointScenario(int waypoints, const std::string& methods) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> x(-4.5, 4.5), y(-2.0, 2.0), z(0.8, 2.5);
  std::ostringstream w;
  w << "[[0, 0, 0], [0, 0, 1.5]";
  Eigen::Vector3d last(0.0, 0.0, 1.5);
  for (int i = 0; i < waypoints; ++i) {
    // At least 2 m from the last point: the lines have a fixed peak speed, so a short one would
    // demand more acceleration than the vehicle has.
    Eigen::Vector3d next;
    do {
      next = Eigen::Vector3d(x(rng), y(rng), z(rng));
    } while ((next - last).norm() < 2.0);
    w << ", [" << next.x() << ", " << next.y() << ", " << next.z() << "]";
    last = next;
  }
  w << ", [0, 0, 1.5], [0, 0, 0]]";
  return "name: rw\n"
         "seed: 3\n"
         "factors:\n"
         "  - {name: tav, unit: rad/s, levels: [0.4, 0.6]}\n"
         "design: {type: full}\n"
         "flight:\n"
         "  factors: {tav: tav}\n"
         "  physics_rate: 250\n"
         "  trajectory: {kind: waypoints, speed: 1.0, hover_time: 0.5, waypoints: " + w.str() + "}\n"
         "error_model:\n"
         "  components: [state_space]\n"
         "  state_space: {source: thesis, variable: tav, input: vo_position, innovation_std: [0.002, 0.002, 0.002]}\n"
         "analysis:\n"
         "  ident: {methods: " + methods + ", inputs: [vo_position]}\n";
}

TEST(ClosedLoopIdentification, IndirectPoMoespIsConsistentAsTheFlightsGrowAndPoMoespIsNot) {
  // u = VO position = p + y: the input holds the output. Flights of 10, 100 and 1000 random
  // waypoints (≈ 1.4 k, 14 k and 140 k VO samples at 15 Hz); input-channel relative H2 error of the model from
  // u, median over the flights. A consistent estimator's error falls ∝ 1/√N (×10 over ×100).
  const std::vector<int> waypoints = Quick() ? std::vector<int>{10, 100} : std::vector<int>{10, 100, 1000};
  std::vector<std::pair<double, double>> errors;  // (indirect, po-moesp)
  std::vector<int> samples;
  for (int count : waypoints) {
    const Scenario s = LoadScenarioText(RandomWaypointScenario(count, "[indirect-po-moesp, po-moesp]"), "rw.yaml");
    const Design d = BuildScenarioDesign(s);
    std::vector<double> indirect, direct;
    int vo_samples = 0;
    for (int run = 0; run < static_cast<int>(d.runs.size()); ++run) {
      const FlightResult f = SimulateAndAnalyze(s, d, {.campaign = 0, .run_index = run});
      ASSERT_EQ(f.ident_variants.size(), 2u);
      ASSERT_EQ(f.ident_variants[0].method, "indirect-po-moesp");
      ASSERT_TRUE(f.ident_variants[0].ident.ok) << f.ident_variants[0].ident.error;
      indirect.push_back(f.ident_variants[0].rel_h2_error);
      direct.push_back(f.ident_variants[1].ident.ok ? f.ident_variants[1].rel_h2_error
                                                    : std::numeric_limits<double>::infinity());
      vo_samples = f.vo_samples;
    }
    errors.emplace_back(Median(indirect), Median(direct));
    samples.push_back(vo_samples);
    std::cout << vo_samples << " VO samples: input-channel rel H2 error, indirect-po-moesp " << errors.back().first
              << ", po-moesp on u " << errors.back().second << "\n";
  }
  const double indirect_gain = errors.front().first / errors.back().first;
  const double direct_gain = errors.front().second / errors.back().second;
  EXPECT_GT(indirect_gain, Quick() ? 2.0 : 4.0);
  EXPECT_LT(direct_gain, Quick() ? 2.0 : 4.0);
  EXPECT_LT(errors.back().first, errors.back().second);
}

}  // namespace
}  // namespace vodoe::doe
