// The analytic power of unequal allocations (doe/allocation_power.h): exact where the theory is
// exact (equal variances: the noncentral F of the engine's own Type III sums of squares, which
// tests/estimation checks against car::Anova on unbalanced data; on three-level factors also R's
// car::Anova and pf of tests/peers/allocation_power_r.R), the doubly noncentral F against sampled
// chi-squares, and the Satterthwaite and Patnaik approximations against Monte Carlo F tests of the
// ANOVA engine on heteroscedastic, unbalanced data with lack of fit (2^3, 3×2, 3×2×2).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <sstream>

#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/non_central_f.hpp>

#include "doe/allocation_power.h"
#include "doe/power_study.h"
#include "estimation/linear_model/anova.h"

namespace vodoe::doe {
namespace {

// Monte Carlo tolerance: 4 standard errors of a rate plus what the approximation may be off by.
constexpr double kApproximationSlack = 0.015;

std::vector<std::vector<int>> Cells(int k) {
  std::vector<std::vector<int>> cells;
  for (int c = 0; c < (1 << k); ++c) {
    std::vector<int> l;
    for (int f = 0; f < k; ++f) l.push_back((c >> f) & 1);
    cells.push_back(l);
  }
  return cells;
}

// The cells of a general factorial with `levels` levels per factor, the first factor varying fastest
// (R's expand.grid order).
std::vector<std::vector<int>> GeneralCells(const std::vector<int>& levels) {
  std::vector<std::vector<int>> cells(1, std::vector<int>{});
  for (int l : levels) {
    std::vector<std::vector<int>> next;
    for (int v = 0; v < l; ++v) {
      for (const auto& c : cells) {
        next.push_back(c);
        next.back().push_back(v);
      }
    }
    cells = next;  // each new factor varies slowest
  }
  return cells;
}

// The engine's model of the runs of `counts` (cell order), factors A, B, C, ….
estimation::AnovaModel EngineModel(const std::vector<std::vector<int>>& cells, const std::vector<int>& counts,
                                   const estimation::ModelTerms& terms, std::vector<std::size_t>& cell_of_run) {
  const std::size_t k = cells.front().size();
  std::vector<std::vector<std::string>> labels(k);
  cell_of_run.clear();
  for (std::size_t c = 0; c < cells.size(); ++c) {
    for (int n = 0; n < counts[c]; ++n) {
      cell_of_run.push_back(c);
      for (std::size_t f = 0; f < k; ++f) labels[f].push_back("L" + std::to_string(cells[c][f]));
    }
  }
  estimation::FactorialData data;
  for (std::size_t f = 0; f < k; ++f) data.AddQualitative(std::string(1, static_cast<char>('A' + f)), labels[f]);
  return estimation::AnovaModel(data, terms);
}

// The engine's F tests over `campaigns` simulated campaigns of normal runs (cell means and
// variances per cell): per term the rejection rate at α = 0.05, its standard error (floored at
// that of a rate of 0.1, so that 4 SE stays a useful tolerance near 0 and 1), and for contrast the
// homoscedastic noncentral F with the mean error variance and no lack of fit.
struct MonteCarloFTests {
  std::vector<double> rate, se, naive;
};

MonteCarloFTests SimulateFTests(const estimation::AnovaModel& engine, const std::vector<std::size_t>& cell_of_run,
                                const std::vector<double>& means, const std::vector<double>& variances, int campaigns,
                                std::mt19937_64& rng) {
  std::normal_distribution<double> z;
  const auto runs = static_cast<Eigen::Index>(cell_of_run.size());
  Eigen::MatrixXd y(runs, campaigns);
  for (int j = 0; j < campaigns; ++j) {
    for (Eigen::Index i = 0; i < runs; ++i) {
      const std::size_t c = cell_of_run[static_cast<std::size_t>(i)];
      y(i, j) = means[c] + std::sqrt(variances[c]) * z(rng);
    }
  }
  estimation::AnovaBatch batch;
  engine.AnalyzeMany(y, batch, true);
  Eigen::VectorXd mu(runs);
  double mean_variance = 0.0;
  for (Eigen::Index i = 0; i < runs; ++i) {
    mu[i] = means[cell_of_run[static_cast<std::size_t>(i)]];
    mean_variance += variances[cell_of_run[static_cast<std::size_t>(i)]] / static_cast<double>(runs);
  }
  const estimation::AnovaTable exact = engine.Analyze(mu);
  MonteCarloFTests out;
  for (std::size_t t = 0; t < engine.TermNames().size(); ++t) {
    int rejected = 0;
    for (int j = 0; j < campaigns; ++j) rejected += batch.p(static_cast<Eigen::Index>(t), j) < 0.05 ? 1 : 0;
    const double mc = static_cast<double>(rejected) / campaigns;
    out.rate.push_back(mc);
    out.se.push_back(std::sqrt(std::max(mc * (1.0 - mc), 0.01) / campaigns));
    out.naive.push_back(NoncentralFPower(engine.TermDf()[static_cast<Eigen::Index>(t)], engine.ErrorDf(),
                                         exact.sources[t].ss / mean_variance, 0.05));
  }
  return out;
}

TEST(AllocationPower, EqualVariancesGiveTheNoncentralFOfTheEnginesTypeIIISums) {
  const auto cells = Cells(3);
  const std::vector<int> counts = {1, 3, 2, 5, 2, 1, 4, 2};  // unbalanced
  const std::vector<double> means = {1.0, 1.4, 0.7, 1.9, 1.2, 1.5, 0.8, 2.4};
  const double sigma2 = 0.3;
  const estimation::ModelTerms terms = estimation::ModelTerms::Full(3);
  std::vector<std::size_t> cell_of_run;
  const estimation::AnovaModel engine = EngineModel(cells, counts, terms, cell_of_run);
  Eigen::VectorXd mu(static_cast<Eigen::Index>(cell_of_run.size()));
  for (std::size_t i = 0; i < cell_of_run.size(); ++i) mu[static_cast<Eigen::Index>(i)] = means[cell_of_run[i]];
  const estimation::AnovaTable table = engine.Analyze(mu);
  const auto power = AllocationPower({.levels = cells, .counts = counts, .terms = terms, .means = means,
                                      .variances = std::vector<double>(8, sigma2), .pilot_counts = {}, .alpha = 0.05});
  ASSERT_EQ(power.size(), terms.Size());
  for (std::size_t t = 0; t < terms.Size(); ++t) {
    const double lambda = table.sources[t].ss / sigma2;
    EXPECT_NEAR(power[t].lambda, lambda, 1e-9 * (1.0 + lambda)) << table.sources[t].name;
    EXPECT_NEAR(power[t].lambda_error, 0.0, 1e-9);  // the full model fits any cell means
    EXPECT_DOUBLE_EQ(power[t].error_df, engine.ErrorDf());
    EXPECT_NEAR(power[t].effective_error_df, engine.ErrorDf(), 1e-9);
    EXPECT_NEAR(power[t].power, NoncentralFPower(1.0, engine.ErrorDf(), lambda, 0.05), 1e-9) << table.sources[t].name;
  }
}

TEST(AllocationPower, LackOfFitIsTheEnginesErrorSumOfSquaresOfTheMeans) {
  const auto cells = Cells(3);
  const std::vector<int> counts = {2, 2, 3, 2, 2, 4, 2, 2};
  std::vector<double> means(8);
  for (std::size_t c = 0; c < 8; ++c) means[c] = 1.0 + 0.3 * cells[c][0] + 0.4 * (cells[c][0] ^ cells[c][1] ^ cells[c][2]);
  const estimation::ModelTerms terms = estimation::ModelTerms::TwoWay(3);
  std::vector<std::size_t> cell_of_run;
  const estimation::AnovaModel engine = EngineModel(cells, counts, terms, cell_of_run);
  Eigen::VectorXd mu(static_cast<Eigen::Index>(cell_of_run.size()));
  for (std::size_t i = 0; i < cell_of_run.size(); ++i) mu[static_cast<Eigen::Index>(i)] = means[cell_of_run[i]];
  const double sse = engine.Analyze(mu).error.ss;
  ASSERT_GT(sse, 0.1);
  const auto power = AllocationPower({.levels = cells, .counts = counts, .terms = terms, .means = means,
                                      .variances = std::vector<double>(8, 0.5), .pilot_counts = {}, .alpha = 0.05});
  EXPECT_NEAR(power[0].lambda_error, sse / 0.5, 1e-9);
  // Lack of fit inflates the error mean square: less power than the noncentral F without it.
  EXPECT_LT(power[0].power, NoncentralFPower(1.0, engine.ErrorDf(), power[0].lambda, 0.05) - 0.01);
}

TEST(DoublyNoncentralF, TailMatchesSampledChiSquares) {
  // F'' = (χ'²(1, λ1)/1) / (χ'²(ν2, λ2)/ν2) sampled from normals: P(F'' > c).
  const double lambda1 = 6.0, lambda2 = 4.0, c = 3.2;
  const int nu2 = 9, samples = 400000;
  std::mt19937_64 rng(20261223);
  std::normal_distribution<double> z;
  int above = 0;
  for (int i = 0; i < samples; ++i) {
    const double x1 = std::pow(z(rng) + std::sqrt(lambda1), 2.0);
    double x2 = std::pow(z(rng) + std::sqrt(lambda2), 2.0);  // the whole λ2 on one coordinate
    for (int j = 1; j < nu2; ++j) x2 += std::pow(z(rng), 2.0);
    above += x1 / (x2 / nu2) > c ? 1 : 0;
  }
  const double mc = static_cast<double>(above) / samples, se = std::sqrt(mc * (1.0 - mc) / samples);
  EXPECT_NEAR(DoublyNoncentralFUpperTail(c, 1.0, nu2, lambda1, lambda2), mc, 4.0 * se);
  // Without λ2 the tail is Boost's noncentral F.
  const boost::math::non_central_f_distribution<double> f(1.0, nu2, lambda1);
  EXPECT_NEAR(DoublyNoncentralFUpperTail(c, 1.0, nu2, lambda1, 0.0), boost::math::cdf(boost::math::complement(f, c)), 1e-12);
}

// The approximation on data where it is an approximation: unequal variances (9× in the cells at
// B high), unequal counts that follow them (6 at B high, 2 at B low, one more at A high) and a
// three-factor interaction the 2way model leaves in its error term. The engine's F tests over
// simulated campaigns decide.
TEST(AllocationPower, SatterthwaiteApproximationMatchesMonteCarloFTests) {
  const auto cells = Cells(3);
  std::vector<int> counts(8);
  std::vector<double> means(8), variances(8);
  for (std::size_t c = 0; c < 8; ++c) {
    counts[c] = (cells[c][1] ? 6 : 2) + cells[c][0];
    variances[c] = cells[c][1] ? 9.0 : 1.0;
    means[c] = 1.1 * cells[c][0] + 1.4 * cells[c][1] + 0.5 * (cells[c][0] ^ cells[c][1] ^ cells[c][2]);
  }
  const estimation::ModelTerms terms = estimation::ModelTerms::TwoWay(3);
  std::vector<std::size_t> cell_of_run;
  const estimation::AnovaModel engine = EngineModel(cells, counts, terms, cell_of_run);
  const auto power = AllocationPower({.levels = cells, .counts = counts, .terms = terms, .means = means,
                                      .variances = variances, .pilot_counts = {}, .alpha = 0.05});
  const int campaigns = std::getenv("VODOE_TEST_QUICK") ? 2000 : 8000;
  std::mt19937_64 rng(7);
  // The homoscedastic noncentral F must be off somewhere, or this case would not test the approximation.
  const MonteCarloFTests mc = SimulateFTests(engine, cell_of_run, means, variances, campaigns, rng);
  double naive_worst = 0.0;
  for (std::size_t t = 0; t < terms.Size(); ++t) {
    naive_worst = std::max(naive_worst, std::abs(mc.naive[t] - mc.rate[t]) - 4.0 * mc.se[t]);
    std::cout << engine.TermNames()[t] << ": Monte Carlo " << mc.rate[t] << " ± " << mc.se[t] << ", approximation "
              << power[t].power << ", homoscedastic noncentral F " << mc.naive[t] << "\n";
    EXPECT_NEAR(power[t].power, mc.rate[t], 4.0 * mc.se[t] + kApproximationSlack) << engine.TermNames()[t] << " MC " << mc.rate[t];
  }
  EXPECT_GT(naive_worst, kApproximationSlack) << "the homoscedastic form is as good here: the case tests nothing";
}

TEST(AllocationPower, PilotMeansAreDebiasedAndAliasedCellsAreRefused) {
  const auto cells = Cells(3);
  const std::vector<double> flat(8, 1.0), variances(8, 2.0);
  // Equal pilot means: the debiased noncentrality is 0 and the power alpha.
  const auto p = AllocationPower({.levels = cells, .counts = std::vector<int>(8, 2), .terms = estimation::ModelTerms::MainEffects(3),
                                  .means = flat, .variances = variances, .pilot_counts = std::vector<int>(8, 10), .alpha = 0.05});
  EXPECT_NEAR(p[0].power, 0.05, 1e-9);
  // A half fraction (C = AB) cannot estimate the 2way model.
  EXPECT_FALSE(AllocationEstimable(cells, std::vector<int>{0, 2, 2, 0, 2, 0, 0, 2}, estimation::ModelTerms::TwoWay(3)));
  EXPECT_TRUE(AllocationEstimable(cells, std::vector<int>{0, 2, 2, 0, 2, 0, 0, 2}, estimation::ModelTerms::MainEffects(3)));
}

std::vector<double> Numbers(const std::string& text) {
  std::istringstream in(text);
  std::vector<double> out;
  for (double v; in >> v;) out.push_back(v);
  return out;
}

// R's car::Anova Type III sums of the cell means and pf's noncentral F (tests/peers/allocation_power_r.R)
// on unbalanced 3×2 and 3×2×2 designs with equal variances: the two- and one-df terms alike.
TEST(AllocationPower, GeneralFactorialsMatchRsNoncentralFOnEqualVariances) {
  std::ifstream in = testing::OpenForReading(testing::Fixture("allocation_power/r_noncentral_f.csv"));
  std::string line;
  std::getline(in, line);
  int checked = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) f.push_back(cell);
    ASSERT_EQ(f.size(), 10U) << line;
    std::vector<int> levels;
    std::stringstream dims(f[1]);
    for (std::string d; std::getline(dims, d, 'x');) levels.push_back(std::stoi(d));
    const auto cells = GeneralCells(levels);
    std::vector<int> counts;
    for (double c : Numbers(f[2])) counts.push_back(static_cast<int>(c));
    const std::vector<double> means = Numbers(f[3]);
    const double sigma2 = std::stod(f[4]);
    std::vector<std::string> names;
    for (std::size_t k = 0; k < levels.size(); ++k) names.emplace_back(1, static_cast<char>('A' + k));
    const estimation::ModelTerms terms = estimation::ModelTerms::Full(levels.size());
    const auto power = AllocationPower({.levels = cells, .counts = counts, .terms = terms, .means = means,
                                        .variances = std::vector<double>(cells.size(), sigma2), .pilot_counts = {}, .alpha = 0.05});
    std::size_t t = 0;
    while (t < terms.Size() && terms.Name(t, names) != f[5]) ++t;
    ASSERT_LT(t, terms.Size()) << f[5];
    EXPECT_DOUBLE_EQ(power[t].df, std::stod(f[6])) << line;
    EXPECT_DOUBLE_EQ(power[t].error_df, std::stod(f[7])) << line;
    EXPECT_NEAR(power[t].effective_df, power[t].df, 1e-9) << line;
    EXPECT_NEAR(power[t].lambda, std::stod(f[8]), 1e-9 * (1.0 + std::stod(f[8]))) << line;
    EXPECT_NEAR(power[t].power, std::stod(f[9]), 1e-9) << line;
    ++checked;
  }
  EXPECT_EQ(checked, 3 + 3 + 7);
}

