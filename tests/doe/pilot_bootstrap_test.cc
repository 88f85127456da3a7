// The parametric bootstrap of a pilot (doe/pilot_bootstrap.h) against its closed forms: the fit's
// residual mean square equal to the ANOVA engine's error mean square, E[σ²*] = s² ν/(ν − 2), the
// pivot ν s²/σ²* distributed as χ²(ν) and the coefficients, standardised by the drawn variance,
// as N(0, 1) (Kolmogorov–Smirnov against Boost.Math's distributions), per cell and pooled.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>

#include <Eigen/Dense>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>

#include "doe/pilot_bootstrap.h"
#include "estimation/linear_model/anova.h"
#include "estimation/linear_model/factorial_data.h"

namespace vodoe::doe {
namespace {

// Kolmogorov–Smirnov critical value at 0.1 % for n draws (1.95/√n, Massey 1951's asymptotic form).
double KsCritical(std::size_t n) { return 1.95 / std::sqrt(static_cast<double>(n)); }

int Draws() { return std::getenv("VODOE_TEST_QUICK") ? 1500 : 4000; }

template <class Cdf>
double KsDistance(std::vector<double> x, Cdf cdf) {
  std::sort(x.begin(), x.end());
  double d = 0.0;
  const double n = static_cast<double>(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double f = cdf(x[i]);
    d = std::max({d, f - i / n, (i + 1) / n - f});
  }
  return d;
}

// A pilot of `per_cell` flights in every cell of a 2^k design, y = 5 + x_0 + noise of sd `sd(cell)`.
template <class Sd>
PilotData Pilot(std::size_t k, int per_cell, Sd sd, unsigned seed) {
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> z;
  PilotData p;
  for (std::size_t f = 0; f < k; ++f) {
    p.factors.push_back(std::string(1, static_cast<char>('A' + f)));
    p.level_labels.push_back({"lo", "hi"});
  }
  p.responses = {"y"};
  p.values.assign(1, {});
  for (int r = 0; r < per_cell; ++r) {
    for (int c = 0; c < (1 << k); ++c) {
      p.cells.push_back(c);
      p.minutes.push_back(1.0);
      p.values[0].push_back(5.0 + ((c & 1) ? 1.0 : -1.0) + sd(c) * z(gen));
    }
  }
  p.source = "test pilot";
  return p;
}

TEST(PilotBootstrap, PooledFitIsTheAnovaEnginesErrorMeanSquare) {
  const PilotData p = Pilot(4, 1, [](int) { return 0.5; }, 3);
  const PilotFit fit = FitPilot(p, 0, "main");
  EXPECT_EQ(fit.model, "main");
  EXPECT_EQ(fit.pooled_df, 16 - 5);
  estimation::FactorialData data;
  for (std::size_t f = 0; f < 4; ++f) {
    std::vector<std::string> l;
    for (int c : p.cells) l.push_back(((c >> f) & 1) ? "hi" : "lo");
    data.AddQualitative(p.factors[f], l);
  }
  const estimation::AnovaModel m(data, estimation::ModelTerms::MainEffects(4));
  const Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(p.values[0].data(), 16);
  const estimation::AnovaTable t = m.Analyze(y);
  EXPECT_NEAR(fit.pooled_variance, t.error.ms, 1e-12 * t.error.ms);
  // β̂ of the ±1 coding: the fitted values are the engine's.
  for (std::size_t i = 0; i < 16; ++i) {
    EXPECT_NEAR(fit.coded.row(p.cells[i]).dot(fit.beta), t.fitted(static_cast<Eigen::Index>(i)), 1e-10);
  }
  // A 2^4 × 1 pilot under auto: the two-way model (5 error df), as the campaign analysis resolves it.
  EXPECT_EQ(FitPilot(p, 0, "auto").model, "2way");
}

TEST(PilotBootstrap, PooledDrawsFollowTheScaledInverseChiSquareAndTheNormal) {
  const PilotData p = Pilot(4, 1, [](int) { return 0.5; }, 5);
  const PilotFit fit = FitPilot(p, 0, "main");
  const int nu = fit.pooled_df, n = Draws();
  const Eigen::MatrixXd pinv = fit.coded.completeOrthogonalDecomposition().pseudoInverse();  // β from μ (16 × 5)
  std::vector<double> pivot, z0, z1;
  double mean = 0.0;
  for (int b = 0; b < n; ++b) {
    const TruthDraw t = DrawPilotTruth(fit, 11, 0, static_cast<std::uint32_t>(b));
    const double s2 = t.variances[0];
    for (double v : t.variances) ASSERT_EQ(v, s2);  // one pooled value
    mean += s2 / n;
    pivot.push_back(nu * fit.pooled_variance / s2);
    const Eigen::VectorXd beta = pinv * Eigen::Map<const Eigen::VectorXd>(t.means.data(), 16);
    z0.push_back((beta(0) - fit.beta(0)) / std::sqrt(s2 * fit.gram_inverse(0, 0)));
    z1.push_back((beta(1) - fit.beta(1)) / std::sqrt(s2 * fit.gram_inverse(1, 1)));
  }
  // E[σ²*] = s² ν/(ν−2); sd of one draw s² ν/(ν−2) √(2/(ν−4)).
  const double expected = fit.pooled_variance * nu / (nu - 2.0);
  const double se = expected * std::sqrt(2.0 / (nu - 4.0)) / std::sqrt(static_cast<double>(n));
  EXPECT_NEAR(mean, expected, 4.0 * se);
  const boost::math::chi_squared_distribution<double> chi(nu);
  const boost::math::normal_distribution<double> normal;
  EXPECT_LT(KsDistance(pivot, [&](double x) { return boost::math::cdf(chi, x); }), KsCritical(pivot.size()));
  EXPECT_LT(KsDistance(z0, [&](double x) { return boost::math::cdf(normal, x); }), KsCritical(z0.size()));
  EXPECT_LT(KsDistance(z1, [&](double x) { return boost::math::cdf(normal, x); }), KsCritical(z1.size()));
}

TEST(PilotBootstrap, CellsFlownFiveTimesKeepTheirOwnVariances) {
  // 2^2 under auto: the two-way model is saturated, so the coefficients are the cell means.
  const PilotData p = Pilot(2, 7, [](int c) { return c >= 2 ? 2.0 : 0.5; }, 9);
  const PilotFit fit = FitPilot(p, 0, "auto");
  EXPECT_EQ(fit.model, "2way");
  const int n = Draws();
  std::vector<double> mean(4, 0.0);
  std::vector<std::vector<double>> pivot(4), z(4);
  for (int b = 0; b < n; ++b) {
    const TruthDraw t = DrawPilotTruth(fit, 2, 0, static_cast<std::uint32_t>(b));
    for (int c = 0; c < 4; ++c) {
      mean[c] += t.variances[c] / n;
      pivot[c].push_back(6.0 * fit.variances[c] / t.variances[c]);
      z[c].push_back((t.means[c] - fit.cell_means[c]) / std::sqrt(t.variances[c] / 7.0));
    }
  }
  const boost::math::chi_squared_distribution<double> chi(6);
  const boost::math::normal_distribution<double> normal;
  for (int c = 0; c < 4; ++c) {
    EXPECT_TRUE(fit.own_variance[c]);
    EXPECT_EQ(fit.variance_df[c], 6);
    // ν = 6: E = s² · 6/4, sd of a draw s² · 1.5 · √(2/2).
    const double expected = fit.variances[c] * 1.5;
    EXPECT_NEAR(mean[c], expected, 5.0 * expected / std::sqrt(static_cast<double>(n))) << c;
    EXPECT_LT(KsDistance(pivot[c], [&](double x) { return boost::math::cdf(chi, x); }), KsCritical(pivot[c].size())) << c;
    EXPECT_LT(KsDistance(z[c], [&](double x) { return boost::math::cdf(normal, x); }), KsCritical(z[c].size())) << c;
  }
  // The variances of the cells are those of their own flights: the high cells are ~16 times the low.
  EXPECT_GT(fit.variances[2] + fit.variances[3], 4.0 * (fit.variances[0] + fit.variances[1]));
}

TEST(PilotBootstrap, ADrawIsAPureFunctionOfItsKey) {
  const PilotData p = Pilot(3, 2, [](int) { return 1.0; }, 1);
  const PilotFit fit = FitPilot(p, 0, "auto");
  const TruthDraw a = DrawPilotTruth(fit, 5, 0, 3), b = DrawPilotTruth(fit, 5, 0, 3), c = DrawPilotTruth(fit, 5, 0, 4);
  EXPECT_EQ(a.means, b.means);
  EXPECT_EQ(a.variances, b.variances);
  EXPECT_NE(a.means, c.means);
}

TEST(PilotBootstrap, TooFewFlightsAreOneSentenceNamingThePilot) {
  PilotData p = Pilot(2, 1, [](int) { return 1.0; }, 1);
  p.cells.pop_back();
  p.values[0].pop_back();
  p.minutes.pop_back();
  try {
    FitPilot(p, 0, "auto");
    FAIL() << "three flights of a 2^2 fitted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("test pilot: the pilot's 3 flights in 3 of the 4 cells are too few"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace vodoe::doe
