// Each fundamental noise of eq. 2.19 alone (and their sum): the overlapping Allan variance of
// long generated series, averaged over independent seeds, lies within the 99.95 % Student-t
// confidence interval of the closed form at every τ of an octave grid; the Welch PSD of white
// and Gauss-Markov series matches eq. 2.19 seen through the sampling of interval averages.
#include <cmath>
#include <cstdlib>
#include <vector>

#include <boost/math/distributions/students_t.hpp>
#include <gtest/gtest.h>
#include <numbers>
#include <unsupported/Eigen/FFT>

#include "sim/vo_error/fundamental_noise.h"
#include "sim/vo_error/noise_coefficients.h"

namespace vodoe::sim {
namespace {

constexpr double kRate = 15.0;            // Hz, the VO rate
constexpr double kConfidence = 0.9995;    // two-sided, per τ
constexpr double kDeterministicTolerance = 1e-9;  // relative, for the deterministic ramp

bool Quick() { return std::getenv("VODOE_TEST_QUICK") != nullptr; }

// Overlapping Allan variance of rate samples y at cluster size m (τ = m / rate), computed from
// the integrated series x_k = h Σ y (IEEE Std 952 / Riley, NIST SP 1065 eq. 13).
double OverlappingAllanVariance(const std::vector<double>& y, int m, double rate) {
  const double h = 1.0 / rate, tau = m * h;
  std::vector<double> x(y.size() + 1, 0.0);
  for (std::size_t i = 0; i < y.size(); ++i) x[i + 1] = x[i] + h * y[i];
  const std::size_t n = x.size();
  double sum = 0.0;
  for (std::size_t k = 0; k + 2 * m < n; ++k) {
    const double d = x[k + 2 * m] - 2.0 * x[k + m] + x[k];
    sum += d * d;
  }
  return sum / (2.0 * tau * tau * static_cast<double>(n - 2 * m));
}

void ExpectAllanVarianceMatchesClosedForm(const NoiseCoefficients& c, bool deterministic) {
  const int seeds = Quick() ? 8 : 16;
  const int length = Quick() ? (1 << 13) : (1 << 15);
  std::vector<int> grid;
  for (int m = 1; m <= length / 8; m *= 2) grid.push_back(m);
  std::vector<std::vector<double>> avar(grid.size());
  for (int s = 0; s < seeds; ++s) {
    FundamentalNoise gen(c, kRate, {.seed = 7, .design_point = 0, .replicate = static_cast<std::uint32_t>(s),
                                    .stream = StreamId::kVoError, .substream = 0});
    std::vector<double> y(length);
    for (double& v : y) v = gen.Next();
    for (std::size_t g = 0; g < grid.size(); ++g) avar[g].push_back(OverlappingAllanVariance(y, grid[g], kRate));
  }
  const boost::math::students_t t_dist(seeds - 1);
  const double t_crit = boost::math::quantile(t_dist, 0.5 + kConfidence / 2.0);
  for (std::size_t g = 0; g < grid.size(); ++g) {
    const double tau = grid[g] / kRate;
    const double expected = NoiseAllanVariance(c, tau);
    double mean = 0.0;
    for (double v : avar[g]) mean += v;
    mean /= seeds;
    double var = 0.0;
    for (double v : avar[g]) var += (v - mean) * (v - mean);
    const double sd = std::sqrt(var / (seeds - 1));
    SCOPED_TRACE("tau = " + std::to_string(tau) + " s");
    if (deterministic) {
      EXPECT_NEAR(mean, expected, kDeterministicTolerance * expected);
    } else {
      EXPECT_NEAR(mean, expected, t_crit * sd / std::sqrt(seeds)) << "closed form " << expected;
    }
  }
}

TEST(FundamentalNoise, WhiteNoiseAllanVarianceIsNSquaredOverTau) {
  ExpectAllanVarianceMatchesClosedForm({.N = 1e-3}, false);
}

TEST(FundamentalNoise, RateRandomWalkAllanVarianceIsKSquaredTauOverThree) {
  ExpectAllanVarianceMatchesClosedForm({.K = 2e-3}, false);
}

TEST(FundamentalNoise, GaussMarkovAllanVarianceFollowsEquation2_17) {
  ExpectAllanVarianceMatchesClosedForm({.T_B = 20.0, .Q_B = 1e-5}, false);
  ExpectAllanVarianceMatchesClosedForm({.T_B = 0.5, .Q_B = 1e-4}, false);  // T_B of a few samples
}

TEST(FundamentalNoise, RateRampAllanVarianceIsRSquaredTauSquaredOverTwo) {
  ExpectAllanVarianceMatchesClosedForm({.R = 1e-4}, true);
}

TEST(FundamentalNoise, SumOfAllTermsHasTheSumOfTheAllanVariances) {
  ExpectAllanVarianceMatchesClosedForm({.N = 5e-4, .K = 1e-3, .T_B = 30.0, .Q_B = 2e-6, .R = 0.0}, false);
}

// Welch estimate (Hann window, 50 % overlap) of the two-sided PSD of y, unit²/Hz, at bin k of
// a `segment`-sample FFT: the convention in which eq. 2.19's white level N² gives σ²(τ) = N²/τ.
std::vector<double> WelchPsd(const std::vector<double>& y, int segment, double rate) {
  std::vector<double> window(segment), psd(segment / 2, 0.0);
  double w2 = 0.0;
  for (int i = 0; i < segment; ++i) {
    window[i] = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * i / segment);
    w2 += window[i] * window[i];
  }
  Eigen::FFT<double> fft;
  std::vector<double> chunk(segment);
  std::vector<std::complex<double>> spectrum;
  int count = 0;
  for (std::size_t start = 0; start + segment <= y.size(); start += segment / 2, ++count) {
    for (int i = 0; i < segment; ++i) chunk[i] = y[start + i] * window[i];
    fft.fwd(spectrum, chunk);
    for (int k = 0; k < segment / 2; ++k) psd[k] += std::norm(spectrum[k]) / (w2 * rate);
  }
  for (double& p : psd) p /= count;
  return psd;
}

// The PSD of the interval-average samples of a process of PSD S (eq. 2.19): the boxcar
// response sinc²(πf/fs) and the aliases f + j·fs, Σ_j S(f + j fs) sinc²(π(f + j fs)/fs).
double SampledPsd(const NoiseCoefficients& c, double f) {
  constexpr int kAliases = 4000;
  double sum = 0.0;
  for (int j = -kAliases; j <= kAliases; ++j) {
    const double g = f + j * kRate, x = std::numbers::pi * g / kRate;
    sum += NoisePsd(c, std::abs(g)) * std::pow(std::sin(x) / x, 2);
  }
  return sum;
}

TEST(FundamentalNoise, WelchPsdOfWhiteAndGaussMarkovMatchesEquation2_19) {
  // Relative, on bands of 8 bins of 1 023 half-overlapping segments: the band's standard error
  // is about 1.5 %, so the tolerance is ≈ 5 standard errors.
  constexpr double kPsdTolerance = 0.08;
  constexpr int kSegment = 512;
  const int length = 1 << 18;  // cheap even under the sanitizers
  for (const NoiseCoefficients c : {NoiseCoefficients{.N = 1e-3}, NoiseCoefficients{.T_B = 2.0, .Q_B = 1e-4}}) {
    FundamentalNoise gen(c, kRate, {.seed = 21, .stream = StreamId::kVoError});
    std::vector<double> y(length);
    for (double& v : y) v = gen.Next();
    const std::vector<double> psd = WelchPsd(y, kSegment, kRate);
    // Bands of 8 bins from f = 0.23 Hz to 3.7 Hz.
    for (int k0 = 8; k0 + 8 <= kSegment / 4; k0 += 8) {
      double measured = 0.0, expected = 0.0;
      for (int k = k0; k < k0 + 8; ++k) {
        measured += psd[k];
        expected += SampledPsd(c, k * kRate / kSegment);
      }
      EXPECT_NEAR(measured / expected, 1.0, kPsdTolerance) << "f = " << k0 * kRate / kSegment << " Hz";
    }
  }
}

TEST(FundamentalNoise, ClosedFormGaussMarkovTendsToWhiteNoiseOfPsdAtZero) {
  // eq. 2.17 for τ ≫ T_B is Q_B T_B² / τ, a white noise of N² = S(0) = Q_B T_B² (eq. 2.16).
  const NoiseCoefficients c{.T_B = 2.0, .Q_B = 3e-5};
  const double tau = 1e5;
  EXPECT_NEAR(NoiseAllanVariance(c, tau), NoisePsd(c, 0.0) / tau, 1e-4 * NoisePsd(c, 0.0) / tau);
}

TEST(FundamentalNoise, NonPositiveGaussMarkovCoefficientIsRejected) {
  EXPECT_THROW(FundamentalNoise({.T_B = -5.0, .Q_B = 1e-5}, kRate, {}), std::invalid_argument);
}

TEST(FundamentalNoise, SwitchingATermOffLeavesTheOthersUnchanged) {
  const StreamKey key{.seed = 3, .stream = StreamId::kVoError, .substream = 1};
  FundamentalNoise both({.N = 1e-3, .K = 1e-3}, kRate, key), white({.N = 1e-3}, kRate, key);
  for (int i = 0; i < 100; ++i) {
    double t[4];
    both.NextTerms(t);
    EXPECT_EQ(t[0], white.Next());
  }
}

}  // namespace
}  // namespace vodoe::sim