// The engine's Type III on three-level factors, with lack of fit: λ₁ is the engine's SS of the
// means over σ², λ₂ its error SS over σ², and the power the doubly noncentral F of (df_t, df_E).
TEST(AllocationPower, GeneralFactorialLackOfFitIsTheEnginesErrorSumOfSquares) {
  const auto cells = GeneralCells({3, 2, 2});
  const std::vector<int> counts = {2, 3, 2, 2, 4, 2, 3, 2, 2, 2, 3, 2};
  std::vector<double> means(cells.size());
  for (std::size_t c = 0; c < cells.size(); ++c) {
    means[c] = 0.4 * (cells[c][0] == 1) + 0.3 * cells[c][1] + 0.5 * ((cells[c][0] == 2) * cells[c][1] * cells[c][2]);
  }
  const estimation::ModelTerms terms = estimation::ModelTerms::TwoWay(3);
  std::vector<std::size_t> cell_of_run;
  const estimation::AnovaModel engine = EngineModel(cells, counts, terms, cell_of_run);
  Eigen::VectorXd mu(static_cast<Eigen::Index>(cell_of_run.size()));
  for (std::size_t i = 0; i < cell_of_run.size(); ++i) mu[static_cast<Eigen::Index>(i)] = means[cell_of_run[i]];
  const estimation::AnovaTable table = engine.Analyze(mu);
  const double sigma2 = 0.2;
  ASSERT_GT(table.error.ss, 0.05);
  const auto power = AllocationPower({.levels = cells, .counts = counts, .terms = terms, .means = means,
                                      .variances = std::vector<double>(cells.size(), sigma2), .pilot_counts = {}, .alpha = 0.05});
  for (std::size_t t = 0; t < terms.Size(); ++t) {
    EXPECT_DOUBLE_EQ(power[t].df, engine.TermDf()[static_cast<Eigen::Index>(t)]) << table.sources[t].name;
    EXPECT_NEAR(power[t].lambda, table.sources[t].ss / sigma2, 1e-9 * (1.0 + power[t].lambda)) << table.sources[t].name;
    EXPECT_NEAR(power[t].lambda_error, table.error.ss / sigma2, 1e-9);
    const double critical = boost::math::quantile(boost::math::complement(
        boost::math::fisher_f_distribution<double>(power[t].df, engine.ErrorDf()), 0.05));
    EXPECT_NEAR(power[t].power,
                DoublyNoncentralFUpperTail(critical, power[t].df, engine.ErrorDf(), power[t].lambda, power[t].lambda_error), 1e-9);
  }
}

