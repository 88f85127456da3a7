// The Freedman–Lane permutation test of the Type III sources: with one term and every
// permutation it is the exact randomisation test, equal to scipy.stats.permutation_test's
// enumeration (tests/peers/permutation_scipy.py wrote tests/fixtures/permutation/); nuisance
// effects of the other terms do not change a term's test; its size on exchangeable data is α.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "estimation/linear_model/anova.h"
#include "estimation/linear_model/permutation_anova.h"
#include "peer_csv.h"
#include "factorial_2k.h"

namespace vodoe::estimation {
namespace {

constexpr double kExactTolerance = 1e-12;

bool Quick() { return std::getenv("VODOE_TEST_QUICK") != nullptr; }

// Every permutation of 0 … n−1 but the identity, one per column.
Eigen::MatrixXi AllButIdentity(int n) {
  std::vector<int> p(static_cast<std::size_t>(n));
  std::iota(p.begin(), p.end(), 0);
  std::vector<std::vector<int>> all;
  while (std::next_permutation(p.begin(), p.end())) all.push_back(p);  // starts after the identity
  Eigen::MatrixXi m(n, static_cast<Eigen::Index>(all.size()));
  for (std::size_t b = 0; b < all.size(); ++b) {
    for (int i = 0; i < n; ++i) m(i, static_cast<Eigen::Index>(b)) = all[b][static_cast<std::size_t>(i)];
  }
  return m;
}

Eigen::MatrixXi RandomPermutations(int n, int count, std::mt19937_64& rng) {
  Eigen::MatrixXi m(n, count);
  std::vector<int> p(static_cast<std::size_t>(n));
  for (int b = 0; b < count; ++b) {
    std::iota(p.begin(), p.end(), 0);
    std::shuffle(p.begin(), p.end(), rng);
    for (int i = 0; i < n; ++i) m(i, b) = p[static_cast<std::size_t>(i)];
  }
  return m;
}

using testing::Factorial2k;

TEST(PermutationAnova, OneWayWithEveryPermutationIsScipysExactTest) {
  const peer::CsvTable rows = peer::ReadFixtureCsv("permutation/oneway.csv");
  for (int id = 1; id <= 3; ++id) {
    std::vector<std::string> groups;
    std::vector<double> values;
    for (const auto& r : rows.rows) {
      if (std::stoi(r[0]) != id) continue;
      groups.push_back(r[1]);
      values.push_back(std::stod(r[2]));
    }
    FactorialData data;
    data.AddQualitative("group", groups);
    const AnovaModel model(data, ModelTerms::MainEffects(1));
    const PermutationAnova test(model);
    const Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
    const PermutationResult r = test.Test(y, AllButIdentity(static_cast<int>(values.size())));
    const peer::CsvTable exact = peer::ReadFixtureCsv("permutation/exact_" + std::to_string(id) + ".csv");
    EXPECT_NEAR(r.f[0], exact.Numbers("F")[0], kExactTolerance * exact.Numbers("F")[0]) << "case " << id;
    EXPECT_NEAR(r.p[0], exact.Numbers("p")[0], kExactTolerance) << "case " << id;
  }
}

TEST(PermutationAnova, OtherTermsEffectsDoNotChangeATermsTest) {
  const FactorialData data = Factorial2k(3, 2);
  const AnovaModel model(data, ModelTerms::TwoWay(3));
  const PermutationAnova test(model);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  Eigen::VectorXd y(model.Runs());
  for (Eigen::Index i = 0; i < y.size(); ++i) y[i] = normal(rng);
  const Eigen::MatrixXi perms = RandomPermutations(static_cast<int>(y.size()), 499, rng);
  const PermutationResult before = test.Test(y, perms);
  // Add large effects of every term but A (term 0): A's reduced-model residuals are unchanged.
  const DesignMatrix& dm = model.Design();
  Eigen::VectorXd shifted = y + 5.0 * dm.matrix.rightCols(dm.matrix.cols() - dm.term_start[1]).rowwise().sum();
  shifted.array() += 40.0;
  const PermutationResult after = test.Test(shifted, perms);
  EXPECT_NEAR(after.f[0], before.f[0], 1e-9 * before.f[0]);
  EXPECT_DOUBLE_EQ(after.p[0], before.p[0]);
  EXPECT_LT(after.p[1], before.p[1] + 1e-12);  // B's own effect is now large
}

TEST(PermutationAnova, SizeIsAlphaOnExchangeableErrors) {
  // 2^4, one replicate, the 2-way model (5 error df), skewed errors (centred exponentials): the
  // test's rejection rate at α = 0.05 over every term and data set is within Monte Carlo error.
  const int sets = Quick() ? 120 : 400, permutations = 199;
  const AnovaModel model(Factorial2k(4, 1), ModelTerms::TwoWay(4));
  const PermutationAnova test(model);
  std::mt19937_64 rng(20261223);
  std::exponential_distribution<double> exponential(1.0);
  int rejected = 0, tests = 0;
  for (int s = 0; s < sets; ++s) {
    Eigen::VectorXd y(model.Runs());
    for (Eigen::Index i = 0; i < y.size(); ++i) y[i] = exponential(rng) - 1.0;
    const PermutationResult r = test.Test(y, RandomPermutations(16, permutations, rng));
    for (double p : r.p) {
      ++tests;
      rejected += p <= 0.05 ? 1 : 0;
    }
  }
  const double rate = static_cast<double>(rejected) / tests;
  // 11 terms per set are positively correlated through the shared error: a bound of 4 binomial
  // SEs of the sets alone (not the tests) covers that.
  const double se = std::sqrt(0.05 * 0.95 / sets);
  EXPECT_NEAR(rate, 0.05, 4.0 * se) << rejected << " of " << tests;
}

TEST(PermutationAnova, TheSmallestPValueIsOneOverBPlusOne) {
  const AnovaModel model(Factorial2k(3, 2), ModelTerms::MainEffects(3));
  const PermutationAnova test(model);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  Eigen::VectorXd y = 100.0 * model.Design().matrix.col(1);
  for (Eigen::Index i = 0; i < y.size(); ++i) y[i] += normal(rng);
  const PermutationResult r = test.Test(y, RandomPermutations(16, 99, rng));
  EXPECT_DOUBLE_EQ(r.p[0], 1.0 / 100.0);
  EXPECT_EQ(r.permutations, 99);
}

TEST(PermutationAnova, RefusesOtherSumsOfSquaresAndBadPermutations) {
  const AnovaModel type1(Factorial2k(2, 2), ModelTerms::MainEffects(2), {.type = SumOfSquares::kTypeI});
  EXPECT_THROW(PermutationAnova{type1}, std::invalid_argument);
  const AnovaModel model(Factorial2k(2, 2), ModelTerms::MainEffects(2));
  const PermutationAnova test(model);
  Eigen::MatrixXi bad = Eigen::MatrixXi::Zero(8, 1);
  try {
    test.Test(Eigen::VectorXd::LinSpaced(8, 0.0, 1.0), bad);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not a permutation"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vodoe::estimation
