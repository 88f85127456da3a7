// The per-flight analysis against known truth: white noise of known N gives N back within its
// standard errors; on a simulated thesis flight the fitted N and K of every axis lie within
// kSeTolerance standard errors of the generator's coefficients, the identified model is of order
// 3 with finite positive characteristics, and its Kalman predictor beats predicting zero; flights
// too short to analyse, identifications that fail and error models with more than the noise
// component are recorded, never thrown.
#include <cmath>
#include <cstdlib>

#include <gtest/gtest.h>

#include "doe/campaign_runner.h"
#include "doe/flight_analysis.h"
#include "doe/flight_setup.h"
#include "sim/vo_error/fundamental_noise.h"

namespace vodoe::doe {
namespace {

// A fitted term lies within this many of its standard errors of the truth. The fit's standard
// errors treat the overlapping estimates as independent, which overstates the information at
// long τ; 3 SE is the usual two-sided 0.3 % level for a correct error bar.
constexpr double kSeTolerance = 3.0;

bool Quick() { return std::getenv("VODOE_TEST_QUICK") != nullptr; }

TEST(FlightAnalysis, WhiteNoiseGivesItsCoefficientBackWithinItsStandardError) {
  const double n_true = 4e-4, rate = 15.0;
  const int samples = Quick() ? 6000 : 30000;
  sim::FundamentalNoise noise({.N = n_true}, rate, {.seed = 11, .design_point = 0, .replicate = 0});
  Eigen::VectorXd e(samples);
  for (int i = 0; i < samples; ++i) e[i] = noise.Next();
  const AxisNoiseResult r = AnalyzeAxisNoise(e, rate, AnalysisSpec{});
  ASSERT_TRUE(std::isfinite(r.se.n));
  EXPECT_LT(r.se.n, 0.05 * n_true);  // the fit has the information to test against
  EXPECT_NEAR(r.fit.n, n_true, kSeTolerance * r.se.n);
  // The octave grid of the overlapping estimator: τ = 1/15, 2/15, … up to half the series.
  ASSERT_FALSE(r.tau.empty());
  EXPECT_DOUBLE_EQ(r.tau[0], 1.0 / rate);
  EXPECT_EQ(r.tau.size(), r.adev.size());
  for (std::size_t i = 0; i < r.tau.size(); ++i) {
    EXPECT_LE(r.ci_low[i], r.adev[i]);
    EXPECT_GE(r.ci_high[i], r.adev[i]);
  }
}

class ThesisFlight : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scenario_ = new Scenario(LoadEmbeddedScenario("thesis"));
    design_ = new Design(BuildScenarioDesign(*scenario_));
    // Run 9 (height 1 m, TAV 0.2 rad/s, yf no, light 250 lx): the white noise of x and y is
    // large enough for the fit to resolve N on those axes.
    const sim::FlightSpec spec = MakeFlightSpec(*scenario_, *design_, design_->runs[8]);
    record_ = new sim::FlightRecord(sim::SimulateFlight(spec, scenario_->simulation.flight));
    result_ = new FlightResult(AnalyzeFlight(*record_, scenario_->analysis));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete record_;
    delete design_;
    delete scenario_;
  }
  static Scenario* scenario_;
  static Design* design_;
  static sim::FlightRecord* record_;
  static FlightResult* result_;
};
Scenario* ThesisFlight::scenario_ = nullptr;
Design* ThesisFlight::design_ = nullptr;
sim::FlightRecord* ThesisFlight::record_ = nullptr;
FlightResult* ThesisFlight::result_ = nullptr;

