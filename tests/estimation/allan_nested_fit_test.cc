// A noise model never fits worse than a model it contains (issue 21, "fits that do what they
// say"): χ²(nkgmr) ≤ χ²(nkgm) ≤ χ²(nk) on every series — thesis-like noise terms and smooth,
// VIO-like errors whose Allan deviation rises at short τ — and the automatic choice never returns
// a misfit when a candidate describes the data. The fixture is a smooth error on which the fit of
// before ended with χ² 101.0 for nkgm against 81.7 for nk (T_B stuck at the edge of the τ range).
#include <cmath>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "estimation/allan/allan_confidence.h"
#include "estimation/allan/allan_variance.h"
#include "estimation/allan/noise_fit.h"
#include "estimation/allan_simulated_noise.h"
#include "test_paths.h"

namespace vodoe::estimation {
namespace {

constexpr double kRate = 15.0;  // a thesis flight's VO rate
constexpr double kNesting = 1e-12;  // relative slack of the χ² ordering (rounding only)

bool Quick() { return std::getenv("VODOE_TEST_QUICK") != nullptr; }

struct Fits {
  NoiseFit nk, nkgm, nkgmr, automatic;
};

Fits FitAll(const Eigen::VectorXd& y) {
  const AllanResult allan = ComputeAllanVariance(y, kRate);
  const AllanIntervals ci = ComputeConfidenceIntervals(y, allan);
  Fits f;
  f.nk = FitNoiseModel(allan, ci, {.model = NoiseModelKind::kNK});
  f.nkgm = FitNoiseModel(allan, ci, {.model = NoiseModelKind::kNKGM});
  f.nkgmr = FitNoiseModel(allan, ci, {.model = NoiseModelKind::kNKGMR});
  f.automatic = FitNoiseModel(allan, ci, {.model = NoiseModelKind::kAuto});
  return f;
}

void ExpectNested(const Fits& f, const std::string& label) {
  EXPECT_LE(f.nkgm.chi2, f.nk.chi2 * (1.0 + kNesting)) << label << ": nkgm fits worse than nk";
  EXPECT_LE(f.nkgmr.chi2, f.nkgm.chi2 * (1.0 + kNesting)) << label << ": nkgmr fits worse than nkgm";
  // auto: a misfit only when every candidate is one.
  bool any_fits = false;
  for (const NoiseModelScore& s : f.automatic.candidates) any_fits = any_fits || (std::isfinite(s.chi2) && !s.misfit);
  if (any_fits) {
    EXPECT_FALSE(f.automatic.misfit) << label << ": auto chose " << NoiseModelName(f.automatic.model)
                                     << ", a misfit, although a candidate describes the data";
  }
}

// A smooth error: white noise low-pass filtered twice (slope +1 of the Allan deviation at short
// τ, a turnover, as estimates smoothed by a VIO filter), plus some random walk.
Eigen::VectorXd SmoothError(Eigen::Index n, std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> pole(0.7, 0.97), walk(0.0, 1.0);
  const double a = pole(rng), k = walk(rng);
  Eigen::VectorXd y(n);
  double x = 0.0, s = 0.0, w = 0.0;
  for (Eigen::Index t = 0; t < n; ++t) {
    x = a * x + normal(rng);
    s = a * s + x;
    w += normal(rng);
    y[t] = 1e-3 * s + 5e-4 * k * w;
  }
  return y;
}

TEST(NestedNoiseFit, TheSmoothErrorOfTheRegressionFitsNoWorseWithTheLargerModels) {
  std::ifstream in(vodoe::testing::FixturePath("allan/nested_fit_smooth_error.csv"));
  ASSERT_TRUE(in) << "fixture missing";
  std::string line;
  std::getline(in, line);  // header
  std::vector<double> values;
  while (std::getline(in, line)) values.push_back(std::stod(line));
  ASSERT_EQ(values.size(), 1000u);
  const Fits f = FitAll(Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size())));
  ExpectNested(f, "fixture");
  EXPECT_LT(f.nkgm.chi2, 81.7);  // the fit of before: 101.0
}

TEST(NestedNoiseFit, HoldsOnEverySimulatedSeries) {
  // Thesis-length series (1 000–1 600 samples at 15 Hz): noise terms of the thesis' range and
  // smooth errors, half each.
  const int series = Quick() ? 40 : 1000;
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < series; ++i) {
    const Eigen::Index n = 1000 + static_cast<Eigen::Index>(600 * unit(rng));
    Eigen::VectorXd y;
    if (i % 2 == 0) {
      testing::SimulatedTerms t;
      t.n = 1e-4 * unit(rng);
      t.k = 1e-2 * unit(rng);
      t.t_b = 2.0 + 60.0 * unit(rng);
      t.q_b = 1e-5 * unit(rng);
      t.r = unit(rng) < 0.3 ? 1e-4 * unit(rng) : 0.0;
      y = testing::SimulateRateSeries(t, kRate, n, 100 + i);
    } else {
      y = SmoothError(n, rng);
    }
    const Fits f = FitAll(y);
    ExpectNested(f, "series " + std::to_string(i));
  }
}

}  // namespace
}  // namespace vodoe::estimation
