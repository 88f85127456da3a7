// Tests of the scoring of offline models (doe/offline_model_scoring.h, `vodoe score`): a model
// scored offline gives every number the runner gives the same model returned by a registered
// method on the same flight (the scoring is the runner's, not a copy of it); the true model for
// each input, scored, has zero basis-free errors and the true |eig A| (the closed form: a model
// compared with itself in another state basis); the bias rows of scored flights are
// doe::IdentificationBias's of the runner's; failures and bad models are what the header says.
#include <mutex>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "doe/builtin_identification_methods.h"
#include "doe/campaign_runner.h"
#include "doe/flight_analysis.h"
#include "doe/identification_bias.h"
#include "doe/identification_method_registry.h"
#include "doe/offline_model_scoring.h"
#include "doe/scenario.h"
#include "doe/small_state_space_campaign.h"

namespace vodoe::doe {
namespace {

// PO-MOESP through the interface without its own checks, as a user's method returns a model.
class PlainPoMoesp : public IdentificationMethod {
 public:
  IdentifiedModel Identify(const IdentificationSeries& s) const override {
    IdentifiedModel m = SubspaceIdentificationMethod(estimation::SubspaceMethod::kPoMoesp).Identify(s);
    m.checks.reset();
    return m;
  }
};

void RegisterPlainPoMoesp() {
  static std::once_flag once;
  std::call_once(once, [] {
    RegisterIdentificationMethod("plain-po-moesp", [](const IdentMethodSpec&, const IdentificationContext&) {
      return std::make_unique<PlainPoMoesp>();
    });
  });
}

Scenario StateSpaceScenario() {
  RegisterPlainPoMoesp();
  return LoadScenarioText(testing::SmallStateSpaceCampaignYaml(
                              "ss", 5, 2, "  ident: {methods: [plain-po-moesp], inputs: [vo_position, true_position]}\n"),
                          "ss.yaml");
}

// The flight as a flight file holds it (results/flight_file_reader.h reads the same fields).
FlightWithTruth WithTruth(const sim::FlightRecord& r, const FlightUnit& unit, const Design& d) {
  const DesignRun& run = d.runs[static_cast<std::size_t>(unit.run_index)];
  FlightWithTruth f;
  f.campaign = unit.campaign;
  f.run = run.run;
  f.design_point = run.design_point;
  f.replicate = run.replicate;
  f.name = "c" + std::to_string(f.campaign) + "-r" + std::to_string(f.run);
  f.status = sim::FlightStatusName(r.status);
  f.rate_hz = r.spec.error.rate;
  f.vo_position = r.vo_position;
  f.true_position = r.vo_truth;
  f.vo_error = r.vo_error;
  f.truth = StateSpaceTruthOf(r.spec.error);
  return f;
}

IdentificationSeries SeriesOf(const FlightWithTruth& f, const std::string& input) {
  const Eigen::MatrixXd& u = input == "true_position" ? f.true_position : f.vo_position;
  return IdentificationSeries{.flight = f.name, .input = input, .u = u, .y = f.vo_error, .reference = f.true_position,
                              .rate_hz = f.rate_hz, .order = 3, .block_rows = 10, .feedthrough = false};
}

void ExpectSameNumber(double a, double b, const std::string& what) {
  if (std::isnan(b)) {
    EXPECT_TRUE(std::isnan(a)) << what;
  } else {
    EXPECT_EQ(a, b) << what;
  }
}

TEST(OfflineModelScoring, AModelScoredOfflineGetsEveryNumberTheRunnerGivesIt) {
  const Scenario s = StateSpaceScenario();
  const Design d = BuildScenarioDesign(s);
  CampaignResults runner, offline;
  for (int run = 0; run < 4; ++run) {
    const FlightUnit unit{.campaign = 0, .run_index = run};
    runner.flights.push_back(SimulateAndAnalyze(s, d, unit));
    const FlightWithTruth f = WithTruth(FlyUnit(s, d, unit), unit, d);
    std::vector<OfflineModel> models;
    for (const std::string input : {"vo_position", "true_position"}) {
      models.push_back({.flight = f.name, .method = "plain-po-moesp", .input = input,
                        .model = PlainPoMoesp().Identify(SeriesOf(f, input)), .error = "", .where = "test"});
    }
    const std::vector<ModelVariant> variants = ModelVariantsOf(models);
    offline.flights.push_back(ScoreFlightModels(f, ModelsByFlight(models, variants).at(f.name), variants, {}));
  }
  for (std::size_t i = 0; i < runner.flights.size(); ++i) {
    const FlightResult& a = offline.flights[i];
    const FlightResult& b = runner.flights[i];
    EXPECT_EQ(a.design_point, b.design_point);
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.state_space_truth.alone, b.state_space_truth.alone);
    ASSERT_EQ(a.ident_variants.size(), b.ident_variants.size());
    for (std::size_t k = 0; k < a.ident_variants.size(); ++k) {
      const IdentVariant& x = a.ident_variants[k];
      const IdentVariant& y = b.ident_variants[k];
      const std::string what = FlightName(b) + " " + y.method + "." + y.input;
      ASSERT_EQ(x.ident.ok, y.ident.ok) << what << ": " << x.ident.error << " / " << y.ident.error;
      EXPECT_EQ(x.truth_known, y.truth_known) << what;
      EXPECT_EQ(x.eig_abs, y.eig_abs) << what;
      EXPECT_EQ(x.eig_abs_true, y.eig_abs_true) << what;
      ExpectSameNumber(x.rel_h2_error, y.rel_h2_error, what + " rel_h2_error");
      ExpectSameNumber(x.rel_h2_noise_error, y.rel_h2_noise_error, what + " rel_h2_noise_error");
      ExpectSameNumber(x.rel_freq_error, y.rel_freq_error, what + " rel_freq_error");
      ExpectSameNumber(x.ident.dsigma_B, y.ident.dsigma_B, what + " dsigma_B");
      for (std::size_t j = 0; j < 3; ++j) {
        ExpectSameNumber(x.ident.sigma_G_max[j], y.ident.sigma_G_max[j], what + " sigma_G_max");
        ExpectSameNumber(x.ident.predictor_abs_mean[j], y.ident.predictor_abs_mean[j], what + " E_abs");
        ExpectSameNumber(x.ident.innovation_cov_ratio[j], y.ident.innovation_cov_ratio[j], what + " Σe ratio");
      }
      EXPECT_EQ(x.ident.noise_consistent, y.ident.noise_consistent) << what;
    }
  }
  // The runner's bias rows, then: the same numbers, printed or not.
  const std::vector<BiasRow> a = IdentificationBias(offline), b = IdentificationBias(runner);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_FALSE(a.empty());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].quantity, b[i].quantity);
    EXPECT_EQ(a[i].n, b[i].n) << a[i].quantity;
    EXPECT_EQ(a[i].dropped_failed, b[i].dropped_failed) << a[i].quantity;
    EXPECT_EQ(a[i].dropped_unstable, b[i].dropped_unstable) << a[i].quantity;
    ExpectSameNumber(a[i].bias, b[i].bias, a[i].quantity + " bias");
    ExpectSameNumber(a[i].rmse, b[i].rmse, a[i].quantity + " rmse");
  }
}