// A mean that differs only at the middle level of a three-level factor: the two-level design of
// the extreme levels sees nothing (power α), the three-level one does.
TEST(AllocationPower, AMiddleLevelEffectIsInvisibleToTheExtremeLevels) {
  const estimation::ModelTerms terms = estimation::ModelTerms::MainEffects(2);
  const auto two = GeneralCells({2, 2}), three = GeneralCells({3, 2});
  std::vector<double> m2(two.size(), 1.0), m3(three.size(), 1.0);
  for (std::size_t c = 0; c < three.size(); ++c) m3[c] += three[c][0] == 1 ? 0.8 : 0.0;
  const auto p2 = AllocationPower({.levels = two, .counts = std::vector<int>(4, 3), .terms = terms, .means = m2,
                                   .variances = std::vector<double>(4, 0.2), .pilot_counts = {}, .alpha = 0.05});
  const auto p3 = AllocationPower({.levels = three, .counts = std::vector<int>(6, 3), .terms = terms, .means = m3,
                                   .variances = std::vector<double>(6, 0.2), .pilot_counts = {}, .alpha = 0.05});
  EXPECT_NEAR(p2[0].power, 0.05, 1e-12);
  EXPECT_GT(p3[0].power, 0.8);
  EXPECT_DOUBLE_EQ(p3[0].df, 2.0);
}

