// The heteroscedastic left-censored fit (log σ_i = z_i'γ) against R's survival::survreg with
// strata() (tests/peers/tobit_strata_survival.R wrote tests/fixtures/tobit_strata/): ℓ, β and every
// σ on three designs, one of them thesis-like (values of scale 1e-4, the cells near the bound
// spreading 10× more); its gradient and Hessian against finite differences; z = 1 giving the
// common-σ fit exactly; the non-existence cases; and the size of the bootstrap LR test on
// heteroscedastic censored data, where the common-σ asymptotic test is liberal.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "estimation/linear_model/anova.h"
#include "estimation/linear_model/censored_regression.h"
#include "estimation/linear_model/design_matrix.h"
#include "estimation/linear_model/factorial_data.h"
#include "estimation/linear_model/heteroscedastic_censored_regression.h"
#include "peer_csv.h"

namespace vodoe::estimation {
namespace {

bool Quick() { return std::getenv("VODOE_TEST_QUICK") != nullptr; }

// survreg stops at a relative change of 1e-13 in ℓ: its β and σ carry ~7 digits.
constexpr double kLogLikelihoodTolerance = 1e-9;
constexpr double kRelativeTolerance = 1e-7;

ModelTerms TermsOf(const std::string& model, std::size_t factors) {
  return model == "main" ? ModelTerms::MainEffects(factors) : ModelTerms::TwoWay(factors);
}

// The saturated effect-coded design of the stratum factors (names such as "A" or "A:B") of `data`:
// one scale per stratum, as survreg's strata().
Eigen::MatrixXd StratumScaleDesign(const peer::CsvTable& data, const std::string& strata) {
  // The full model of the stratum factors alone (their main effects and interactions).
  FactorialData sub;
  for (char c : strata) {
    if (c == ':') continue;
    const std::size_t j = data.Column(std::string(1, c));
    std::vector<std::string> labels;
    for (const auto& row : data.rows) labels.push_back(row[j]);
    sub.AddQualitative(std::string(1, c), labels);
  }
  return BuildDesignMatrix(sub, ModelTerms::Full(sub.Factors())).matrix;
}

TEST(HeteroscedasticCensoredRegression, LikelihoodCoefficientsAndScalesEqualSurvregStrata) {
  const peer::CsvTable cases = peer::ReadFixtureCsv("tobit_strata/cases.csv");
  ASSERT_EQ(cases.rows.size(), 3u);
  for (const auto& c : cases.rows) {
    const int id = std::stoi(c[0]);
    const std::size_t factors = std::stoul(c[1]);
    char name[64];
    std::snprintf(name, sizeof name, "tobit_strata/data_%02d.csv", id);
    const peer::CsvTable data = peer::ReadFixtureCsv(name);
    const AnovaModel model(peer::FactorsOf(data, factors), TermsOf(c[2], factors));
    const Eigen::MatrixXd z = StratumScaleDesign(data, c[3]);
    const Eigen::VectorXd y = data.Numbers("y"), limits = data.Numbers("limit");
    std::snprintf(name, sizeof name, "tobit_strata/fit_%02d.csv", id);
    const Eigen::VectorXd peer_fit = peer::ReadFixtureCsv(name).Numbers("value");
    std::snprintf(name, sizeof name, "tobit_strata/sigma_%02d.csv", id);
    const Eigen::VectorXd peer_sigma = peer::ReadFixtureCsv(name).Numbers("sigma");
    const HeteroscedasticCensoredFit fit = FitLeftCensoredHeteroscedastic(model.Design().matrix, z, y, limits);
    ASSERT_TRUE(fit.converged) << "case " << id << ": " << fit.error;
    EXPECT_EQ(fit.censored, std::stoi(c[5])) << "case " << id;
    EXPECT_NEAR(fit.log_likelihood, peer_fit[0], kLogLikelihoodTolerance * std::abs(peer_fit[0])) << "case " << id;
    const Eigen::VectorXd beta = peer_fit.tail(peer_fit.size() - 1);
    ASSERT_EQ(beta.size(), fit.beta.size());
    const double beta_scale = beta.cwiseAbs().maxCoeff();
    for (Eigen::Index j = 0; j < beta.size(); ++j) {
      EXPECT_NEAR(fit.beta[j], beta[j], kRelativeTolerance * beta_scale) << "case " << id << " beta " << j + 1;
    }
    for (Eigen::Index i = 0; i < y.size(); ++i) {
      EXPECT_NEAR(fit.sigma_i[i], peer_sigma[i], kRelativeTolerance * peer_sigma[i]) << "case " << id << " run " << i + 1;
    }
  }
}

// A small design with censoring and two scale levels.
struct Problem {
  Eigen::MatrixXd x, z;
  Eigen::VectorXd y, limits;
};
Problem SmallProblem(std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  std::normal_distribution<double> normal;
  const int n = 24;
  Problem p;
  p.x.resize(n, 3);
  p.z.resize(n, 2);
  p.y.resize(n);
  p.limits = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i) {
    const double a = i % 2 ? 1.0 : -1.0, b = (i / 2) % 2 ? 1.0 : -1.0;
    p.x.row(i) << 1.0, a, b;
    p.z.row(i) << 1.0, b;
    const double sigma = b > 0 ? 1.0 : 0.2;
    p.y[i] = std::max(0.0, 0.3 + 0.2 * a + sigma * normal(engine));
  }
  return p;
}

TEST(HeteroscedasticCensoredRegression, GradientAndHessianEqualFiniteDifferences) {
  const Problem p = SmallProblem(3);
  ASSERT_GT((p.y.array() <= 0.0).count(), 3);
  Eigen::VectorXd beta(3), gamma(2);
  beta << 0.25, 0.1, -0.05;
  gamma << -0.7, 0.4;
  const auto at = [&](const Eigen::VectorXd& t, bool d) {
    return EvaluateHeteroscedasticCensored(p.x, p.z, p.y, p.limits, t.head(3), t.tail(2), d);
  };
  Eigen::VectorXd theta(5);
  theta << beta, gamma;
  const HeteroscedasticCensoredEvaluation e = at(theta, true);
  constexpr double kStep = 1e-6, kGradientTolerance = 1e-6, kHessianTolerance = 1e-5;
  for (Eigen::Index j = 0; j < 5; ++j) {
    Eigen::VectorXd up = theta, down = theta;
    up[j] += kStep;
    down[j] -= kStep;
    EXPECT_NEAR(e.gradient[j], (at(up, false).value - at(down, false).value) / (2 * kStep),
                kGradientTolerance * (1.0 + std::abs(e.gradient[j])))
        << "gradient " << j;
    const Eigen::VectorXd column = (at(up, true).gradient - at(down, true).gradient) / (2 * kStep);
    for (Eigen::Index k = 0; k < 5; ++k) {
      EXPECT_NEAR(e.hessian(k, j), column[k], kHessianTolerance * (1.0 + std::abs(column[k]))) << "hessian " << k << "," << j;
    }
  }
}

TEST(HeteroscedasticCensoredRegression, AConstantScaleDesignIsTheCommonFit) {
  const Problem p = SmallProblem(4);
  const CensoredFit common = FitLeftCensored(p.x, p.y, p.limits);
  ASSERT_TRUE(common.converged) << common.error;
  const HeteroscedasticCensoredFit one = FitLeftCensoredHeteroscedastic(p.x, Eigen::MatrixXd::Ones(24, 1), p.y, p.limits);
  ASSERT_TRUE(one.converged) << one.error;
  EXPECT_EQ(one.beta, common.beta);
  EXPECT_EQ(one.log_likelihood, common.log_likelihood);
  EXPECT_EQ(one.sigma_i, Eigen::VectorXd::Constant(24, common.sigma));
  // The common-σ maximum is a point of the heteroscedastic model: its ℓ is at least as large.
  const HeteroscedasticCensoredFit two = FitLeftCensoredHeteroscedastic(p.x, p.z, p.y, p.limits);
  ASSERT_TRUE(two.converged) << two.error;
  EXPECT_GE(two.log_likelihood, common.log_likelihood);
  EXPECT_LT(two.sigma_i.minCoeff(), 0.5 * two.sigma_i.maxCoeff());  // the two strata's 0.2 and 1.0
}

TEST(HeteroscedasticCensoredRegression, SaysWhyTheMaximumDoesNotExist) {
  Problem p = SmallProblem(5);
  // Every run of the stratum b = −1 at the bound: its σ is seen by censored runs only.
  for (Eigen::Index i = 0; i < p.y.size(); ++i) {
    if (p.z(i, 1) < 0) p.y[i] = 0.0;
    if (p.z(i, 1) > 0) p.y[i] = 0.5 + 0.1 * static_cast<double>(i % 5);
  }
  const Eigen::MatrixXd x = p.x.leftCols(1);
  const HeteroscedasticCensoredFit a = FitLeftCensoredHeteroscedastic(x, p.z, p.y, p.limits);
  EXPECT_FALSE(a.converged);
  EXPECT_NE(a.error.find("do not determine the scale model"), std::string::npos) << a.error;
  // Fewer runs above the bound than the mean and scale coefficients.
  Problem q = SmallProblem(6);
  for (Eigen::Index i = 4; i < q.y.size(); ++i) q.y[i] = 0.0;
  q.y.head(4) << 0.5, 0.7, 0.2, 0.9;
  const HeteroscedasticCensoredFit b = FitLeftCensoredHeteroscedastic(q.x, q.z, q.y, q.limits);
  EXPECT_FALSE(b.converged);
  EXPECT_NE(b.error.find("coefficients"), std::string::npos) << b.error;
  EXPECT_THROW(FitLeftCensoredHeteroscedastic(q.x, Eigen::MatrixXd::Ones(24, 1) * 0.0, q.y, q.limits),
               std::invalid_argument);
}

// Null data of the shape of the thesis' fitted N after latent centring: a 2^3 main-effects design
// with 4 runs per cell, latent mean 0 everywhere, the cells at A low bounded far below (−0.9, none
// censored) with σ 0.1, those at A high bounded near (−0.1, 46 % censored) with σ 1.0 — spreads 10×
// apart along A, the censored cells spreading most (doe's TypeOneError.TobitIsMiscalibrated…).
// The common-σ asymptotic test rejects the true null of A above α; the bootstrap test with the
// scale model on A holds it. Rates over campaigns × the three (null) sources.
struct Size {
  int tests = 0, rejected = 0, failed_draws = 0;
  double Rate() const { return static_cast<double>(rejected) / tests; }
};
Size SizeOf(int campaigns, bool scale_model, int bootstrap, std::size_t only_term) {
  const int cells = 8, reps = 4, n = cells * reps;
  FactorialData data;
  std::vector<int> a_high(n);
  for (int f = 0; f < 3; ++f) {
    std::vector<std::string> labels;
    for (int i = 0; i < n; ++i) labels.push_back(((i / reps) >> f) & 1 ? "2" : "1");
    data.AddQualitative(std::string(1, static_cast<char>('A' + f)), labels);
  }
  for (int i = 0; i < n; ++i) a_high[static_cast<std::size_t>(i)] = (i / reps) & 1;
  const AnovaModel model(data, ModelTerms::MainEffects(3));
  Eigen::MatrixXd z(n, 2);
  z.col(0).setOnes();
  z.col(1) = model.Design().matrix.col(1);
  Eigen::VectorXd limits(n), sigma(n);
  for (int i = 0; i < n; ++i) {
    const bool high = a_high[static_cast<std::size_t>(i)] == 1;
    limits[i] = high ? -0.1 : -0.9;
    sigma[i] = high ? 1.0 : 0.1;
  }
  std::mt19937_64 engine(17);
  std::normal_distribution<double> normal;
  Size size;
  for (int c = 0; c < campaigns; ++c) {
    Eigen::VectorXd y(n);
    for (int i = 0; i < n; ++i) y[i] = std::max(limits[i], sigma[i] * normal(engine));
    CensoredTestOptions o;
    if (scale_model) o.scale_design = z;
    o.bootstrap = bootstrap;
    std::mt19937_64 draws(1000 + static_cast<std::uint64_t>(c));
    o.normals = [&](std::size_t) {
      Eigen::MatrixXd e(n, bootstrap);
      for (Eigen::Index k = 0; k < e.size(); ++k) e.data()[k] = normal(draws);
      return e;
    };
    const CensoredAnova a = CensoredTypeIII(model, y, limits, {}, o);
    if (!a.ok) continue;
    const std::size_t t = only_term;
    ++size.tests;
    size.rejected += a.p[t] < 0.05 ? 1 : 0;
    size.failed_draws += a.failed_draws[t];
  }
  return size;
}

TEST(CensoredBootstrapTest, HoldsAlphaWhereTheCommonScaleTestDoesNot) {
  // The common-σ test is cheap: always 400 campaigns. The bootstrap costs campaigns × draws × 2
  // fits per source: fewer under VODOE_TEST_QUICK (the sanitizer build), a looser check there.
  // With B draws, p < 0.05 needs #{LR* ≥ LR} < 0.05 (B + 1) − 1: the test's exact size is 0.025
  // at B = 39 and 0.04 at B = 99, within the tolerance of 0.05.
  const int campaigns = 400, boot_campaigns = Quick() ? 60 : 400;
  const int bootstrap = Quick() ? 39 : 99;
  const Size common = SizeOf(campaigns, false, 0, 0);
  const Size boot = SizeOf(boot_campaigns, true, bootstrap, 0);
  std::printf("[ size ] A (the spreads' factor): common-σ F scale %d of %d = %.3f; scale on A + bootstrap %d: "
              "%d of %d = %.3f (%d failed draws)\n",
              common.rejected, common.tests, common.Rate(), bootstrap, boot.rejected, boot.tests, boot.Rate(),
              boot.failed_draws);
  EXPECT_GT(common.Rate(), 0.05 + 3.0 * std::sqrt(0.05 * 0.95 / campaigns));
  EXPECT_NEAR(boot.Rate(), 0.05, 3.0 * std::sqrt(0.05 * 0.95 / boot_campaigns));
  EXPECT_GT(boot.tests, boot_campaigns * 9 / 10);
}

}  // namespace
}  // namespace vodoe::estimation
