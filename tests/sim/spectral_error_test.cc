// The spectral VO error generator (sim/vo_error/spectral_error.h): its samples have the Allan
// variance of the closed form, white noise reproduces eq. 2.7, the flight-to-flight factor has the
// spread asked for and keeps the mean PSD, its Student-t scale widens the sampling spread too,
// and bad tables are refused naming the entry.
#include "sim/vo_error/spectral_error.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

#include <gtest/gtest.h>

#include "sim/vo_error/noise_coefficients.h"

namespace vodoe::sim {
namespace {

double Avar(const Eigen::VectorXd& x, int m) {
  const Eigen::Index n = x.size();
  Eigen::VectorXd c(n + 1);
  c[0] = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) c[i + 1] = c[i] + x[i];
  double sum = 0.0;
  Eigen::Index terms = 0;
  for (Eigen::Index k = 0; k + 2 * m <= n; ++k) {
    const double a1 = (c[k + m] - c[k]) / m, a2 = (c[k + 2 * m] - c[k + m]) / m;
    sum += (a2 - a1) * (a2 - a1);
    ++terms;
  }
  return 0.5 * sum / static_cast<double>(terms);
}

// A red model like a smoothed VIO error: S ∝ f^−2.4 above 0.1 Hz, flat below.
SpectralErrorModel RedModel() {
  SpectralErrorModel m;
  for (double f = 0.01; f <= 20.0; f *= 1.5) {
    m.frequencies.push_back(f);
    const double s = 1e-5 * std::pow(std::max(f, 0.1) / 0.1, -2.4);
    for (auto& axis : m.psd) axis.push_back(s);
  }
  m.psd[1] = m.psd[0];
  for (double& s : m.psd[2]) s *= 0.25;
  return m;
}

TEST(SpectralError, WhitePsdGivesTheWhiteNoiseAllanVarianceOfEq2_7) {
  SpectralErrorModel m;
  m.frequencies = {0.1, 10.0};
  const double n2 = 4e-6;  // N² in m² s
  for (auto& axis : m.psd) axis = {n2, n2};
  for (double tau : {0.05, 0.4, 3.2}) {
    EXPECT_NEAR(SpectralAllanVariance(m, 0, tau, 20.0) / (n2 / tau), 1.0, 2e-3) << tau;
  }
  // The samples: per-sample variance N² f_s.
  StreamKey key;
  key.seed = 7;
  const Eigen::MatrixX3d e = GenerateSpectralError(m, 20.0, 20000, key);
  const double var = (e.col(0).array() - e.col(0).mean()).square().mean();
  EXPECT_NEAR(var / (n2 * 20.0), 1.0, 0.03);
}

TEST(SpectralError, SamplesHaveTheClosedFormAllanVarianceOfARedModel) {
  const SpectralErrorModel m = RedModel();
  const double rate = 20.0;
  const int flights = 300;
  const std::vector<int> ms = {1, 4, 16, 64};
  for (int axis : {0, 2}) {
    std::vector<double> mean(ms.size(), 0.0);
    for (int f = 0; f < flights; ++f) {
      StreamKey key;
      key.seed = 11;
      key.replicate = static_cast<std::uint32_t>(f);
      const Eigen::MatrixX3d e = GenerateSpectralError(m, rate, 1400, key);
      for (std::size_t i = 0; i < ms.size(); ++i) mean[i] += Avar(e.col(axis), ms[i]) / flights;
    }
    for (std::size_t i = 0; i < ms.size(); ++i) {
      const double closed = SpectralAllanVariance(m, axis, ms[i] / rate, rate);
      // 300 flights: a few per cent of Monte Carlo error at m = 64 (≈ 10 independent averages a flight).
      EXPECT_NEAR(mean[i] / closed, 1.0, ms[i] >= 64 ? 0.08 : 0.04) << "axis " << axis << " m " << ms[i];
    }
  }
}

TEST(SpectralError, FlightToFlightVariationHasItsSpreadPerFrequencyAndKeepsTheMeanPower) {
  SpectralErrorModel m = RedModel();
  m.variation_frequencies = {0.1, 1.0};
  m.variation_sd = {std::vector<double>{0.6, 0.2}, std::vector<double>{0.6, 0.2}, std::vector<double>{0.0, 0.0}};
  m.Validate();
  SpectralErrorModel plain = m;
  plain.variation_frequencies.clear();
  for (auto& sd : plain.variation_sd) sd.clear();
  // The ratio of one Fourier coefficient's power with and without the variation is the flight's
  // gain exp(2u − 2v) at that frequency (same draws: substreams 1–3); below 0.1 Hz u has sd 0.6,
  // above 1 Hz 0.2, and z is untouched.
  const int flights = 2000;
  const Eigen::Index n = 400;
  const double rate = 20.0;
  std::vector<double> low, high;
  double mean_gain_low = 0.0;
  for (int f = 0; f < flights; ++f) {
    StreamKey key;
    key.seed = 3;
    key.replicate = static_cast<std::uint32_t>(f);
    const Eigen::MatrixX3d with = GenerateSpectralError(m, rate, n, key), without = GenerateSpectralError(plain, rate, n, key);
    EXPECT_EQ(with.col(2), without.col(2));
    // u at the nodes, read back through VariationAt with the same draws.
    RandomStream rng([&] {
      StreamKey k = key;
      k.substream = 0;
      return k;
    }());
    const std::vector<double> ux = {0.6 * rng.Normal(), 0.2 * rng.Normal()};
    low.push_back(VariationAt(m, ux, 0.05));
    high.push_back(VariationAt(m, ux, 5.0));
    mean_gain_low += std::exp(2.0 * VariationAt(m, ux, 0.05) - 2.0 * VariationVariance(m, 0, 0.05)) / flights;
  }
  auto sd = [](const std::vector<double>& v) {
    double mean = 0.0, ss = 0.0;
    for (double x : v) mean += x / static_cast<double>(v.size());
    for (double x : v) ss += (x - mean) * (x - mean);
    return std::sqrt(ss / static_cast<double>(v.size() - 1));
  };
  EXPECT_NEAR(sd(low), 0.6, 0.03);
  EXPECT_NEAR(sd(high), 0.2, 0.01);
  EXPECT_NEAR(mean_gain_low, 1.0, 0.08);
  EXPECT_NEAR(VariationVariance(m, 0, std::sqrt(0.1 * 1.0)), 0.25 * 0.36 + 0.25 * 0.04, 1e-12);  // halfway in log f
  // The generated series: more spread of the low-frequency power between flights than of the high.
  std::vector<double> slow, fast;
  for (int f = 0; f < 400; ++f) {
    StreamKey key;
    key.seed = 9;
    key.replicate = static_cast<std::uint32_t>(f);
    const Eigen::MatrixX3d e = GenerateSpectralError(m, rate, 4000, key);
    const Eigen::VectorXd x = e.col(0);
    Eigen::VectorXd d(x.size() - 1);
    for (Eigen::Index i = 0; i + 1 < x.size(); ++i) d[i] = x[i + 1] - x[i];
    slow.push_back(std::log(Avar(x, 128)));
    fast.push_back(std::log(d.squaredNorm()));
  }
  EXPECT_GT(sd(slow), 2.0 * sd(fast));
}

// The predictive law of a new flight (variation_dof ν with the sampling part given): the whole
// spread of ln σ²(τ) between flights is Student-t with ν degrees of freedom and variance
// 4 (sd² + s_s²) at w = 1, not only its level part. Here the level and the sampling shares are
// equal (s_s measured first from flights without variation), so the 90 % half-width is t₄'s
// 2.132 × 2 √(sd² + s_s²); the t on the level alone gives a band ≈ 10 % narrower.
TEST(SpectralError, TheScalesUncertaintyWidensTheSamplingSpreadToo) {
  const bool quick = std::getenv("VODOE_TEST_QUICK") != nullptr;
  const int flights = quick ? 400 : 2000;
  const Eigen::Index n = 1350;
  const double rate = 20.0;
  const int m_tau = 32;  // τ = 1.6 s
  auto log_avars = [&](const SpectralErrorModel& model, std::uint64_t seed) {
    std::vector<double> out;
    for (int f = 0; f < flights; ++f) {
      StreamKey key;
      key.seed = seed;
      key.replicate = static_cast<std::uint32_t>(f);
      const Eigen::MatrixX3d e = GenerateSpectralError(model, rate, n, key);
      for (int a = 0; a < 3; ++a) out.push_back(std::log(Avar(e.col(a), m_tau)));
    }
    return out;
  };
  auto variance = [](const std::vector<double>& v) {
    double mean = 0.0, ss = 0.0;
    for (double x : v) mean += x / static_cast<double>(v.size());
    for (double x : v) ss += (x - mean) * (x - mean);
    return ss / static_cast<double>(v.size() - 1);
  };
  auto half_width = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const auto at = [&](double p) { return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))]; };
    return 0.5 * (at(0.95) - at(0.05));
  };
  SpectralErrorModel m = RedModel();
  const double sampling_sd = std::sqrt(variance(log_avars(m, 11))) / 2.0;  // on the log-amplitude scale
  m.variation_frequencies = {0.5};
  m.variation_sd = {std::vector<double>{sampling_sd}, std::vector<double>{sampling_sd}, std::vector<double>{sampling_sd}};
  m.variation_dof = 4;
  SpectralErrorModel level_only = m;
  m.variation_sampling_sd = m.variation_sd;
  m.variation_sampling_duration = static_cast<double>(n) / rate;
  m.Validate();
  const double expected = 2.1318 * 2.0 * std::sqrt(2.0) * sampling_sd;
  const double whole = half_width(log_avars(m, 12)), level = half_width(log_avars(level_only, 12));
  EXPECT_NEAR(whole / expected, 1.0, quick ? 0.15 : 0.07) << "half-width " << whole << ", t₄ " << expected;
  EXPECT_LT(level / whole, 0.96) << level << " against " << whole;
  // A flight of four times the logged length keeps a quarter of the sampling variance: its
  // node variance is w sd² + (w − 1) s_s²/4, so its band is narrower than at the logged length.
  SpectralErrorModel longer = m;
  longer.variation_sampling_duration = 0.25 * static_cast<double>(n) / rate;
  EXPECT_LT(half_width(log_avars(longer, 12)), whole);
}

