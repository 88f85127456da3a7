// Checks that the noise-term fit is honest about itself (issue 13, part 3): the 68 % intervals
// est ± se cover the true terms in 68 % of simulated flights (within Monte Carlo error) now
// that the standard errors include the correlation of the τ estimates, where the independent-τ
// errors did not; the misfit warning stays quiet on data the model describes and fires on a
// smooth error whose Allan deviation rises with slope +1; the automatic model choice by AICc
// picks the model that generated the data and does not pick one that misses a smooth error by 2×.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "estimation/allan/allan_confidence.h"
#include "estimation/allan/allan_variance.h"
#include "estimation/allan/noise_fit.h"
#include "estimation/allan_simulated_noise.h"

namespace vodoe::estimation {
namespace {

// A thesis flight: VO at 15 Hz for ~107 s.
constexpr double kRate = 15.0;
constexpr Eigen::Index kLength = 1600;
constexpr double kNominalCoverage = 0.682689492137085897;
// Coverage within this many Monte Carlo standard errors √(p(1−p)/S) of 68.27 %.
constexpr double kCoverageSigmas = 3.0;

struct Flight {
  AllanResult allan;
  AllanIntervals ci;
};

Flight Analyse(const Eigen::VectorXd& y) {
  Flight f;
  f.allan = ComputeAllanVariance(y, kRate);
  f.ci = ComputeConfidenceIntervals(y, f.allan);
  return f;
}

struct Coverage {
  int hits = 0, count = 0;
  void Add(bool hit) {
    hits += hit ? 1 : 0;
    ++count;
  }
  double Fraction() const { return count > 0 ? static_cast<double>(hits) / count : 0.0; }
};

double McError(int count) { return std::sqrt(kNominalCoverage * (1.0 - kNominalCoverage) / count); }

// N and K, each dominating half of the τ range (crossover τ = √3 N / K ≈ 2 s).
TEST(AllanFitHonestyTest, IntervalsOfNAndKCoverTheTruthIn68PercentOfFlights) {
  const int flights = testing::QuickMode() ? 150 : 600;
  testing::SimulatedTerms truth;
  truth.n = 0.01;
  truth.k = 0.0087;
  Coverage n, k, n_independent, k_independent;
  int misfits = 0;
  for (int s = 0; s < flights; ++s) {
    const Flight f = Analyse(testing::SimulateRateSeries(truth, kRate, kLength, 50000 + static_cast<std::uint64_t>(s)));
    NoiseFitOptions o;
    o.model = NoiseModelKind::kNK;
    const NoiseFit fit = FitNoiseModel(f.allan, f.ci, o);
    ASSERT_EQ(fit.se_method, "correlated");
    o.correlated_errors = false;
    const NoiseFit old = FitNoiseModel(f.allan, f.ci, o);
    ASSERT_EQ(old.se_method, "independent");
    EXPECT_EQ(old.terms.n, fit.terms.n);  // the estimator is unchanged, only its uncertainty
    n.Add(std::abs(fit.terms.n - truth.n) <= fit.se.n);
    k.Add(std::abs(fit.terms.k - truth.k) <= fit.se.k);
    n_independent.Add(std::abs(old.terms.n - truth.n) <= old.se.n);
    k_independent.Add(std::abs(old.terms.k - truth.k) <= old.se.k);
    misfits += fit.misfit ? 1 : 0;
  }
  std::printf("coverage of the 68.3 %% intervals over %d flights (MC error %.3f): N %.3f, K %.3f; "
              "with independent tau: N %.3f, K %.3f; misfit warnings %d\n",
              flights, McError(flights), n.Fraction(), k.Fraction(), n_independent.Fraction(), k_independent.Fraction(),
              misfits);
  EXPECT_NEAR(n.Fraction(), kNominalCoverage, kCoverageSigmas * McError(flights));
  EXPECT_NEAR(k.Fraction(), kNominalCoverage, kCoverageSigmas * McError(flights));
  // The independent-τ errors of K were too small: their coverage is far below 68 %.
  EXPECT_LT(k_independent.Fraction(), kNominalCoverage - kCoverageSigmas * McError(flights));
  // A correct model is rarely flagged (the 99.9 % point; heavier tails at long τ allow a few).
  EXPECT_LE(misfits, std::max(3, flights / 50));
}

// The thesis' model with a Gauss–Markov term whose time constant lies inside the τ range.
TEST(AllanFitHonestyTest, IntervalsOfTheGaussMarkovModelCoverTheTruth) {
  const int flights = testing::QuickMode() ? 100 : 400;
  testing::SimulatedTerms truth;
  truth.n = 0.01;
  truth.k = 2e-3;
  truth.t_b = 3.0;
  truth.q_b = 2e-4;
  Coverage n, k, q;
  for (int s = 0; s < flights; ++s) {
    const Flight f = Analyse(testing::SimulateRateSeries(truth, kRate, kLength, 80000 + static_cast<std::uint64_t>(s)));
    const NoiseFit fit = FitNoiseModel(f.allan, f.ci, {.model = NoiseModelKind::kNKGM});
    // A term at its bound has no interval: count it as not covered unless the truth is at the bound.
    n.Add(std::isfinite(fit.se.n) && std::abs(fit.terms.n - truth.n) <= fit.se.n);
    k.Add(std::isfinite(fit.se.k) && std::abs(fit.terms.k - truth.k) <= fit.se.k);
    q.Add(std::isfinite(fit.se.q_b) && std::abs(fit.terms.q_b - truth.q_b) <= fit.se.q_b);
  }
  std::printf("nkgm coverage over %d flights (MC error %.3f): N %.3f, K %.3f, Q_B %.3f\n", flights, McError(flights),
              n.Fraction(), k.Fraction(), q.Fraction());
  // N (short τ) and Q_B (the hump) are determined; K trades against the Gauss–Markov term over a
  // flight of 107 s and sits at its bound (no interval) on part of the flights, so its coverage
  // is only printed (bench/RESULTS.md).
  EXPECT_NEAR(n.Fraction(), kNominalCoverage, kCoverageSigmas * McError(flights));
  EXPECT_NEAR(q.Fraction(), kNominalCoverage, kCoverageSigmas * McError(flights));
}

// White noise low-pass filtered twice (time constant T): a smooth error, σ(τ) ∝ τ for τ ≪ T:
// slope +1 in the Allan deviation (+2 in the variance), which N, K and Gauss–Markov cannot
// produce, as the VIO error of issue 13 (nkgm 2–5× below the data over two decades of τ). With
// T = 10 s the rise spans the whole flight and the rate ramp of nkgmr can follow it.
Eigen::VectorXd SmoothError(std::uint64_t seed, double time_constant) {
  testing::SimulatedTerms white;
  white.n = 0.05;
  const Eigen::VectorXd w = testing::SimulateRateSeries(white, kRate, kLength, seed);
  const double a = std::exp(-1.0 / (kRate * time_constant));
  Eigen::VectorXd y(kLength);
  double s1 = 0.0, s2 = 0.0;
  for (Eigen::Index i = 0; i < kLength; ++i) {
    s1 = a * s1 + (1.0 - a) * w[i];
    s2 = a * s2 + (1.0 - a) * s1;
    y[i] = s2 + 1e-6 * w[i] / white.n;  // a trace of white noise, far below the smooth part
  }
  return y;
}

TEST(AllanFitHonestyTest, SmoothErrorIsFlaggedAndAutoDoesNotMissItByTwo) {
  const int series = testing::QuickMode() ? 3 : 10;
  for (int s = 0; s < series; ++s) {
    const Flight f = Analyse(SmoothError(900 + static_cast<std::uint64_t>(s), 10.0));
    // The slope of the Allan deviation at the shortest τ is close to +1.
    const double slope = std::log(f.allan.adev[2] / f.allan.adev[0]) / std::log(f.allan.tau[2] / f.allan.tau[0]);
    EXPECT_NEAR(slope, 1.0, 0.1) << "seed " << s;
    const NoiseFit nkgm = FitNoiseModel(f.allan, f.ci, {.model = NoiseModelKind::kNKGM});
    EXPECT_TRUE(nkgm.misfit) << "seed " << s << ": reduced chi2 " << nkgm.reduced_chi2 << " threshold "
                             << nkgm.misfit_threshold;
    EXPECT_NE(NoiseFitWarning(nkgm).find("does not describe the data"), std::string::npos);
    const NoiseFit chosen = FitNoiseModel(f.allan, f.ci, {.model = NoiseModelKind::kAuto});
    ASSERT_EQ(chosen.candidates.size(), 3u);
    EXPECT_TRUE(chosen.automatic);
    // The chosen model is the best of the three, and within a factor 2 of the measured Allan
    // deviation at every τ where the estimate can tell a factor 2 (at least 10 degrees of
    // freedom: its 95 % interval is then within ±45 %).
    double worst = 0.0;
    for (std::size_t i = 0; i < f.allan.tau.size(); ++i) {
      if (f.ci.edf[i] < 10.0) continue;
      worst = std::max(worst, std::abs(std::log(std::sqrt(chosen.model_avar[i]) / f.allan.adev[i])));
    }
    std::printf("smooth error seed %d: slope %.2f, nkgm reduced chi2 %.1f (> %.2f), auto chose %s "
                "(AICc nk %.4g, nkgm %.4g, nkgmr %.4g), worst ratio %.2f, misfit %d\n",
                s, slope, nkgm.reduced_chi2, nkgm.misfit_threshold, NoiseModelName(chosen.model).c_str(),
                chosen.candidates[0].aicc, chosen.candidates[1].aicc, chosen.candidates[2].aicc, std::exp(worst),
                chosen.misfit ? 1 : 0);
    EXPECT_LT(worst, std::log(2.0)) << "seed " << s << ": auto chose " << NoiseModelName(chosen.model);
    for (const NoiseModelScore& c : chosen.candidates) EXPECT_GE(c.aicc, chosen.aicc);
  }
}

// T = 2 s: the error rises (slope +1), peaks near T and flattens within the flight — a shape no
// candidate has. The thesis' models without R are flagged; the choice of auto is printed.
TEST(AllanFitHonestyTest, AShapeNoCandidateHasFlagsTheModelsWithoutTheRamp) {
  const int series = testing::QuickMode() ? 3 : 10;
  for (int s = 0; s < series; ++s) {
    const Flight f = Analyse(SmoothError(700 + static_cast<std::uint64_t>(s), 2.0));
    const NoiseFit chosen = FitNoiseModel(f.allan, f.ci, {.model = NoiseModelKind::kAuto});
    std::printf("hump seed %d: auto chose %s, reduced chi2 %.3g, misfit %d\n", s, NoiseModelName(chosen.model).c_str(),
                chosen.reduced_chi2, chosen.misfit ? 1 : 0);
    EXPECT_TRUE(chosen.candidates[0].misfit) << "nk, seed " << s;
    EXPECT_TRUE(chosen.candidates[1].misfit) << "nkgm, seed " << s;
  }
}

TEST(AllanFitHonestyTest, AutoChoosesTheGeneratingModel) {
  const int series = testing::QuickMode() ? 4 : 20;
  int nk_right = 0, gm_right = 0;
  for (int s = 0; s < series; ++s) {
    testing::SimulatedTerms nk;
    nk.n = 0.01;
    nk.k = 0.0087;
    const Flight a = Analyse(testing::SimulateRateSeries(nk, kRate, kLength, 3000 + static_cast<std::uint64_t>(s)));
    nk_right += FitNoiseModel(a.allan, a.ci, {.model = NoiseModelKind::kAuto}).model == NoiseModelKind::kNK ? 1 : 0;
    testing::SimulatedTerms gm;
    gm.n = 0.01;
    gm.t_b = 1.0;
    gm.q_b = 4e-3;
    const Flight b = Analyse(testing::SimulateRateSeries(gm, kRate, kLength, 4000 + static_cast<std::uint64_t>(s)));
    gm_right += FitNoiseModel(b.allan, b.ci, {.model = NoiseModelKind::kAuto}).model != NoiseModelKind::kNK ? 1 : 0;
  }
  std::printf("auto: nk chosen on %d of %d N+K flights, a Gauss-Markov model on %d of %d N+GM flights\n", nk_right,
              series, gm_right, series);
  EXPECT_GE(nk_right, series * 3 / 4);
  EXPECT_GE(gm_right, series * 3 / 4);
}

TEST(AllanFitHonestyTest, BoundTermsAreFlaggedInTheMask) {
  // White noise only: K is held at zero, and the mask says so.
  testing::SimulatedTerms white;
  white.n = 0.01;
  const Flight f = Analyse(testing::SimulateRateSeries(white, kRate, kLength, 5));
  const NoiseFit fit = FitNoiseModel(f.allan, f.ci, {.model = NoiseModelKind::kNKGM});
  for (const std::string& name : fit.at_bound) {
    const int bit = name == "N" ? kBoundN : name == "K" ? kBoundK : name == "T_B" ? kBoundTB : name == "Q_B" ? kBoundQB : kBoundR;
    EXPECT_NE(fit.BoundMask() & bit, 0) << name;
  }
  EXPECT_EQ(fit.BoundMask() == 0, fit.at_bound.empty());
  EXPECT_EQ(NoiseFitWarning(NoiseModelKind::kNK, 2.0, 3.0), "");
  EXPECT_EQ(NoiseFitWarning(NoiseModelKind::kNK, 5.0, 3.0),
            "nk does not describe the data: reduced chi2 5 > 3 (99.9 % point)");
  EXPECT_EQ(ParseNoiseModel("auto"), NoiseModelKind::kAuto);
}

}  // namespace
}  // namespace vodoe::estimation
