// Checks the EDF and chi-squared intervals against Stable32 1.60's Min/Max Sigma (PHASE.DAT,
// pink_frequency), the lag-1 noise identification on series of known type, and the coverage of
// the intervals over many simulated series.
#include "estimation/allan/allan_confidence.h"
#include "estimation/stable32_table.h"
#include "test_paths.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "estimation/allan_simulated_noise.h"

namespace vodoe::estimation {
namespace {

// Stable32 prints 5 significant digits but not the EDF it used. The EDF implied by its Min/Max
// Sigma agrees with Greenhall–Riley to 0.25 % for m >= 16 and is 1.2–1.5 % larger for m <= 4
// (e.g. 791.7 against 782.0 at m = 1 on PHASE.DAT). The half-widths 1 − Min/Sigma and
// Max/Sigma − 1 are therefore compared at 2 % relative, plus the 5-digit rounding of the table
// (7e-5 in the ratio).
constexpr double kHalfWidthRelative = 0.02;
constexpr double kTableRounding = 7e-5;
// Coverage tolerance: 4 binomial standard errors of the Monte Carlo plus 2 % for the
// chi-squared shape approximation (the EDF matches the variance of σ̂², not its whole law).
constexpr double kCoverageModelSlack = 0.02;

std::string Stable32(const std::string& p) { return vodoe::testing::Fixture("stable32/" + p); }

// Stable32's interval ends, recomputed from its own printed sigma with our EDF for its alpha.
void ExpectStable32Intervals(const std::string& file, AllanEstimator estimator, std::int64_t length) {
  const auto rows = ReadStable32(Stable32(file));
  ASSERT_FALSE(rows.empty()) << file;
  for (const StableRow& row : rows) {
    const double edf = AllanEdf(estimator, row.alpha, row.af, length);
    const VarianceInterval v = ChiSquaredInterval(row.sigma * row.sigma, edf, 0.683);
    const double ours_low = 1.0 - std::sqrt(v.low) / row.sigma;
    const double ours_high = std::sqrt(v.high) / row.sigma - 1.0;
    const double theirs_low = 1.0 - row.min_sigma / row.sigma;
    const double theirs_high = row.max_sigma / row.sigma - 1.0;
    EXPECT_NEAR(ours_low, theirs_low, kHalfWidthRelative * theirs_low + kTableRounding)
        << file << " AF " << row.af << " alpha " << row.alpha << " edf " << edf;
    EXPECT_NEAR(ours_high, theirs_high, kHalfWidthRelative * theirs_high + kTableRounding)
        << file << " AF " << row.af << " alpha " << row.alpha << " edf " << edf;
  }
}

TEST(AllanConfidenceTest, GreenhallEdfReproducesStable32MinMaxSigmaOnPhaseDat) {
  ExpectStable32Intervals("phasedat/phase_dat_adev_octave.txt", AllanEstimator::kNonOverlapping, 1000);
  ExpectStable32Intervals("phasedat/phase_dat_oadev_octave.txt", AllanEstimator::kOverlapping, 1000);
  ExpectStable32Intervals("phasedat/phase_dat_mdev_octave.txt", AllanEstimator::kModified, 1000);
}

TEST(AllanConfidenceTest, GreenhallEdfReproducesStable32OnPinkNoiseForEveryAlpha) {
  // Stable32's own noise identification chose alpha = -1, -2 and 0 along this table.
  ExpectStable32Intervals("pink_frequency/s32_oadev_octave.txt", AllanEstimator::kOverlapping, 10000);
}

TEST(AllanConfidenceTest, ChiSquaredIntervalBracketsTheEstimateAndNarrowsWithEdf) {
  const VarianceInterval narrow = ChiSquaredInterval(1.0, 1000.0, 0.95);
  const VarianceInterval wide = ChiSquaredInterval(1.0, 5.0, 0.95);
  EXPECT_LT(narrow.low, 1.0);
  EXPECT_GT(narrow.high, 1.0);
  EXPECT_LT(wide.low, narrow.low);
  EXPECT_GT(wide.high, narrow.high);
  EXPECT_THROW(ChiSquaredInterval(1.0, 5.0, 1.0), std::invalid_argument);
}

TEST(AllanConfidenceTest, LagOneIdentificationFindsWhiteAndRandomWalk) {
  testing::SimulatedTerms white;
  white.n = 1.0;
  testing::SimulatedTerms walk;
  walk.k = 1.0;
  const Eigen::VectorXd yw = testing::SimulateRateSeries(white, 10.0, 20000, 1);
  const Eigen::VectorXd yk = testing::SimulateRateSeries(walk, 10.0, 20000, 2);
  for (const std::int64_t m : {1, 4, 16, 64}) {
    int alpha = 99;
    ASSERT_TRUE(IdentifyNoiseExponent(yw, m, alpha));
    EXPECT_EQ(alpha, 0) << "white, m=" << m;
    ASSERT_TRUE(IdentifyNoiseExponent(yk, m, alpha));
    EXPECT_EQ(alpha, -2) << "random walk, m=" << m;
  }
  int alpha = 7;
  EXPECT_FALSE(IdentifyNoiseExponent(yw, 1000, alpha));  // 20 averaged points: too few
  EXPECT_EQ(alpha, 7);
}

// The O(N) identification from one cumulative sum gives the exponent and the δ of the direct
// definition (m-averages from the samples, QR detrending) at every octave m, for white, random
// walk, Gauss–Markov and ramp series with a large offset, and keeps the 30-point rule.
TEST(AllanConfidenceTest, CumulativeSumIdentificationEqualsTheDirectDefinition) {
  constexpr double kDeltaTolerance = 1e-9;
  testing::SimulatedTerms white, walk, markov, mixed;
  white.n = 1.0;
  walk.k = 1.0;
  markov.q_b = 4.0;
  markov.t_b = 5.0;
  mixed.n = 0.1;
  mixed.k = 0.01;
  mixed.r = 1e-3;
  int seed = 10;
  for (const auto* terms : {&white, &walk, &markov, &mixed}) {
    Eigen::VectorXd y = testing::SimulateRateSeries(*terms, 10.0, 50000, ++seed);
    y.array() += 1e3;  // an offset, which neither path may depend on
    LagOneNoiseIdentifier fast(y);
    for (std::int64_t m = 1; m <= 4096; m *= 2) {
      int direct_alpha = 99, fast_alpha = 99;
      double direct_delta = -9.0, fast_delta = -9.0;
      const bool direct_ok = IdentifyNoiseExponent(y, m, direct_alpha, &direct_delta);
      ASSERT_EQ(fast.Identify(m, fast_alpha, &fast_delta), direct_ok) << "m=" << m;
      if (!direct_ok) {
        EXPECT_EQ(fast_alpha, 99);
        continue;
      }
      EXPECT_EQ(fast_alpha, direct_alpha) << "seed " << seed << " m=" << m;
      EXPECT_NEAR(fast_delta, direct_delta, kDeltaTolerance) << "seed " << seed << " m=" << m;
    }
  }
  // Samples near the largest double: the direct sums overflow, the scaled ones do not.
  Eigen::VectorXd huge = testing::SimulateRateSeries(white, 10.0, 5000, 3) * 1e307;
  int alpha = 99;
  ASSERT_TRUE(LagOneNoiseIdentifier(huge).Identify(4, alpha));
  EXPECT_EQ(alpha, 0);
}

// Over many seeds the interval at each τ covers the exact expected Allan variance at the nominal
// rate: white noise (α = 0), random walk (α = −2) and the sum of white, random walk,
// Gauss–Markov and ramp terms, all three estimators, the exponent taken from the lag-1
// identification as for real data.
TEST(AllanConfidenceTest, IntervalsCoverTheTruthAtTheNominalRate) {
  const int seeds = testing::QuickMode() ? 150 : 600;
  const Eigen::Index length = 2048;
  const double rate = 10.0;
  const double confidence = 0.6827;
  const double tolerance = 4.0 * std::sqrt(confidence * (1.0 - confidence) / seeds) + kCoverageModelSlack;
  testing::SimulatedTerms white;
  white.n = 0.3;
  testing::SimulatedTerms walk;
  walk.k = 0.2;
  testing::SimulatedTerms mixed;  // every term of eq. 2.19, each dominating somewhere
  mixed.n = 0.3;
  mixed.k = 0.02;
  mixed.t_b = 2.0;
  mixed.q_b = 0.05;
  mixed.r = 1e-4;
  for (const auto& terms : {white, walk, mixed}) {
    for (const AllanEstimator e :
         {AllanEstimator::kOverlapping, AllanEstimator::kNonOverlapping, AllanEstimator::kModified}) {
      const std::vector<std::int64_t> m = {1, 4, 16, 64};
      std::vector<double> truth;
      for (const auto mi : m) truth.push_back(testing::ExpectedAvar(terms, rate, e, mi));
      std::vector<int> covered(m.size(), 0);
      for (int seed = 0; seed < seeds; ++seed) {
        const Eigen::VectorXd y = testing::SimulateRateSeries(terms, rate, length, 1000 + seed);
        const AllanResult r = ComputeAllanVarianceAt(y, rate, e, m);
        AllanConfidenceOptions o;
        o.confidence = confidence;
        const AllanIntervals ci = ComputeConfidenceIntervals(y, r, o);
        for (std::size_t i = 0; i < m.size(); ++i) {
          covered[i] += (ci.avar_low[i] <= truth[i] && truth[i] <= ci.avar_high[i]) ? 1 : 0;
        }
      }
      for (std::size_t i = 0; i < m.size(); ++i) {
        const double rate_covered = static_cast<double>(covered[i]) / seeds;
        EXPECT_NEAR(rate_covered, confidence, tolerance)
            << AllanEstimatorName(e) << " m=" << m[i] << (terms.q_b > 0 ? " mixed" : terms.k > 0 ? " random walk" : " white");
      }
    }
  }
}

}  // namespace
}  // namespace vodoe::estimation
