// Tests of the response transforms: log and Box–Cox values, their refusal of non-positive
// values, the profile likelihood against a direct evaluation of Box & Cox's eq. 8, and λ
// recovered from data that a known power transform makes normal.
#include "estimation/linear_model/response_transform.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace vodoe::estimation {
namespace {

TEST(ResponseTransform, ValuesAndNames) {
  Eigen::VectorXd y(3);
  y << 1.0, 4.0, 9.0;
  EXPECT_EQ(ApplyTransform(ResponseTransform::kNone, y, 0.0), y);
  EXPECT_NEAR(ApplyTransform(ResponseTransform::kLog, y, 0.0)[1], std::log(4.0), 1e-15);
  EXPECT_NEAR(ApplyTransform(ResponseTransform::kBoxCox, y, 0.5)[2], (3.0 - 1.0) / 0.5, 1e-14);
  EXPECT_NEAR(ApplyTransform(ResponseTransform::kBoxCox, y, 0.0)[2], std::log(9.0), 1e-15);
  EXPECT_NEAR(ApplyTransform(ResponseTransform::kBoxCox, y, 1e-9)[2], std::log(9.0), 1e-8);  // continuous at 0
  for (const char* name : {"none", "log", "boxcox"}) EXPECT_EQ(ResponseTransformName(ParseResponseTransform(name)), name);
  EXPECT_THROW(ParseResponseTransform("sqrt"), std::invalid_argument);
}

TEST(ResponseTransform, NonPositiveValuesAreNamed) {
  Eigen::VectorXd y(3);
  y << 1.0, 0.0, 2.0;
  EXPECT_EQ(FirstNonPositive(y), 1);
  try {
    ApplyTransform(ResponseTransform::kLog, y, 0.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("value 2 is 0"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(ApplyTransform(ResponseTransform::kNone, y, 0.0));
}

TEST(BoxCox, ProfileLikelihoodIsEquationEight) {
  std::mt19937_64 rng(1);
  std::lognormal_distribution<double> d(0.0, 0.5);
  const int n = 40;
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(n, 2);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) {
    x(i, i % 2) = 1.0;
    y[i] = d(rng) * (i % 2 ? 3.0 : 1.0);
  }
  for (double lambda : {-0.7, 0.0, 0.4, 1.3}) {
    // Direct: cell means of y^(λ), RSS, then −n/2 log(RSS/n) + (λ−1) Σ log y.
    const Eigen::VectorXd z = ApplyTransform(ResponseTransform::kBoxCox, y, lambda);
    double m[2] = {0, 0};
    for (int i = 0; i < n; ++i) m[i % 2] += z[i] / (n / 2);
    double rss = 0.0;
    for (int i = 0; i < n; ++i) rss += (z[i] - m[i % 2]) * (z[i] - m[i % 2]);
    const double direct = -0.5 * n * std::log(rss / n) + (lambda - 1.0) * y.array().log().sum();
    EXPECT_NEAR(BoxCoxProfileLogLikelihood(x, y, lambda), direct, 1e-9 * std::abs(direct)) << lambda;
  }
}

TEST(BoxCox, RecoversTheLambdaThatMakesTheDataNormal) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int cells = 4, per = 200, n = cells * per;
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(n, cells);
  Eigen::VectorXd lognormal(n), squared(n);
  for (int i = 0; i < n; ++i) {
    const int c = i % cells;
    x(i, c) = 1.0;
    const double e = normal(rng);
    lognormal[i] = std::exp(0.5 * c + 0.4 * e);        // normal after λ = 0
    squared[i] = std::pow(4.0 + c + 0.6 * e, 2.0);      // normal after λ = 0.5
  }
  // Large-sample standard error of λ here is about 0.1 (Box & Cox's approximate interval).
  EXPECT_NEAR(EstimateBoxCoxLambda(x, lognormal).lambda, 0.0, 0.15);
  EXPECT_NEAR(EstimateBoxCoxLambda(x, squared).lambda, 0.5, 0.25);
  const BoxCoxEstimate e = EstimateBoxCoxLambda(x, lognormal);
  EXPECT_GE(e.log_likelihood, BoxCoxProfileLogLikelihood(x, lognormal, e.lambda + 0.05));
  EXPECT_GE(e.log_likelihood, BoxCoxProfileLogLikelihood(x, lognormal, e.lambda - 0.05));
  Eigen::VectorXd bad = lognormal;
  bad[3] = -1.0;
  EXPECT_THROW(EstimateBoxCoxLambda(x, bad), std::invalid_argument);
  EXPECT_THROW(EstimateBoxCoxLambda(Eigen::MatrixXd::Identity(4, 4), lognormal.head(4)), std::invalid_argument);
}

}  // namespace
}  // namespace vodoe::estimation
