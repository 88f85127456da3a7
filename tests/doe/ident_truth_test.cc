// Tests of the identification against the true dynamics: the true model seen from the other
// input is the generator's loop rewritten (checked by simulation), flights with the state-space
// component alone carry the generator's matrices and one identification per method × input;
// on noise-free flights every identified model matches the truth to 1e-6 in every invariant
// (measured: ≤ 3e-8 for rel_h2_error, ≤ 3e-13 for rel_freq_error, ≤ 2e-15 for |eig A|);
// PO-MOESP with u = true position is consistent (rel_h2_error falls in proportion to the
// innovation noise; more laps of the periodic trajectory are not a monotone lever, see below)
// and what u = VO position does is measured and reported beside it.
#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdlib>
#include <iostream>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "doe/campaign_runner.h"
#include "doe/flight_analysis.h"
#include "doe/identification_bias.h"
#include "doe/scenario.h"

namespace vodoe::doe {
namespace {


// A 2 × 2 campaign of short flights whose VO error is the thesis' state-space model alone.
std::string StateSpaceScenario(int laps, const std::string& innovation_std, const std::string& generator_input,
                               const std::string& methods) {
  return "name: ss\n"
         "seed: 11\n"
         "factors:\n"
         "  - {name: height, unit: m, levels: [1, 2]}\n"
         "  - {name: tav, unit: rad/s, levels: [0.4, 0.6]}\n"
         "design: {type: full}\n"
         "flight:\n"
         "  physics_rate: 250\n"
         "  trajectory: {laps: " + std::to_string(laps) +
         ", hover_time: 0.5, ground_time: 0.5, line_length: 0.5, climb_speed: 1.0,\n"
         "               cruise_speed: 1.0, ramp_time: 1.5}\n"
         "error_model:\n"
         "  components: [state_space]\n"
         "  state_space: {source: thesis, variable: tav, input: " + generator_input +
         ", innovation_std: " + innovation_std + "}\n"
         "analysis:\n"
         "  ident: {methods: " + methods + ", inputs: [vo_position, true_position]}\n";
}

FlightResult Fly(const Scenario& s, const Design& d, int campaign, int run_index) {
  return SimulateAndAnalyze(s, d, {.campaign = campaign, .run_index = run_index});
}

TEST(TrueModelForInput, IsTheGeneratorsLoopSeenFromTheOtherSignal) {
  // Generator driven by u = p + y; the model from p must give the same y for the same e.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  StateSpaceTruth t;
  t.present = t.alone = true;
  t.generator_input = "vo_position";
  t.A = Eigen::MatrixXd::Identity(3, 3) * 0.6;
  t.A(0, 1) = 0.2;
  t.B = Eigen::MatrixXd::Identity(3, 3) * 0.05;
  t.B(2, 0) = 0.03;
  t.C = Eigen::MatrixXd::Identity(3, 3);
  t.C(1, 2) = 0.4;
  t.K = Eigen::MatrixXd::Identity(3, 3) * 0.3;
  t.innovation_cov = Eigen::MatrixXd::Identity(3, 3);
  for (const std::string generator : {"vo_position", "true_position"}) {
    t.generator_input = generator;
    const estimation::InnovationForm from_truth = TrueModelForInput(t, IdentInput::kTruePosition);
    const estimation::InnovationForm from_vo = TrueModelForInput(t, IdentInput::kVoPosition);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(3), xt = x, xv = x;
    for (int k = 0; k < 200; ++k) {
      Eigen::VectorXd p(3), e(3);
      for (int i = 0; i < 3; ++i) {
        p[i] = std::sin(0.1 * k + i);
        e[i] = normal(rng);
      }
      const Eigen::VectorXd y = t.C * x + e;
      const Eigen::VectorXd u_gen = generator == "vo_position" ? Eigen::VectorXd(p + y) : p;
      x = t.A * x + t.B * u_gen + t.K * e;
      const Eigen::VectorXd yt = from_truth.model.C * xt + e, yv = from_vo.model.C * xv + e;
      EXPECT_LT((yt - y).norm(), 1e-12) << generator << " step " << k;
      EXPECT_LT((yv - y).norm(), 1e-12) << generator << " step " << k;
      xt = from_truth.model.A * xt + from_truth.model.B * p + from_truth.K * e;
      xv = from_vo.model.A * xv + from_vo.model.B * (p + y) + from_vo.K * e;
    }
  }
}

TEST(IdentificationAgainstTruth, NoiseFreeFlightsMatchTheTrueDynamicsToOneInAMillion) {
  for (const std::string generator : {"vo_position", "true_position"}) {
    SCOPED_TRACE("generator input " + generator);
    const Scenario s = LoadScenarioText(StateSpaceScenario(2, "[0, 0, 0]", generator, "[po-moesp, moesp]"), "ss.yaml");
    const Design d = BuildScenarioDesign(s);
    const FlightResult f = Fly(s, d, 0, 0);
    ASSERT_EQ(f.status, "completed");
    ASSERT_TRUE(f.state_space_truth.alone);
    EXPECT_NEAR(f.state_space_truth.tav, 0.4, 1e-12);
    ASSERT_EQ(f.ident_variants.size(), 4u);
    EXPECT_EQ(f.ident_variants[0].method, "po-moesp");
    EXPECT_EQ(f.ident_variants[0].input, "vo_position");
    EXPECT_EQ(f.ident_variants[3].method, "moesp");
    EXPECT_EQ(f.ident_variants[3].input, "true_position");
    for (const IdentVariant& v : f.ident_variants) {
      SCOPED_TRACE(v.method + " " + v.input);
      ASSERT_TRUE(v.ident.ok) << v.ident.error;
      ASSERT_TRUE(v.truth_known);
      ASSERT_EQ(v.eig_abs.size(), v.eig_abs_true.size());
      for (std::size_t i = 0; i < v.eig_abs.size(); ++i) EXPECT_NEAR(v.eig_abs[i], v.eig_abs_true[i], 1e-6);
      EXPECT_LT(v.rel_h2_error, 1e-6);
      EXPECT_LT(v.rel_freq_error, 1e-6);
      // dsigma_B = σmax(B) − σmin(B) is not a state-basis invariant (σ(T B) ≠ σ(B)): the thesis'
      // characteristic depends on the basis the identification returns, so it is not compared.
      for (int k = 0; k < kAxes; ++k) EXPECT_NEAR(v.ident.sigma_G_max[k], v.sigma_G_max_true[k], 1e-6 * v.sigma_G_max_true[k]);
      EXPECT_DOUBLE_EQ(v.ident.e_max, v.e_max_true);
    }
  }
}

// The median over flights of a variant's rel_h2_error, an unstable identified model (no H2 norm,
// NaN) counting as infinitely wrong.
double MedianRelH2(const std::vector<FlightResult>& flights, std::size_t variant) {
  std::vector<double> v;
  for (const FlightResult& f : flights) {
    const double e = f.ident_variants[variant].rel_h2_error;
    v.push_back(std::isnan(e) ? std::numeric_limits<double>::infinity() : e);
  }
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// Consistency of PO-MOESP with u = true position on the thesis' state-space model: as the
// innovation (the only noise of the generator) shrinks, the identified model must approach the
// true one — the noise-free flight gives it to 1e-6 (above). Measured on this test's flights
// (4 laps of the short trajectory, ~75 s, seed 11, 3 campaigns × 4 cells): median rel_h2_error
// for u = true position 0.80, 0.087, 0.0099 at innovation std 2 mm, 0.2 mm, 20 µm (∝ the noise,
// as a consistent estimator's error is); for u = VO position 2.07, 0.24, 0.012. Flight length is a weak
// lever here: the thesis' poles sit at |λ| ≈ 0.998, so the H2 norm weighs the lowest
// frequencies, which a few laps of a periodic trajectory hardly excite (2 → 8 laps moved the
// median from 0.8–20 to about 1.1 depending on the random streams, not a monotone fall).
TEST(IdentificationAgainstTruth, PoMoespWithTrueInputApproachesTheTruthAsTheNoiseShrinks) {
  const int campaigns = 3;
  std::vector<double> true_input, vo_input;
  for (const char* innovation : {"[0.002, 0.002, 0.002]", "[0.0002, 0.0002, 0.0002]", "[0.00002, 0.00002, 0.00002]"}) {
    const Scenario s = LoadScenarioText(StateSpaceScenario(4, innovation, "vo_position", "[po-moesp]"), "ss.yaml");
    const Design d = BuildScenarioDesign(s);
    const std::vector<FlightResult> flights = RunFlights(s, d, {.campaigns = campaigns}, {}, nullptr);
    ASSERT_EQ(flights.front().ident_variants.size(), 2u);
    ASSERT_EQ(flights.front().ident_variants[1].input, "true_position");
    vo_input.push_back(MedianRelH2(flights, 0));
    true_input.push_back(MedianRelH2(flights, 1));
    std::cout << "innovation std " << innovation << ": median rel_h2_error u = true position " << true_input.back()
              << ", u = VO position " << vo_input.back() << "\n";
  }
  for (std::size_t k = 1; k < true_input.size(); ++k) {
    EXPECT_LT(true_input[k], true_input[k - 1] / 3.0) << "10x less innovation noise, step " << k;
    EXPECT_LT(vo_input[k], vo_input[k - 1] / 3.0) << "u = VO position, 10x less innovation noise, step " << k;
  }
  EXPECT_TRUE(std::isfinite(true_input.back()));
  RecordProperty("vo_input_rel_h2_2mm", std::to_string(vo_input[0]));
  RecordProperty("vo_input_rel_h2_20um", std::to_string(vo_input[2]));
}

}  // namespace
}  // namespace vodoe::doe