TEST_F(ThesisFlight, FittedNoiseTermsLieWithinTheirStandardErrorsOfTheTruth) {
  const FlightResult& f = *result_;
  EXPECT_EQ(f.status, "completed");
  EXPECT_EQ(f.vo_samples, record_->vo_error.rows());
  for (int a = 0; a < kAxes; ++a) {
    const AxisNoiseResult& n = f.noise[a];
    SCOPED_TRACE(kAxisNames[a]);
    EXPECT_TRUE(n.truth_known);
    EXPECT_EQ(n.truth.n, record_->spec.error.noise[a].N);
    EXPECT_EQ(n.truth.k, record_->spec.error.noise[a].K);
    EXPECT_EQ(n.truth.t_b, record_->spec.error.noise[a].T_B);
    if (a == 2 && !std::isfinite(n.se.n)) {
      // On z the rate random walk dominates the shortest τ (N ≈ 3e-5 against K ≈ 8e-3): the fit
      // puts N at its bound 0 on most flights (README, "What the simulated thesis campaign
      // shows"), and then it has no standard error.
      EXPECT_EQ(n.fit.n, 0.0);
    } else {
      ASSERT_TRUE(std::isfinite(n.se.n)) << "N at its bound";
      EXPECT_NEAR(n.fit.n, n.truth.n, kSeTolerance * n.se.n);
    }
    if (std::isfinite(n.se.k)) {
      EXPECT_NEAR(n.fit.k, n.truth.k, kSeTolerance * n.se.k);
    }
    EXPECT_EQ(n.fit.r, 0.0);  // nkgm has no rate ramp
    ASSERT_GE(n.tau.size(), 8u);
    EXPECT_EQ(n.ci_low.size(), n.tau.size());
  }
  // Where the white noise dominates, the fit resolves it to better than 10 %.
  EXPECT_LT(f.noise[0].se.n, 0.1 * f.noise[0].truth.n);
  EXPECT_LT(f.noise[1].se.n, 0.1 * f.noise[1].truth.n);
}

TEST_F(ThesisFlight, IdentifiedModelIsThirdOrderWithFinitePositiveCharacteristics) {
  const IdentResult& m = result_->ident;
  ASSERT_TRUE(m.ok) << m.error;
  EXPECT_EQ(m.order, 3);
  EXPECT_EQ(m.A.rows(), 3);
  EXPECT_EQ(m.B.cols(), 3);
  EXPECT_EQ(m.K.rows(), 3);
  EXPECT_EQ(m.eig_A.size(), 3u);
  EXPECT_GT(m.dsigma_B, 0.0);
  EXPECT_TRUE(std::isfinite(m.dsigma_B));
  for (int k = 0; k < kAxes; ++k) {
    EXPECT_GT(m.sigma_G_max[k], 0.0);
    EXPECT_TRUE(std::isfinite(m.sigma_G_max[k]));
  }
  EXPECT_GE(m.sigma_G_max[0], m.sigma_G_max[1]);
  EXPECT_GE(m.sigma_G_max[1], m.sigma_G_max[2]);
  EXPECT_DOUBLE_EQ(m.e_max, record_->vo_error.rowwise().norm().maxCoeff());
  // The one-step predictor tracks the error: its mean |y − ŷ| is below the mean |y| that
  // predicting zero would leave, on every axis.
  for (int k = 0; k < kAxes; ++k) {
    EXPECT_GT(m.predictor_abs_mean[k], 0.0);
    EXPECT_GT(m.predictor_abs_std[k], 0.0);
    EXPECT_LT(m.predictor_abs_mean[k], record_->vo_error.col(k).cwiseAbs().mean()) << kAxisNames[k];
  }
}

TEST_F(ThesisFlight, TruthIsUnknownWhenAnotherErrorComponentIsOn) {
  sim::FlightRecord r = *record_;
  r.spec.error.use_state_space = true;
  const FlightResult f = AnalyzeFlight(r, scenario_->analysis);
  for (int a = 0; a < kAxes; ++a) EXPECT_FALSE(f.noise[a].truth_known);
  EXPECT_EQ(f.noise[0].truth.n, record_->spec.error.noise[0].N);
}

