// Tests of the matrix interpolation in TAV re-run on every campaign (doe/matrix_interpolation_study.h):
// on noise-free flights of the thesis' state-space model, the interpolation in the output basis
// (C = I) gives the true |eig A| at every TAV level of a two-level design and a stable predictor,
// while the identified (SVD) basis is reported as it is; with the thesis-like innovation noise the
// stability rate of A − K C is computed, lies in [0, 1] and equals a direct count over the
// campaigns; a three-level TAV design gives the held-out-level rows.
#include <cmath>
#include <iostream>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "doe/campaign_runner.h"
#include "doe/flight_setup.h"
#include "doe/matrix_interpolation_study.h"
#include "doe/scenario.h"
#include "estimation/linear_model/matrix_interpolation.h"
#include "estimation/subspace/model_invariants.h"

namespace vodoe::doe {
namespace {

// Noise-free identification recovers the system to ~1e-8 (tests/doe/ident_truth_test.cc); the
// output basis then makes the two-level interpolation exact at the levels up to that.
constexpr double kNoiseFreeEigTolerance = 1e-6;

// A campaign of short flights whose VO error is the thesis' state-space model alone.
std::string ScenarioYaml(const std::string& tav_levels, const std::string& innovation_std) {
  return "name: interp\n"
         "seed: 5\n"
         "factors:\n"
         "  - {name: height, unit: m, levels: [1, 2]}\n"
         "  - {name: tav, unit: rad/s, levels: " + tav_levels + "}\n"
         "design: {type: full}\n"
         "flight:\n"
         "  physics_rate: 250\n"
         "  trajectory: {laps: 2, hover_time: 0.5, ground_time: 0.5, line_length: 0.5, climb_speed: 1.0,\n"
         "               cruise_speed: 1.0, ramp_time: 1.5}\n"
         "error_model:\n"
         "  components: [state_space]\n"
         "  state_space: {source: thesis, variable: tav, input: vo_position, innovation_std: " + innovation_std + "}\n";
}

struct CampaignRun {
  doe::Scenario scenario;
  CampaignResults results;
};

CampaignRun Campaigns(const std::string& yaml, int campaigns) {
  CampaignRun r{LoadScenarioText(yaml, "interp.yaml"), {}};
  r.results.design = BuildScenarioDesign(r.scenario);
  r.results.campaigns = campaigns;
  r.results.flights = RunFlights(r.scenario, r.results.design, {.campaigns = campaigns, .threads = 2}, {}, nullptr);
  return r;
}

const InterpolationLevel* Find(const MatrixInterpolationStudy& s, const std::string& basis, double tav, bool held_out) {
  for (const InterpolationLevel& l : s.levels) {
    if (l.basis == basis && std::abs(l.tav - tav) < 1e-12 && l.held_out == held_out) return &l;
  }
  return nullptr;
}

void Print(const MatrixInterpolationStudy& s) {
  for (const InterpolationLevel& l : s.levels) {
    std::cout << "  " << l.basis << " tav " << l.tav << (l.held_out ? " held out" : "") << ": stable "
              << l.predictor_stable << "/" << l.campaigns << ", mean rho(A-KC) " << l.mean_predictor_radius
              << ", true rho(A-KC) " << l.true_predictor_radius << ", |eig A|";
    for (std::size_t i = 0; i < l.eig_abs_mean.size(); ++i) {
      std::cout << " " << l.eig_abs_mean[i] << " (true " << l.eig_abs_true[i] << ", rmse " << l.eig_abs_rmse[i] << ")";
    }
    std::cout << ", median rel H2 " << l.median_rel_h2_error << "\n";
  }
}

TEST(MatrixInterpolationStudy, NoiseFreeInterpolationInTheOutputBasisRecoversTheTrueEigenvalues) {
  const CampaignRun r = Campaigns(ScenarioYaml("[0.2, 0.6]", "[0, 0, 0]"), 2);
  const MatrixInterpolationStudy s =
      RunMatrixInterpolationStudy(r.results, r.scenario, {.mean_difference_threshold = 0.0});
  Print(s);
  ASSERT_EQ(s.campaigns, 2);
  EXPECT_TRUE(s.truth_known);
  EXPECT_EQ(s.method, "po-moesp");
  EXPECT_EQ(s.input, "vo_position");
  ASSERT_EQ(s.tav_levels.size(), 2u);
  for (const double tav : s.tav_levels) {
    const InterpolationLevel* l = Find(s, "output", tav, false);
    ASSERT_NE(l, nullptr) << tav;
    EXPECT_EQ(l->campaigns, 2);
    ASSERT_EQ(l->eig_abs_mean.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_NEAR(l->eig_abs_mean[i], l->eig_abs_true[i], kNoiseFreeEigTolerance) << "tav " << tav << " eig " << i;
      EXPECT_LT(l->eig_abs_rmse[i], kNoiseFreeEigTolerance);
    }
    EXPECT_EQ(l->predictor_stable, 2) << tav;
    EXPECT_LT(l->mean_predictor_radius, 1.0);
    EXPECT_LT(l->median_rel_h2_error, 1e-5) << tav;
    // The identified basis is reported too (its entries mix the flights' bases).
    EXPECT_NE(Find(s, "identified", tav, false), nullptr);
  }
  EXPECT_EQ(Find(s, "output", 0.2, true), nullptr);  // two levels: nothing to hold out
}

TEST(MatrixInterpolationStudy, StabilityRateWithThesisNoiseEqualsADirectCount) {
  const int campaigns = 4;
  const CampaignRun r = Campaigns(ScenarioYaml("[0.2, 0.6]", "[0.002, 0.002, 0.002]"), campaigns);
  const MatrixInterpolationStudyOptions options;  // the default threshold
  const MatrixInterpolationStudy s = RunMatrixInterpolationStudy(r.results, r.scenario, options);
  Print(s);
  ASSERT_GT(s.campaigns, 0);
  // The direct check: the thesis' interpolation of each campaign's raw matrices, A − K C at each level.
  std::map<double, int> stable, built;
  for (int c = 0; c < campaigns; ++c) {
    std::vector<Eigen::MatrixXd> a, k, cm;
    std::vector<double> tav;
    bool ok = true;
    for (const FlightResult& f : r.results.flights) {
      if (f.campaign != c) continue;
      ok = ok && f.ident.ok;
      a.push_back(f.ident.A);
      k.push_back(f.ident.K);
      cm.push_back(f.ident.C);
      tav.push_back(FactorValues(r.results.design, r.results.design.runs[static_cast<std::size_t>(f.run - 1)]).at("tav"));
    }
    if (!ok) continue;
    const Eigen::VectorXd x = Eigen::Map<Eigen::VectorXd>(tav.data(), static_cast<Eigen::Index>(tav.size()));
    const estimation::MatrixInterpolationOptions o{.mean_difference_threshold = options.mean_difference_threshold};
    const estimation::MatrixModel ma = estimation::InterpolateMatrices(a, x, o), mk = estimation::InterpolateMatrices(k, x, o),
                                  mc = estimation::InterpolateMatrices(cm, x, o);
    for (const double level : {0.2, 0.6}) {
      ++built[level];
      if (estimation::SpectralRadius(ma.Evaluate(level) - mk.Evaluate(level) * mc.Evaluate(level)) < 1.0) ++stable[level];
    }
  }
  for (const double level : {0.2, 0.6}) {
    const InterpolationLevel* l = Find(s, "identified", level, false);
    ASSERT_NE(l, nullptr);
    EXPECT_EQ(l->campaigns, built[level]);
    EXPECT_EQ(l->predictor_stable, stable[level]) << level;
    EXPECT_GE(l->predictor_stable_rate, 0.0);
    EXPECT_LE(l->predictor_stable_rate, 1.0);
    EXPECT_DOUBLE_EQ(l->predictor_stable_rate, static_cast<double>(stable[level]) / built[level]);
    // The truth's predictor is that of its minimum-phase form: stable at both levels, although
    // the generator's own A − K C is unstable at TAV 0.2 (ρ = 1.009, reflected to ≈ 1/1.009).
    EXPECT_LT(l->true_predictor_radius, 1.0) << level;
    if (level == 0.2) {
      EXPECT_GT(l->true_predictor_radius, 0.98);
    }
    const InterpolationLevel* o = Find(s, "output", level, false);
    ASSERT_NE(o, nullptr);
    EXPECT_GE(o->predictor_stable_rate, 0.0);
    EXPECT_LE(o->predictor_stable_rate, 1.0);
  }
}

TEST(MatrixInterpolationStudy, ThreeTavLevelsGiveHeldOutLevelRows) {
  const CampaignRun r = Campaigns(ScenarioYaml("[0.2, 0.4, 0.6]", "[0, 0, 0]"), 1);
  const MatrixInterpolationStudy s =
      RunMatrixInterpolationStudy(r.results, r.scenario, {.mean_difference_threshold = 0.0});
  Print(s);
  ASSERT_EQ(s.campaigns, 1);
  ASSERT_EQ(s.tav_levels.size(), 3u);
  for (const double tav : s.tav_levels) {
    ASSERT_NE(Find(s, "output", tav, false), nullptr);
    const InterpolationLevel* held = Find(s, "output", tav, true);
    ASSERT_NE(held, nullptr);
    ASSERT_EQ(held->eig_abs_mean.size(), 3u);
    EXPECT_EQ(held->campaigns, 1);
  }
  // The direct check at the middle level: a line fitted (threshold 0) on 0.2 and 0.6 alone passes
  // through their level means, so at 0.4 it is their average, in the output basis.
  std::map<double, Eigen::MatrixXd> sum_a, sum_k;
  std::map<double, int> count;
  for (const FlightResult& f : r.results.flights) {
    const double tav = FactorValues(r.results.design, r.results.design.runs[static_cast<std::size_t>(f.run - 1)]).at("tav");
    const IdentResult o = ToOutputBasis(f.ident);
    sum_a[tav] = sum_a.count(tav) ? Eigen::MatrixXd(sum_a[tav] + o.A) : o.A;
    sum_k[tav] = sum_k.count(tav) ? Eigen::MatrixXd(sum_k[tav] + o.K) : o.K;
    ++count[tav];
  }
  const Eigen::MatrixXd a_mid = 0.5 * (sum_a[0.2] / count[0.2] + sum_a[0.6] / count[0.6]);
  const Eigen::MatrixXd k_mid = 0.5 * (sum_k[0.2] / count[0.2] + sum_k[0.6] / count[0.6]);
  const InterpolationLevel* mid = Find(s, "output", 0.4, true);
  const Eigen::VectorXcd eig = estimation::SortedEigenvalues(a_mid);
  for (Eigen::Index i = 0; i < 3; ++i) EXPECT_NEAR(mid->eig_abs_mean[static_cast<std::size_t>(i)], std::abs(eig[i]), 1e-9);
  EXPECT_NEAR(mid->mean_predictor_radius, estimation::SpectralRadius(a_mid - k_mid), 1e-9);
  // Held out, the middle level is predicted from the other two: its |eig A| error is not the
  // fitted one (a line through three levels of a model that is not affine in this basis).
  const InterpolationLevel* fitted_mid = Find(s, "output", 0.4, false);
  EXPECT_NE(mid->eig_abs_rmse, fitted_mid->eig_abs_rmse);
}

TEST(MatrixInterpolationStudy, OutputBasisHasCEqualToTheIdentityAndTheSamePoles) {
  IdentResult m;
  m.A = Eigen::Vector3d(0.5, 0.3, 0.7).asDiagonal();
  m.A(0, 1) = 0.2;
  m.B = Eigen::Matrix3d::Identity();
  m.C = Eigen::Matrix3d::Identity() * 2.0;
  m.C(1, 0) = 0.3;
  m.K = Eigen::Matrix3d::Identity() * 0.1;
  const IdentResult o = ToOutputBasis(m);
  EXPECT_TRUE(o.C.isApprox(Eigen::Matrix3d::Identity()));
  EXPECT_NEAR(estimation::SpectralRadius(o.A), estimation::SpectralRadius(m.A), 1e-12);
  EXPECT_NEAR(estimation::SpectralRadius(o.A - o.K * o.C), estimation::SpectralRadius(m.A - m.K * m.C), 1e-12);
  m.C(1, 1) = 0.0;
  m.C.row(1).setZero();
  EXPECT_THROW(ToOutputBasis(m), std::invalid_argument);
}

}  // namespace
}  // namespace vodoe::doe