TEST(OfflineModelScoring, TheTrueModelInAnotherStateBasisScoresZeroErrorAndTheTrueEigenvalues) {
  const Scenario s = StateSpaceScenario();
  const Design d = BuildScenarioDesign(s);
  const FlightUnit unit{.campaign = 1, .run_index = 2};
  const FlightWithTruth f = WithTruth(FlyUnit(s, d, unit), unit, d);
  ASSERT_TRUE(f.truth.alone);
  // The relative H2 error of two equal systems is the square root of a difference of Gramian
  // terms that cancel: rounding ε enters as √ε ≈ 1.5e-8, times the conditioning of the poles
  // near the unit circle (|eig| ≈ 0.998).
  constexpr double kTolerance = 1e-6;
  // A state transformation T: (T A T⁻¹, T B, C T⁻¹, T K) is the same system.
  Eigen::Matrix3d t;
  t << 2.0, 0.3, -0.1, 0.0, 1.5, 0.2, 0.4, 0.0, 0.8;
  std::vector<OfflineModel> models;
  for (const IdentInput input : {IdentInput::kVoPosition, IdentInput::kTruePosition}) {
    const estimation::InnovationForm truth = ReachableModelForInput(f.truth, input);
    IdentifiedModel m;
    m.A = t * truth.model.A * t.inverse();
    m.B = t * truth.model.B;
    m.C = truth.model.C * t.inverse();
    m.K = t * truth.K;
    m.innovation_cov = truth.innovation_cov;
    models.push_back({.flight = f.name, .method = "truth", .input = IdentInputName(input), .model = m, .error = "",
                      .where = "test"});
  }
  const std::vector<ModelVariant> variants = ModelVariantsOf(models);
  const FlightResult r = ScoreFlightModels(f, ModelsByFlight(models, variants).at(f.name), variants, {});
  ASSERT_EQ(r.ident_variants.size(), 2u);
  for (const IdentVariant& v : r.ident_variants) {
    ASSERT_TRUE(v.ident.ok) << v.input << ": " << v.ident.error;
    ASSERT_TRUE(v.truth_known) << v.input;
    EXPECT_NEAR(v.rel_h2_error, 0.0, kTolerance) << v.input;
    EXPECT_NEAR(v.rel_h2_noise_error, 0.0, kTolerance) << v.input;
    EXPECT_NEAR(v.rel_freq_error, 0.0, kTolerance) << v.input;
    ASSERT_EQ(v.eig_abs.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(v.eig_abs[i], v.eig_abs_true[i], kTolerance) << v.input;
    for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(v.ident.sigma_G_max[i], v.sigma_G_max_true[i], kTolerance) << v.input;
  }
}

TEST(OfflineModelScoring, MissingModelsAndReportedErrorsFailTheirVariantAndBadModelsAreNamedErrors) {
  const Scenario s = StateSpaceScenario();
  const Design d = BuildScenarioDesign(s);
  const FlightUnit unit{.campaign = 0, .run_index = 0};
  const FlightWithTruth f = WithTruth(FlyUnit(s, d, unit), unit, d);
  const estimation::InnovationForm truth = ReachableModelForInput(f.truth, IdentInput::kVoPosition);
  IdentifiedModel good;
  good.A = truth.model.A;
  good.B = truth.model.B;
  good.C = truth.model.C;
  good.K = truth.K;
  good.innovation_cov = truth.innovation_cov;
  std::vector<OfflineModel> models = {
      {.flight = f.name, .method = "mine", .input = "vo_position", .model = good, .error = "", .where = "'m.json', models[0]"},
      {.flight = f.name, .method = "other", .input = "vo_position", .model = std::nullopt, .error = "no stable gain",
       .where = "'m.json', models[1]"},
      {.flight = "c5-r1", .method = "mine", .input = "true_position", .model = good, .error = "", .where = "'m.json', models[2]"}};
  std::vector<ModelVariant> variants = ModelVariantsOf(models);
  ASSERT_EQ(variants.size(), 3u);
  const FlightResult r = ScoreFlightModels(f, ModelsByFlight(models, variants).at(f.name), variants, {});
  ASSERT_EQ(r.ident_variants.size(), 3u);
  EXPECT_TRUE(r.ident_variants[0].ident.ok);
  EXPECT_EQ(r.ident_variants[1].ident.error, "the method reports: no stable gain");
  EXPECT_EQ(r.ident_variants[2].ident.error, "MODELS.json has no model of this flight by mine from true_position");
  EXPECT_EQ(r.notes, "c0-r1: the identification other.vo_position failed: the method reports: no stable gain\n"
                     "c0-r1: the identification mine.true_position failed: MODELS.json has no model of this flight by "
                     "mine from true_position");
  // A model of the wrong size, a NaN, a D without feedthrough, an order not asked for: named errors.
  const auto expect_error = [&](IdentifiedModel m, const ModelScoringOptions& o, const std::string& reason) {
    const std::vector<OfflineModel> one = {
        {.flight = f.name, .method = "mine", .input = "vo_position", .model = m, .error = "", .where = "'m.json', models[7]"}};
    const std::vector<ModelVariant> v = ModelVariantsOf(one);
    try {
      ScoreFlightModels(f, ModelsByFlight(one, v).at(f.name), v, o);
      ADD_FAILURE() << "no error for " << reason;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), "In 'm.json', models[7], flight c0-r1: " + reason);
    }
  };
  IdentifiedModel wrong = good;
  wrong.B = good.B.leftCols(2).eval();
  expect_error(wrong, {}, "the identified B is 3 x 2; it must be 3 x 3 (states x inputs)");
  IdentifiedModel nan = good;
  nan.K(2, 0) = std::nan("");
  expect_error(nan, {}, "the identified K holds nan at row 2, column 0 (0-based); every value must be finite");
  expect_error(good, {.order = 2, .feedthrough = false},
               "the identified model has order 3 (A is 3 x 3); the analysis asks for order 2");
  IdentifiedModel with_d = good;
  with_d.D = Eigen::MatrixXd::Identity(3, 3);
  expect_error(with_d, {}, "the identified D is not zero, but the analysis has no feedthrough (analysis.ident.feedthrough: false, D = 0)");
  // Two models of one flight, method and input.
  models.push_back(models[0]);
  models.back().where = "'m.json', models[3]";
  EXPECT_THROW(
      {
        try {
          ModelsByFlight(models, variants);
        } catch (const std::invalid_argument& e) {
          EXPECT_EQ(std::string(e.what()),
                    "In 'm.json', models[3], flight c0-r1 has a second model by mine from vo_position (the first is "
                    "'m.json', models[0]); give one model per flight, method and input.");
          throw;
        }
      },
      std::invalid_argument);
  // An input that is not one.
  EXPECT_THROW(ModelVariantsOf({{.flight = "c0-r1", .method = "m", .input = "vo", .model = good, .error = "", .where = "x"}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace vodoe::doe