TEST(SpectralError, SameKeySameSeriesAndTheAxesDrawApart) {
  const SpectralErrorModel m = RedModel();
  StreamKey key;
  key.seed = 5;
  const Eigen::MatrixX3d a = GenerateSpectralError(m, 15.0, 500, key), b = GenerateSpectralError(m, 15.0, 500, key);
  EXPECT_EQ(a, b);
  EXPECT_NE(a.col(0), a.col(1));  // same PSD, own draws
}

TEST(SpectralError, BadTablesAreRefusedNamingTheEntry) {
  SpectralErrorModel m = RedModel();
  m.psd[1][3] = -1.0;
  try {
    m.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("psd.y[3]"), std::string::npos) << e.what();
  }
  m = RedModel();
  std::swap(m.frequencies[2], m.frequencies[3]);
  EXPECT_THROW(m.Validate(), std::invalid_argument);
  m = RedModel();
  m.psd[2].pop_back();
  EXPECT_THROW(m.Validate(), std::invalid_argument);
  m = RedModel();
  m.variation_frequencies = {1.0};
  m.variation_sd = {std::vector<double>{0.1}, std::vector<double>{std::nan("")}, std::vector<double>{0.1}};
  EXPECT_THROW(m.Validate(), std::invalid_argument);
  m.variation_sd[1] = {0.1, 0.2};
  EXPECT_THROW(m.Validate(), std::invalid_argument);
  m.variation_sd[1] = {0.1};
  m.Validate();
  m.variation_sampling_sd = {std::vector<double>{0.1}, std::vector<double>{0.1}, std::vector<double>{-0.1}};
  m.variation_sampling_duration = 60.0;
  try {
    m.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sampling_sd.z[0]"), std::string::npos) << e.what();
  }
  m.variation_sampling_sd[2] = {0.1};
  m.variation_sampling_duration = 0.0;
  EXPECT_THROW(m.Validate(), std::invalid_argument);  // the duration it holds for is needed
}

}  // namespace
}  // namespace vodoe::sim
