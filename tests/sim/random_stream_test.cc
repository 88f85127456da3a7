// The normal generator of RandomStream (the 256-layer ziggurat of sim/ziggurat_tables.h): its
// tables follow from their defining recursion; over millions of draws the first four moments,
// the Kolmogorov–Smirnov distance to Boost.Math's normal CDF, a chi-squared test on 200
// equiprobable bins (which sees any wrong wedge or layer), the tail rates beyond the ziggurat's
// r and beyond 4.5 and the lag-1 correlation are those of N(0, 1); the draws are a pure
// function of the key and their index (Normals = repeated Normal, copies continue alike).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <vector>

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <gtest/gtest.h>

#include "sim/random_stream.h"
#include "sim/ziggurat_tables.h"

namespace vodoe::sim {
namespace {

bool Quick() { return std::getenv("VODOE_TEST_QUICK") != nullptr; }

// Every statistic below is compared with its sampling distribution at this two-sided level
// (per statistic; the test draws fixed seeds, so a pass is reproducible, and a generator off by
// the smallest effect these sample sizes resolve fails).
constexpr double kZ = 4.5;  // standard errors (two-sided p ≈ 7e-6)
constexpr double kTableTolerance = 1e-14;  // relative, recursion vs written-out table

double Density(double x) { return std::exp(-0.5 * x * x); }

std::vector<double> Draw(std::size_t n, std::uint32_t replicate) {
  std::vector<double> z(n);
  // Several streams, as the simulator uses them: each one's draws must be N(0, 1) on its own.
  const std::size_t per_stream = n / 8;
  for (std::uint32_t s = 0; s < 8; ++s) {
    RandomStream rng({.seed = 2026, .design_point = s, .replicate = replicate, .stream = StreamId::kDisturbance});
    rng.Normals(z.data() + s * per_stream, s == 7 ? n - 7 * per_stream : per_stream);
  }
  return z;
}

TEST(RandomStream, ZigguratTablesFollowTheirRecursion) {
  const double r = kZigguratR, v = kZigguratV;
  EXPECT_NEAR(v, r * Density(r) + std::sqrt(std::numbers::pi / 2.0) * std::erfc(r / std::numbers::sqrt2),
              kTableTolerance * v);
  EXPECT_NEAR(kZigguratX[0], v / Density(r), kTableTolerance * kZigguratX[0]);
  EXPECT_EQ(kZigguratX[1], r);
  EXPECT_EQ(kZigguratX[256], 0.0);
  for (int i = 1; i < 255; ++i) {
    const double next = std::sqrt(-2.0 * std::log(v / kZigguratX[i] + Density(kZigguratX[i])));
    EXPECT_NEAR(kZigguratX[i + 1], next, kTableTolerance * next) << "layer " << i;
    EXPECT_LT(kZigguratX[i + 1], kZigguratX[i]);
  }
  for (int i = 0; i < 256; ++i) EXPECT_NEAR(kZigguratF[i], Density(kZigguratX[i]), kTableTolerance) << "layer " << i;
  // The top layer closes the ziggurat: its area v is what is left under the curve above F[255].
  EXPECT_NEAR(v / kZigguratX[255] + Density(kZigguratX[255]), 1.0, 1e-12);
}

TEST(RandomStream, NormalMomentsMatchTheStandardNormal) {
  const std::size_t n = Quick() ? 1'000'000 : 4'000'000;
  const std::vector<double> z = Draw(n, 0);
  double m1 = 0.0, m2 = 0.0, m3 = 0.0, m4 = 0.0;
  for (double x : z) {
    const double x2 = x * x;
    m1 += x;
    m2 += x2;
    m3 += x2 * x;
    m4 += x2 * x2;
  }
  const double nn = static_cast<double>(n);
  m1 /= nn;
  m2 /= nn;
  m3 /= nn;
  m4 /= nn;
  // Standard errors of the raw moments of N(0, 1): Var x = 1, Var x² = 2, Var x³ = 15, Var x⁴ = 96.
  EXPECT_NEAR(m1, 0.0, kZ * std::sqrt(1.0 / nn));
  EXPECT_NEAR(m2, 1.0, kZ * std::sqrt(2.0 / nn));
  EXPECT_NEAR(m3, 0.0, kZ * std::sqrt(15.0 / nn));
  EXPECT_NEAR(m4, 3.0, kZ * std::sqrt(96.0 / nn));
}

TEST(RandomStream, NormalPassesKolmogorovSmirnovAndEquiprobableBinsAgainstBoostNormalCdf) {
  const std::size_t n = Quick() ? 1'000'000 : 4'000'000;
  std::vector<double> z = Draw(n, 1);
  const boost::math::normal normal;
  // Chi-squared on equiprobable bins: the bin of x is ⌊B Φ(x)⌋.
  constexpr int kBins = 200;
  std::vector<double> count(kBins, 0.0);
  for (double x : z) count[std::min(kBins - 1, static_cast<int>(kBins * boost::math::cdf(normal, x)))] += 1.0;
  const double expected = static_cast<double>(n) / kBins;
  double chi2 = 0.0;
  for (double c : count) chi2 += (c - expected) * (c - expected) / expected;
  const double p_chi2 = boost::math::cdf(boost::math::complement(boost::math::chi_squared(kBins - 1), chi2));
  EXPECT_GT(p_chi2, 1e-5) << "chi-squared " << chi2 << " on " << kBins - 1 << " df";
  // Kolmogorov–Smirnov: √n D is asymptotically Kolmogorov-distributed; P(√n D > 2.0) ≈ 6e-4,
  // P(> 2.3) ≈ 5e-5.
  std::sort(z.begin(), z.end());
  double d = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double f = boost::math::cdf(normal, z[i]);
    d = std::max({d, f - static_cast<double>(i) / n, static_cast<double>(i + 1) / n - f});
  }
  EXPECT_LT(std::sqrt(static_cast<double>(n)) * d, 2.3) << "KS distance " << d;
}

TEST(RandomStream, NormalTailRatesBeyondTheZigguratBaseAndBeyondFourAndAHalf) {
  const std::size_t n = Quick() ? 2'000'000 : 8'000'000;
  const std::vector<double> z = Draw(n, 2);
  const boost::math::normal normal;
  for (double edge : {1.0, 2.5, kZigguratR, 4.5}) {
    const double p = 2.0 * boost::math::cdf(boost::math::complement(normal, edge));
    const double expected = p * static_cast<double>(n);
    double beyond = 0.0, positive = 0.0;
    for (double x : z) {
      if (std::abs(x) > edge) {
        beyond += 1.0;
        positive += x > 0.0;
      }
    }
    SCOPED_TRACE("|z| > " + std::to_string(edge));
    EXPECT_NEAR(beyond, expected, kZ * std::sqrt(expected * (1.0 - p)));
    // Both tails equally often.
    EXPECT_NEAR(positive, 0.5 * beyond, kZ * std::sqrt(0.25 * beyond) + 0.5);
  }
  // Samples far out in the tail exist and are finite (the tail algorithm is exercised).
  EXPECT_GT(*std::max_element(z.begin(), z.end()), 4.5);
  EXPECT_LT(*std::min_element(z.begin(), z.end()), -4.5);
  for (double x : z) ASSERT_TRUE(std::isfinite(x));
}

TEST(RandomStream, SuccessiveNormalsAreUncorrelatedAndTheirSquaresToo) {
  const std::size_t n = Quick() ? 1'000'000 : 4'000'000;
  RandomStream rng({.seed = 9, .stream = StreamId::kMocapNoise});
  std::vector<double> z(n);
  rng.Normals(z.data(), n);
  double c1 = 0.0, c2 = 0.0;
  for (std::size_t i = 1; i < n; ++i) {
    c1 += z[i] * z[i - 1];
    c2 += (z[i] * z[i] - 1.0) * (z[i - 1] * z[i - 1] - 1.0);
  }
  const double nn = static_cast<double>(n - 1);
  EXPECT_NEAR(c1 / nn, 0.0, kZ / std::sqrt(nn));
  EXPECT_NEAR(c2 / nn, 0.0, kZ * 2.0 / std::sqrt(nn));  // Var((x²−1)(y²−1)) = 4
}

TEST(RandomStream, DrawsArePureFunctionsOfKeyAndIndex) {
  const StreamKey key{.seed = 5, .design_point = 3, .replicate = 11, .stream = StreamId::kVoError, .substream = 2};
  RandomStream a(key), b(key);
  std::vector<double> batch(1000);
  b.Normals(batch.data(), batch.size());
  for (double x : batch) ASSERT_EQ(a.Normal(), x);
  RandomStream copy = a;  // a copy continues exactly where the original is
  for (int i = 0; i < 100; ++i) ASSERT_EQ(copy.Normal(), a.Normal());
  StreamKey other = key;
  other.substream = 3;
  RandomStream c(key), d(other);
  int equal = 0;
  for (int i = 0; i < 100; ++i) equal += c.Normal() == d.Normal();
  EXPECT_EQ(equal, 0);
}

}  // namespace
}  // namespace vodoe::sim
