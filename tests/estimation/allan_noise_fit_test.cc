// Checks the noise-term fit: exact recovery from noiseless closed-form curves, recovery within
// its standard errors on long simulated series (and no bias beyond them over seeds), the
// estimate within its confidence interval of the exact expectation at every τ, the IEEE 952
// slope read-outs, and the rejection of unusable input.
#include "estimation/allan/noise_fit.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "estimation/allan_simulated_noise.h"

namespace vodoe::estimation {
namespace {

// Noiseless curves: the profile + NNLS must land on the generating terms.
constexpr double kExactRelative = 1e-5;
// The standard errors include the correlation of the τ estimates (noise_fit.h). With the
// independent-τ errors of before, the RMS of z = (est − true)/se over 12 seeds of the series
// below was about 1.1 for N, T_B and Q_B and about 1.9 for K; allan_fit_honesty_test.cc checks
// the coverage of the corrected intervals. Here: every |z| below kSeMultiple, the RMS z below
// kRmsZ, and the mean z (bias) within 3/√seeds + kMeanZSlack.
constexpr double kSeMultiple = 4.0;
constexpr double kRmsZ = 1.6;
constexpr double kMeanZSlack = 0.5;

// Terms in the range of the thesis' fits at the VO rate; each dominates somewhere on the grid.
testing::SimulatedTerms ThesisLikeTerms() {
  testing::SimulatedTerms t;
  t.n = 0.01;
  t.k = 1e-4;
  t.t_b = 20.0;
  t.q_b = 1e-6;
  return t;
}
constexpr double kRate = 15.0;

std::vector<double> OctaveTaus(double rate, int levels) {
  std::vector<double> tau;
  for (int l = 0; l < levels; ++l) tau.push_back(std::ldexp(1.0, l) / rate);
  return tau;
}

TEST(AllanNoiseFitTest, RecoversTermsExactlyFromNoiselessClosedForms) {
  NoiseTerms truth{.n = 0.01, .k = 1e-4, .t_b = 20.0, .q_b = 1e-6, .r = 2e-6};
  const std::vector<double> tau = OctaveTaus(kRate, 18);
  std::vector<double> avar, edf(tau.size(), 100.0);
  for (const double t : tau) avar.push_back(ModelAvar(truth, t));
  NoiseFitOptions o;
  o.model = NoiseModelKind::kNKGMR;
  const NoiseFit fit = FitNoiseModel(tau, avar, edf, o);
  EXPECT_NEAR(fit.terms.n / truth.n, 1.0, kExactRelative);
  EXPECT_NEAR(fit.terms.k / truth.k, 1.0, kExactRelative);
  EXPECT_NEAR(fit.terms.t_b / truth.t_b, 1.0, kExactRelative);
  EXPECT_NEAR(fit.terms.q_b / truth.q_b, 1.0, kExactRelative);
  EXPECT_NEAR(fit.terms.r / truth.r, 1.0, kExactRelative);
  EXPECT_LT(fit.chi2, 1e-12);
  EXPECT_TRUE(fit.at_bound.empty());
}

TEST(AllanNoiseFitTest, AbsentTermIsHeldAtZeroNotNegative) {
  // White noise only, bending below N²/τ at long τ: unconstrained LS would make K² negative.
  const std::vector<double> tau = OctaveTaus(kRate, 16);
  std::vector<double> avar, edf(tau.size(), 100.0);
  for (const double t : tau) avar.push_back(WhiteNoiseAvar(0.01, t) * (t > 100.0 ? 0.8 : 1.0));
  const NoiseFit fit = FitNoiseModel(tau, avar, edf, {.model = NoiseModelKind::kNK});
  EXPECT_EQ(fit.terms.k, 0.0);
  EXPECT_TRUE(std::isnan(fit.se.k));
  EXPECT_NE(std::find(fit.at_bound.begin(), fit.at_bound.end(), "K"), fit.at_bound.end());
  EXPECT_GT(fit.terms.n, 0.0);
  EXPECT_TRUE(std::isfinite(fit.se.n));
}

// One long series per seed: oadev on the octave grid, EDF from the lag-1 identification, the
// thesis' model without R.
TEST(AllanNoiseFitTest, RecoversSimulatedTermsWithinStandardErrorsWithoutBias) {
  const int seeds = testing::QuickMode() ? 4 : 12;
  const Eigen::Index length = 1 << 19;  // shorter series put K on too few long τ (see kSeMultiple)
  const testing::SimulatedTerms truth = ThesisLikeTerms();
  const double true_values[4] = {truth.n, truth.k, truth.t_b, truth.q_b};
  const char* names[4] = {"N", "K", "T_B", "Q_B"};
  double z_sum[4] = {0, 0, 0, 0};
  double z_squares[4] = {0, 0, 0, 0};
  for (int seed = 0; seed < seeds; ++seed) {
    const Eigen::VectorXd y = testing::SimulateRateSeries(truth, kRate, length, 7000 + seed);
    const AllanResult r = ComputeAllanVariance(y, kRate);
    const AllanIntervals ci = ComputeConfidenceIntervals(y, r);
    const NoiseFit fit = FitNoiseModel(r, ci);
    const double est[4] = {fit.terms.n, fit.terms.k, fit.terms.t_b, fit.terms.q_b};
    const double se[4] = {fit.se.n, fit.se.k, fit.se.t_b, fit.se.q_b};
    for (int j = 0; j < 4; ++j) {
      ASSERT_TRUE(std::isfinite(se[j]) && se[j] > 0.0) << names[j] << " seed " << seed;
      const double z = (est[j] - true_values[j]) / se[j];
      EXPECT_LT(std::abs(z), kSeMultiple) << names[j] << " seed " << seed << " est " << est[j] << " se " << se[j];
      z_sum[j] += z;
      z_squares[j] += z * z;
    }
  }
  for (int j = 0; j < 4; ++j) {
    std::printf("%s: mean z %.2f, RMS z %.2f over %d seeds\n", names[j], z_sum[j] / seeds, std::sqrt(z_squares[j] / seeds), seeds);
    EXPECT_LT(std::abs(z_sum[j] / seeds), 3.0 / std::sqrt(seeds) + kMeanZSlack) << names[j];
    EXPECT_LT(std::sqrt(z_squares[j] / seeds), kRmsZ) << names[j];
  }
}

// The measured Allan variance lies within its (68 %) interval of the exact expectation at most τ
// and within the 99.7 % interval at every τ.
TEST(AllanNoiseFitTest, EstimateLiesWithinItsIntervalOfTheClosedFormAtEveryTau) {
  const testing::SimulatedTerms truth = ThesisLikeTerms();
  const Eigen::VectorXd y = testing::SimulateRateSeries(truth, kRate, 1 << 18, 99);
  const AllanResult r = ComputeAllanVariance(y, kRate);
  AllanConfidenceOptions o;
  o.confidence = 0.997;
  const AllanIntervals ci = ComputeConfidenceIntervals(y, r, o);
  for (std::size_t i = 0; i < r.m.size(); ++i) {
    const double expected = testing::ExpectedAvar(truth, kRate, r.estimator, r.m[i]);
    // The continuous closed forms agree with the discrete expectation once m is not tiny.
    if (r.m[i] >= 16) {
      const NoiseTerms t{.n = truth.n, .k = truth.k, .t_b = truth.t_b, .q_b = truth.q_b};
      EXPECT_NEAR(ModelAvar(t, r.tau[i]) / expected, 1.0, 0.01) << r.tau[i];
    }
    // σ²_true within [σ̂² edf/χ²_hi, σ̂² edf/χ²_lo]  ⇔  σ̂² within the mirrored band around σ²_true.
    EXPECT_LE(ci.avar_low[i], expected) << "tau " << r.tau[i];
    EXPECT_GE(ci.avar_high[i], expected) << "tau " << r.tau[i];
  }
}

TEST(AllanNoiseFitTest, SlopeReadoutsFindNAndKOnTheirAsymptotes) {
  NoiseTerms truth{.n = 0.02, .k = 3e-3};
  AllanResult r;
  for (int l = 0; l < 24; ++l) {
    const double tau = std::ldexp(1.0, l) / 100.0;
    r.tau.push_back(tau);
    r.avar.push_back(ModelAvar(truth, tau));
    r.adev.push_back(std::sqrt(r.avar.back()));
  }
  const SlopeReadouts s = ReadSlopes(r);
  ASSERT_TRUE(s.n.found);
  ASSERT_TRUE(s.k.found);
  EXPECT_NEAR(s.n.value / truth.n, 1.0, 0.01);
  EXPECT_NEAR(s.k.value / truth.k, 1.0, 0.01);
  ASSERT_TRUE(s.b.found);  // the minimum between the two slopes
  // Bias instability floor: a flat B term read back from its minimum.
  NoiseTerms flat{.b = 1e-3, .f0 = 50.0};
  AllanResult rb;
  for (int l = 0; l < 12; ++l) {
    const double tau = std::ldexp(1.0, l);
    rb.tau.push_back(tau);
    rb.avar.push_back(ModelAvar(flat, tau) + WhiteNoiseAvar(3e-4, tau) + RandomWalkAvar(3e-5, tau));
    rb.adev.push_back(std::sqrt(rb.avar.back()));
  }
  const SlopeReadouts sb = ReadSlopes(rb);
  ASSERT_TRUE(sb.b.found);
  EXPECT_NEAR(sb.b.value / flat.b, 1.0, 0.03);  // N and K add ~1 % at the minimum
}

TEST(AllanNoiseFitTest, RejectsTooFewTausAndBadValues) {
  EXPECT_THROW(FitNoiseModel({1.0, 2.0, 4.0}, {1.0, 0.5, 0.3}, {10, 10, 10}), std::invalid_argument);  // 4 params
  EXPECT_THROW(FitNoiseModel({1.0, 2.0}, {1.0, std::nan("")}, {10, 10}, {.model = NoiseModelKind::kNK}),
               std::invalid_argument);
  EXPECT_THROW(FitNoiseModel({1.0}, {1.0, 2.0}, {10}), std::invalid_argument);
  EXPECT_THROW(ParseNoiseModel("nkr"), std::invalid_argument);
}

}  // namespace
}  // namespace vodoe::estimation