TEST_F(ThesisFlight, TooShortAFlightIsRecordedNotThrown) {
  sim::FlightRecord r = *record_;
  r.status = sim::FlightStatus::kWallCollision;
  r.vo_error.conservativeResize(6, Eigen::NoChange);
  r.vo_position.conservativeResize(6, Eigen::NoChange);
  const FlightResult f = AnalyzeFlight(r, scenario_->analysis);
  EXPECT_EQ(f.status.rfind("wall collision: not analysed: the Allan analysis of axis x on 6 VO samples failed", 0), 0u)
      << f.status;
  for (int a = 0; a < kAxes; ++a) {
    EXPECT_TRUE(f.noise[a].tau.empty());
    EXPECT_EQ(f.noise[a].fit.n, 0.0);
  }
  EXPECT_FALSE(f.ident.ok);
  EXPECT_FALSE(f.ident.error.empty());
  EXPECT_TRUE(std::isnan(ResponseValue(f, scenario_->analysis.noise_model, 0)));
  EXPECT_TRUE(std::isnan(ResponseValue(f, scenario_->analysis.noise_model, ResponseNames(scenario_->analysis.noise_model).size() - 1)));
}

TEST_F(ThesisFlight, CollisionFlightWithEnoughSamplesIsAnalysed) {
  sim::FlightRecord r = *record_;
  r.status = sim::FlightStatus::kFloorCollision;
  const FlightResult f = AnalyzeFlight(r, scenario_->analysis);
  EXPECT_EQ(f.status, "floor collision");
  EXPECT_EQ(f.noise[0].fit.n, result_->noise[0].fit.n);
  EXPECT_TRUE(f.ident.ok);
}

TEST_F(ThesisFlight, InputThatIsNotPersistentlyExcitingFailsTheIdentificationWithItsReason) {
  const Eigen::MatrixXd u = Eigen::MatrixXd::Ones(record_->vo_error.rows(), 3);
  const IdentResult m = IdentifyFlightModel(u, record_->vo_error, scenario_->analysis);
  EXPECT_FALSE(m.ok);
  EXPECT_NE(m.error.find("persistently exciting"), std::string::npos) << m.error;
}

TEST(ResponseNames, FollowTheNoiseModelThenTheCharacteristics) {
  const std::vector<std::string> nk = ResponseNames(estimation::NoiseModelKind::kNK);
  EXPECT_EQ(nk, (std::vector<std::string>{"N_x", "N_y", "N_z", "K_x", "K_y", "K_z", "dsigma_B", "sigma_G1_max",
                                          "sigma_G2_max", "sigma_G3_max", "e_max"}));
  const std::vector<std::string> r = ResponseNames(estimation::NoiseModelKind::kNKGMR);
  ASSERT_EQ(r.size(), 20u);
  EXPECT_EQ(r[9], "Q_B_x");
  EXPECT_EQ(r[14], "R_z");
  FlightResult f;
  f.noise[2].tau = {1.0};
  f.noise[2].fit.q_b = 7.0;
  f.noise[1].tau = {1.0};
  f.noise[1].fit.r = 5.0;
  f.ident.ok = true;
  f.ident.sigma_G_max = {3.0, 2.0, 1.0};
  f.ident.e_max = 9.0;
  EXPECT_EQ(ResponseValue(f, estimation::NoiseModelKind::kNKGMR, 11), 7.0);
  EXPECT_EQ(ResponseValue(f, estimation::NoiseModelKind::kNKGMR, 13), 5.0);
  EXPECT_EQ(ResponseValue(f, estimation::NoiseModelKind::kNKGMR, 17), 2.0);  // sigma_G2_max
  EXPECT_EQ(ResponseValue(f, estimation::NoiseModelKind::kNKGMR, 19), 9.0);
  EXPECT_TRUE(std::isnan(ResponseValue(f, estimation::NoiseModelKind::kNKGMR, 0)));  // axis x not analysed
  EXPECT_THROW(ResponseValue(f, estimation::NoiseModelKind::kNK, 11), std::out_of_range);
}

}  // namespace
}  // namespace vodoe::doe
