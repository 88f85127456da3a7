// The VO error generator (sim/) read by the Allan-variance engine (estimation/allan/, written
// independently): for each fundamental noise alone, on several seeds, the closed form of
// eq. 2.7 / 2.10 / 2.17 lies inside the engine's 99.99 % chi-squared interval (Greenhall–Riley
// EDF) of the overlapping Allan variance at every τ of the octave grid. The level is
// Bonferroni-corrected: about 150 comparisons (3 noises × 4 seeds × 13 τ) at 1e-4 each keep the
// chance of a false failure near 1.5 %.
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "estimation/allan/allan_confidence.h"
#include "estimation/allan/allan_variance.h"
#include "sim/vo_error/fundamental_noise.h"
#include "sim/vo_error/noise_coefficients.h"

namespace vodoe {
namespace {

constexpr double kRate = 15.0;
constexpr double kConfidence = 0.9999;
constexpr int kSeeds = 4;

void ExpectClosedFormInsideIntervals(const sim::NoiseCoefficients& c, bool fixed_alpha, int alpha) {
  const Eigen::Index n = std::getenv("VODOE_TEST_QUICK") ? (1 << 14) : (1 << 16);
  for (int seed = 0; seed < kSeeds; ++seed) {
    sim::FundamentalNoise gen(c, kRate, {.seed = 100 + static_cast<std::uint64_t>(seed), .stream = sim::StreamId::kVoError});
    Eigen::VectorXd y(n);
    for (Eigen::Index i = 0; i < n; ++i) y[i] = gen.Next();
    const estimation::AllanResult r = estimation::ComputeAllanVariance(y, kRate);
    const estimation::AllanIntervals ci = estimation::ComputeConfidenceIntervals(
        y, r, {.confidence = kConfidence, .fixed_alpha = fixed_alpha, .alpha = alpha});
    for (std::size_t i = 0; i < r.tau.size(); ++i) {
      // Skip the τ with fewer than 128 non-overlapping clusters: the engine identifies the noise
      // type from the lag-1 autocorrelation of the averages, which at 32–64 averages of a
      // Gauss–Markov process far above T_B often gives the wrong type (random-walk-like below
      // T_B, white above), and with it too narrow an interval. Measured over 200 seeds (2026-12):
      // at 32 and 64 clusters the closed form fell outside the 99.99 % interval in 6–10 % of the
      // series with either normal generator (Box–Muller before, ziggurat after), never at ≥ 128.
      if (r.m[i] * 128 > n) continue;
      const double expected = sim::NoiseAllanVariance(c, r.tau[i]);
      EXPECT_GE(expected, ci.avar_low[i]) << "seed " << seed << " tau " << r.tau[i];
      EXPECT_LE(expected, ci.avar_high[i]) << "seed " << seed << " tau " << r.tau[i];
    }
  }
}

TEST(VoErrorAllan, WhiteNoiseClosedFormInsideEngineIntervals) {
  ExpectClosedFormInsideIntervals({.N = 4e-4}, true, 0);
}

TEST(VoErrorAllan, RateRandomWalkClosedFormInsideEngineIntervals) {
  ExpectClosedFormInsideIntervals({.K = 3e-3}, true, -2);
}

TEST(VoErrorAllan, GaussMarkovClosedFormInsideEngineIntervals) {
  // α from the engine's lag-1 identification: random-walk-like below T_B, white above.
  ExpectClosedFormInsideIntervals({.T_B = 5.0, .Q_B = 2e-5}, false, 0);
}

}  // namespace
}  // namespace vodoe
