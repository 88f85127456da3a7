// Checks each closed-form Allan variance of the thesis (eq. 2.7, 2.10, 2.13, 2.17, R²τ²/2)
// against the integral transform eq. 2.4 of its PSD (or, for the ramp, against the estimator
// applied to an exact ramp), and the cosine integral against SciPy's (fixture).
#include "estimation/allan/noise_terms.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "estimation/allan/allan_variance.h"
#include "test_paths.h"

namespace vodoe::estimation {
namespace {

// Quadrature of eq. 2.4 against the closed forms.
constexpr double kIntegralRelative = 1e-8;
// Boost-quadrature Ci against SciPy's Cephes sici (both near double precision).
constexpr double kCiRelative = 1e-11;
constexpr double kCiAbsolute = 1e-14;

TEST(AllanNoiseTermsTest, CosineIntegralMatchesScipyFixture) {
  std::ifstream in = vodoe::testing::OpenForReading(vodoe::testing::Fixture("allan/cosine_integral_scipy.csv"));
  std::string line;
  int rows = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'x') continue;
    const auto comma = line.find(',');
    const double x = std::stod(line.substr(0, comma));
    const double expected = std::stod(line.substr(comma + 1));
    EXPECT_NEAR(CosineIntegral(x), expected, kCiRelative * std::abs(expected) + kCiAbsolute) << "x=" << x;
    ++rows;
  }
  EXPECT_EQ(rows, 15);
  EXPECT_THROW(CosineIntegral(0.0), std::domain_error);
}

double IntegralOf(const NoiseTerms& t, double tau, double f_max = std::numeric_limits<double>::infinity()) {
  return AvarFromPsd([&](double f) { return ModelPsd(t, f); }, tau, f_max, t.f0);
}

TEST(AllanNoiseTermsTest, WhiteNoiseClosedFormEqualsPsdIntegral) {
  NoiseTerms t;
  t.n = 3e-3;
  for (const double tau : {0.01, 1.0, 250.0}) {
    EXPECT_NEAR(IntegralOf(t, tau) / WhiteNoiseAvar(t.n, tau) - 1.0, 0.0, kIntegralRelative) << tau;
  }
}

TEST(AllanNoiseTermsTest, RandomWalkClosedFormEqualsPsdIntegral) {
  NoiseTerms t;
  t.k = 0.02;
  for (const double tau : {0.01, 1.0, 250.0}) {
    EXPECT_NEAR(IntegralOf(t, tau) / RandomWalkAvar(t.k, tau) - 1.0, 0.0, kIntegralRelative) << tau;
  }
}

TEST(AllanNoiseTermsTest, GaussMarkovClosedFormEqualsPsdIntegral) {
  NoiseTerms t;
  t.q_b = 4e-6;
  for (const double t_b : {0.5, 20.0, 300.0}) {
    t.t_b = t_b;
    for (const double tau : {0.01, 0.3, 1.0, 10.0, 250.0, 3000.0}) {
      EXPECT_NEAR(IntegralOf(t, tau) / GaussMarkovAvar(t.t_b, t.q_b, tau) - 1.0, 0.0, kIntegralRelative)
          << "T_B=" << t_b << " tau=" << tau;
    }
  }
}

TEST(AllanNoiseTermsTest, GaussMarkovSeriesAndClosedFormAgreeAtTheSwitchAndHaveTheRightLimits) {
  const double t_b = 10.0, q_b = 1.0;
  const double below = GaussMarkovAvar(t_b, q_b, 0.5 * t_b * (1.0 - 1e-12));
  const double above = GaussMarkovAvar(t_b, q_b, 0.5 * t_b * (1.0 + 1e-12));
  EXPECT_NEAR(below / above - 1.0, 0.0, 1e-11);
  EXPECT_NEAR(GaussMarkovAvar(t_b, q_b, 1e-6) / (q_b * 1e-6 / 3.0) - 1.0, 0.0, 1e-6);  // random walk for τ ≪ T_B
  EXPECT_NEAR(GaussMarkovAvar(t_b, q_b, 1e7) / (q_b * t_b * t_b / 1e7) - 1.0, 0.0, 1e-5);  // white for τ ≫ T_B
  EXPECT_THROW(GaussMarkovAvar(-1.0, 1.0, 1.0), std::invalid_argument);
}

TEST(AllanNoiseTermsTest, BiasInstabilityClosedFormEqualsPsdIntegralWithCutoff) {
  NoiseTerms t;
  t.b = 1e-3;
  t.f0 = 2.0;
  for (const double tau : {0.05, 0.2, 1.0, 7.3, 40.0}) {
    EXPECT_NEAR(IntegralOf(t, tau, t.f0) / BiasInstabilityAvar(t.b, t.f0, tau) - 1.0, 0.0, kIntegralRelative)
        << tau;
  }
  // The flat floor 2B² ln 2 / π (IEEE 952) for f0 τ ≫ 1.
  EXPECT_NEAR(BiasInstabilityAvar(t.b, t.f0, 500.0) / (2.0 * t.b * t.b * std::log(2.0) / M_PI) - 1.0, 0.0, 1e-3);
}

TEST(AllanNoiseTermsTest, SumOfClosedFormsEqualsIntegralOfTotalPsd) {
  NoiseTerms t;  // eq. 2.19 without R
  t.n = 2e-4;
  t.k = 5e-3;
  t.t_b = 20.0;
  t.q_b = 1e-6;
  for (const double tau : {0.067, 1.0, 13.0, 400.0}) {
    EXPECT_NEAR(IntegralOf(t, tau) / ModelAvar(t, tau) - 1.0, 0.0, kIntegralRelative) << tau;
  }
}

TEST(AllanNoiseTermsTest, RateRampClosedFormEqualsEstimatorOnAnExactRamp) {
  const double r = 3e-4, rate = 15.0;
  const Eigen::VectorXd y = r * Eigen::VectorXd::LinSpaced(3000, 0.0, 2999.0 / rate);
  for (const AllanEstimator e : {AllanEstimator::kOverlapping, AllanEstimator::kNonOverlapping}) {
    const AllanResult a = ComputeAllanVarianceAt(y, rate, e, {1, 10, 100, 1000});
    for (std::size_t i = 0; i < a.m.size(); ++i) {
      EXPECT_NEAR(a.avar[i] / RateRampAvar(r, a.tau[i]) - 1.0, 0.0, 1e-9) << a.tau[i];
    }
  }
}

}  // namespace
}  // namespace vodoe::estimation
