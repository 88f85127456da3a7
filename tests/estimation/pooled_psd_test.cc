// The pooled PSD estimate (estimation/spectral/pooled_psd.h) against known spectra: white noise
// (S = σ²/f_s in the two-sided convention), a random walk (the prewhitening's own case:
// S = σ²/f_s / (4 sin²(πf/f_s)), steep enough that an untapered, unwhitened periodogram leaks),
// and series of several rates and lengths pooled in one table.
#include "estimation/spectral/pooled_psd.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace vodoe::estimation {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<Eigen::VectorXd> WhiteSeries(int count, int n, double sd, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, sd);
  std::vector<Eigen::VectorXd> out;
  for (int s = 0; s < count; ++s) {
    Eigen::VectorXd x(n);
    for (int i = 0; i < n; ++i) x[i] = normal(rng);
    out.push_back(x);
  }
  return out;
}

TEST(PooledPsd, WhiteNoiseIsFlatAtVarianceOverRateAboveTheLowestOrdinate) {
  const double rate = 20.0, sd = 0.01;
  const auto series = WhiteSeries(10, 1400, sd, 1);
  const PooledPsd p = EstimatePooledPsd(series, std::vector<double>(series.size(), rate));
  ASSERT_GT(p.frequencies.size(), 20u);
  // The documented limitation: the first bin (k = 1 alone) of a flat spectrum is far too high.
  EXPECT_EQ(p.ordinates[0], 10);
  EXPECT_GT(p.psd[0] / (sd * sd / rate), 5.0);
  for (std::size_t i = 1; i < p.frequencies.size(); ++i) {
    // A bin of k ordinates from 10 series is χ² with 2·k dof around its mean.
    const double tolerance = 4.0 / std::sqrt(static_cast<double>(p.ordinates[i]));
    EXPECT_NEAR(p.psd[i] / (sd * sd / rate), 1.0, std::min(0.9, tolerance)) << p.frequencies[i] << " Hz";
  }
}

TEST(PooledPsd, RandomWalkIsRecolouredExactly) {
  const double rate = 15.0, sd = 0.002;
  auto series = WhiteSeries(20, 1000, sd, 2);
  for (Eigen::VectorXd& x : series) {
    for (Eigen::Index i = 1; i < x.size(); ++i) x[i] += x[i - 1];
  }
  const PooledPsd p = EstimatePooledPsd(series, std::vector<double>(series.size(), rate));
  double worst = 0.0, worst_f = 0.0;
  for (std::size_t i = 0; i < p.frequencies.size(); ++i) {
    const double f = p.frequencies[i];
    const double truth = sd * sd / rate / (4.0 * std::pow(std::sin(kPi * f / rate), 2));
    if (i == 0) EXPECT_NEAR(p.psd[i] / truth, 0.8, 0.3);  // k = 1 alone: 0.8× on a random walk
    if (p.ordinates[i] >= 60 && std::abs(std::log(p.psd[i] / truth)) > worst) {
      worst = std::abs(std::log(p.psd[i] / truth));
      worst_f = f;
    }
  }
  EXPECT_LT(worst, 0.35) << worst_f << " Hz";  // over four decades of PSD; a bin of 60 ordinates has sd ≈ 0.13
}

TEST(PooledPsd, PoolsSeriesOfDifferentRatesOnOneFrequencyAxis) {
  auto a = WhiteSeries(5, 800, 0.01, 3), b = WhiteSeries(5, 1600, 0.01 * std::sqrt(2.0), 4);
  std::vector<Eigen::VectorXd> all = a;
  all.insert(all.end(), b.begin(), b.end());
  std::vector<double> rates(5, 10.0);
  rates.insert(rates.end(), 5, 20.0);
  // Both white with S = σ²/f_s = 1e-5 m²/Hz.
  const PooledPsd p = EstimatePooledPsd(all, rates);
  EXPECT_NEAR(p.frequencies.back(), 10.0, 0.5);  // the faster series reach 10 Hz
  for (std::size_t i = 0; i < p.frequencies.size(); ++i) {
    if (p.ordinates[i] >= 50) EXPECT_NEAR(p.psd[i] / 1e-5, 1.0, 0.4) << p.frequencies[i];
  }
}

TEST(PooledPsd, RefusesWhatItCannotEstimate) {
  EXPECT_THROW(EstimatePooledPsd({}, {}), std::invalid_argument);
  EXPECT_THROW(EstimatePooledPsd({Eigen::VectorXd::Zero(8)}, {10.0}), std::invalid_argument);
  Eigen::VectorXd x = Eigen::VectorXd::Ones(100);
  x[50] = std::nan("");
  EXPECT_THROW(EstimatePooledPsd({x}, {10.0}), std::invalid_argument);
  EXPECT_THROW(EstimatePooledPsd({Eigen::VectorXd::Ones(100)}, {0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace vodoe::estimation
