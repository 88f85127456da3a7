// The wild restricted bootstrap of the HC Wald test, against known truths: on heteroscedastic
// factorial data (the error spread 20x larger at one level of A, as the thesis' N along TAV) its
// type-I error is within Monte Carlo error of α at r = 3, and where the F test's is far above α
// (unequal replicates, the spread in the cells with fewer runs); with the 5 error df of a 2^4 at
// r = 1 under the 2-way model it is liberal even on homoscedastic normal errors, where F holds
// (the limit README "Tests for responses at their bound" reports); it has power on a real effect,
// and a term's test does not see the other terms' effects.
#include <cmath>
#include <cstdlib>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "estimation/linear_model/anova.h"
#include "estimation/linear_model/wild_bootstrap_anova.h"
#include "factorial_2k.h"

namespace vodoe::estimation {
namespace {

bool Quick() { return std::getenv("VODOE_TEST_QUICK") != nullptr; }

using testing::Factorial2k;

Eigen::MatrixXd Rademacher(Eigen::Index runs, int draws, std::mt19937_64& rng) {
  Eigen::MatrixXd v(runs, draws);
  for (Eigen::Index b = 0; b < v.cols(); ++b) {
    for (Eigen::Index i = 0; i < v.rows(); ++i) v(i, b) = (rng() >> 63) != 0 ? 1.0 : -1.0;
  }
  return v;
}

// Rejections at α = 0.05 of the terms that involve factor A, pooled over data sets whose every
// term is null and whose error SD is `spread` in the runs where A's effect column is +1, 1 elsewhere.
struct Rates {
  int f = 0, wild = 0, tests = 0, sets = 0;
  double F() const { return static_cast<double>(f) / tests; }
  double Wild() const { return static_cast<double>(wild) / tests; }
};
Rates NullRates(const FactorialData& data, const ModelTerms& terms, double spread, int sets, std::uint64_t seed) {
  const AnovaModel model(data, terms);
  const WildBootstrapAnova wild(model.Design(), HcType::kHC3);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  const Eigen::VectorXd a = model.Design().matrix.col(1);
  Rates out;
  out.sets = sets;
  AnovaBatch batch;
  for (int s = 0; s < sets; ++s) {
    Eigen::VectorXd y(model.Runs());
    for (Eigen::Index i = 0; i < y.size(); ++i) y[i] = (a[i] > 0.0 ? spread : 1.0) * normal(rng);
    model.AnalyzeMany(y, batch);
    const WildBootstrapResult r = wild.Test(y, [&](std::size_t) { return Rademacher(y.size(), 199, rng); });
    for (std::size_t t = 0; t < r.p.size(); ++t) {
      if (model.TermNames()[t].find('A') == std::string::npos) continue;
      ++out.tests;
      out.f += batch.p(static_cast<Eigen::Index>(t), 0) < 0.05 ? 1 : 0;
      out.wild += r.p[t] < 0.05 ? 1 : 0;
    }
  }
  std::printf("[ type-I ] F %d, wild %d of %d tests (%d sets)\n", out.f, out.wild, out.tests, sets);
  return out;
}

// Three binomial SEs of the rate over the data sets: the pooled terms of one set share its errors,
// so the sets, not the tests, are the independent draws.
double Tolerance(int sets) { return 3.0 * std::sqrt(0.05 * 0.95 / sets); }

TEST(WildBootstrapAnova, HoldsAlphaOnHeteroscedasticDataAtThreeReplicates) {
  const int sets = Quick() ? 100 : 400;
  const Rates r = NullRates(Factorial2k(4, 3), ModelTerms::TwoWay(4), 20.0, sets, 11);
  EXPECT_NEAR(r.Wild(), 0.05, Tolerance(sets));
}

TEST(WildBootstrapAnova, HoldsAlphaWhereTheFTestIsLiberal) {
  // 2^3, main effects; 2 runs in each cell at A's first level (SD 20), 8 in the others (SD 1): the
  // pooled MS_E is the quiet cells', the contrast's variance the noisy ones' (Behrens–Fisher).
  // Measured over 400 sets: F 0.39, wild 0.065.
  FactorialData data;
  std::vector<std::string> labels[3];
  for (int c = 0; c < 8; ++c) {
    for (int r = 0; r < ((c & 1) ? 8 : 2); ++r) {
      for (int f = 0; f < 3; ++f) labels[f].push_back((c >> f) & 1 ? "2" : "1");
    }
  }
  for (int f = 0; f < 3; ++f) data.AddQualitative(std::string(1, static_cast<char>('A' + f)), labels[f]);
  const int sets = Quick() ? 150 : 400;
  const Rates r = NullRates(data, ModelTerms::MainEffects(3), 20.0, sets, 12);
  EXPECT_GT(r.F(), 0.05 + Tolerance(sets));
  EXPECT_NEAR(r.Wild(), 0.05, Tolerance(sets));
}

TEST(WildBootstrapAnova, IsLiberalWithTheFiveErrorDfOfTheThesisTwoWayModel) {
  // 2^4 at r = 1, the 2-way model: 11 coefficients, 16 runs. Homoscedastic normal errors, where the
  // F test is exact: the wild bootstrap rejects above α (measured 0.094 against F's 0.055 over 1 000
  // sets; 0.088 against 0.049 over these 400): the bootstrap's errors f(ũ_i)v*_i carry the 6 df of the restricted residuals only, so its
  // W* is a ratio of forms in a few dominant |f_i| and lacks the tail the true W has.
  const int sets = Quick() ? 150 : 400;
  const Rates r = NullRates(Factorial2k(4, 1), ModelTerms::TwoWay(4), 1.0, sets, 13);
  EXPECT_NEAR(r.F(), 0.05, Tolerance(sets));
  EXPECT_GT(r.Wild(), 0.05 + Tolerance(sets) / 3.0);
}

TEST(WildBootstrapAnova, HasPowerOnARealEffect) {
  const AnovaModel model(Factorial2k(4, 3), ModelTerms::TwoWay(4));
  const WildBootstrapAnova wild(model.Design(), HcType::kHC2);
  std::mt19937_64 rng(14);
  std::normal_distribution<double> normal;
  const Eigen::VectorXd b = model.Design().matrix.col(2);  // B's effect column
  int rejected = 0;
  const int sets = 40;
  for (int s = 0; s < sets; ++s) {
    Eigen::VectorXd y = 0.8 * b;
    for (Eigen::Index i = 0; i < y.size(); ++i) y[i] += normal(rng);
    rejected += wild.Test(y, [&](std::size_t) { return Rademacher(y.size(), 99, rng); }).p[1] < 0.05 ? 1 : 0;
  }
  // A standardised effect of 0.8 per level with 48 runs: the F test's power is above 0.999.
  EXPECT_GE(rejected, sets - 2);
}

TEST(WildBootstrapAnova, OtherTermsEffectsDoNotChangeATermsTest) {
  const AnovaModel model(Factorial2k(3, 2), ModelTerms::TwoWay(3));
  const WildBootstrapAnova wild(model.Design(), HcType::kHC3);
  std::mt19937_64 rng(15);
  std::normal_distribution<double> normal;
  Eigen::VectorXd y(model.Runs());
  for (Eigen::Index i = 0; i < y.size(); ++i) y[i] = normal(rng);
  const Eigen::MatrixXd v = Rademacher(y.size(), 199, rng);
  const auto same = [&](std::size_t) { return v; };
  const WildBootstrapResult before = wild.Test(y, same);
  const DesignMatrix& dm = model.Design();
  Eigen::VectorXd shifted = y + 5.0 * dm.matrix.rightCols(dm.matrix.cols() - dm.term_start[1]).rowwise().sum();
  shifted.array() += 40.0;
  const WildBootstrapResult after = wild.Test(shifted, same);
  EXPECT_NEAR(after.w[0], before.w[0], 1e-9 * before.w[0]);
  EXPECT_DOUBLE_EQ(after.p[0], before.p[0]);
  EXPECT_LT(after.p[1], 0.05);  // B's own effect is now large
  EXPECT_THROW(wild.Test(y, [](std::size_t) { return Eigen::MatrixXd(Eigen::MatrixXd::Ones(3, 9)); }),
               std::invalid_argument);
}

}  // namespace
}  // namespace vodoe::estimation