struct MonteCarloCase {
  std::string name;
  std::vector<int> levels;
  estimation::ModelTerms terms;
  std::vector<int> counts;
  std::vector<double> means, variances;
};

// Unequal variances (up to 8×) with counts that do not follow them, unbalanced, and (3×2×2 2way)
// lack of fit: the Patnaik numerator for the two-df terms and the Satterthwaite denominator
// against the engine's F tests over simulated campaigns.
TEST(AllocationPower, PatnaikApproximationMatchesMonteCarloFTestsOnThreeLevelFactors) {
  std::vector<MonteCarloCase> cases;
  {
    MonteCarloCase c{"3x2 full", {3, 2}, estimation::ModelTerms::Full(2), {3, 5, 2, 2, 6, 4}, {}, {}};
    const auto cells = GeneralCells(c.levels);
    for (const auto& l : cells) {
      c.means.push_back(0.9 * (l[0] == 1) + 0.6 * l[1] + 0.8 * (l[0] == 2) * l[1]);
      c.variances.push_back(l[0] == 2 ? 4.0 : (l[1] ? 1.5 : 0.5));
    }
    cases.push_back(c);
  }
  {
    MonteCarloCase c{"3x2 main", {3, 2}, estimation::ModelTerms::MainEffects(2), {6, 2, 2, 5, 3, 3}, {}, {}};
    for (const auto& l : GeneralCells(c.levels)) {
      c.means.push_back(-0.7 * (l[0] == 0) + 0.5 * (l[0] == 2) + 0.4 * l[1] + 0.5 * (l[0] == 1) * l[1]);
      c.variances.push_back(l[0] == 0 ? 0.5 : 4.0);
    }
    cases.push_back(c);
  }
  {
    MonteCarloCase c{"3x2x2 2way", {3, 2, 2}, estimation::ModelTerms::TwoWay(3), {2, 4, 3, 3, 2, 5, 4, 2, 2, 3, 5, 2}, {}, {}};
    for (const auto& l : GeneralCells(c.levels)) {
      c.means.push_back(0.8 * (l[0] == 1) + 0.5 * l[1] + 0.6 * (l[0] == 2) * l[2] + 0.5 * (l[0] == 1) * l[1] * l[2]);
      c.variances.push_back(l[2] ? 3.0 : 0.6 + 0.4 * l[0]);
    }
    cases.push_back(c);
  }
  const int campaigns = std::getenv("VODOE_TEST_QUICK") ? 2000 : 8000;
  std::mt19937_64 rng(20261224);
  int multi_df_terms = 0;
  double nu_moved = 0.0, naive_worst = 0.0;
  for (const MonteCarloCase& c : cases) {
    const auto cells = GeneralCells(c.levels);
    std::vector<std::size_t> cell_of_run;
    const estimation::AnovaModel engine = EngineModel(cells, c.counts, c.terms, cell_of_run);
    const auto power = AllocationPower({.levels = cells, .counts = c.counts, .terms = c.terms, .means = c.means,
                                        .variances = c.variances, .pilot_counts = {}, .alpha = 0.05});
    const MonteCarloFTests mc = SimulateFTests(engine, cell_of_run, c.means, c.variances, campaigns, rng);
    for (std::size_t t = 0; t < c.terms.Size(); ++t) {
      std::cout << c.name << " " << engine.TermNames()[t] << " (df " << power[t].df << ", ν₁ " << power[t].effective_df
                << "): Monte Carlo " << mc.rate[t] << " ± " << mc.se[t] << ", approximation " << power[t].power << "\n";
      EXPECT_NEAR(power[t].power, mc.rate[t], 4.0 * mc.se[t] + kApproximationSlack) << c.name << " " << engine.TermNames()[t];
      if (power[t].df > 1.0) {
        ++multi_df_terms;
        nu_moved = std::max(nu_moved, std::abs(power[t].effective_df - power[t].df));
      }
      naive_worst = std::max(naive_worst, std::abs(mc.naive[t] - mc.rate[t]) - 4.0 * mc.se[t]);
    }
  }
  EXPECT_GE(multi_df_terms, 5);
  // The cases are ones the equal-variance forms get wrong: ν₁ moves off df_t, and the homoscedastic
  // noncentral F with the mean variance and no lack of fit misses the Monte Carlo somewhere.
  EXPECT_GT(nu_moved, 0.2);
  EXPECT_GT(naive_worst, kApproximationSlack) << "the homoscedastic form is as good here: the cases test nothing";
}

}  // namespace
}  // namespace vodoe::doe
