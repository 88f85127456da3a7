// Regression inference against R's lm on a thesis-like model y = a + b·x1 + c·x2 + d·x3
// (tests/peers/regression_r.R): estimates, SEs, t, p, confidence intervals of the coefficients,
// residual SE, R², adjusted R², overall F and p, and confidence/prediction intervals of new
// responses, all to 1e-9 relative; plus the closed form of simple regression.
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "estimation/linear_model/regression.h"
#include "test_paths.h"

namespace vodoe::estimation {
namespace {

constexpr double kRelativeTolerance = 1e-9;
const std::string kFixtures = vodoe::testing::FixturePath("regression/");

std::vector<std::vector<std::string>> ReadCsv(const std::string& name) {
  std::ifstream in(kFixtures + name);
  if (!in) throw std::runtime_error("cannot open " + name);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream s(line);
    std::string f;
    while (std::getline(s, f, ',')) fields.push_back(f);
    if (!fields.empty()) rows.push_back(fields);
  }
  return rows;
}

::testing::AssertionResult Near(double value, const std::string& peer, const std::string& what) {
  const double p = std::stod(peer);
  if (std::abs(value - p) <= kRelativeTolerance * std::abs(p)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << what << ": " << value << " vs R " << p;
}

RegressionFit FitFixture() {
  const auto rows = ReadCsv("data.csv");
  Eigen::MatrixXd x(static_cast<Eigen::Index>(rows.size()), 3);
  Eigen::VectorXd y(x.rows());
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    for (int j = 0; j < 3; ++j) x(i, j) = std::stod(rows[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)]);
    y[i] = std::stod(rows[static_cast<std::size_t>(i)][3]);
  }
  return FitRegression(x, y, {"x1", "x2", "x3"});
}

TEST(RegressionPeerTest, CoefficientsAndInferenceMatchRLm) {
  const RegressionFit fit = FitFixture();
  const auto lm = ReadCsv("lm.csv");
  ASSERT_EQ(lm.size(), fit.coefficients.size());
  for (std::size_t j = 0; j < lm.size(); ++j) {
    const Coefficient& c = fit.coefficients[j];
    EXPECT_EQ(c.name, lm[j][0]);
    EXPECT_TRUE(Near(c.estimate, lm[j][1], c.name + " estimate"));
    EXPECT_TRUE(Near(c.std_error, lm[j][2], c.name + " SE"));
    EXPECT_TRUE(Near(c.t, lm[j][3], c.name + " t"));
    EXPECT_TRUE(Near(c.p, lm[j][4], c.name + " p"));
    EXPECT_TRUE(Near(c.ci_low, lm[j][5], c.name + " CI low"));
    EXPECT_TRUE(Near(c.ci_high, lm[j][6], c.name + " CI high"));
  }
  const auto s = ReadCsv("lm_summary.csv")[0];
  EXPECT_TRUE(Near(fit.residual_sd, s[0], "sigma"));
  EXPECT_TRUE(Near(fit.r_squared, s[1], "R²"));
  EXPECT_TRUE(Near(fit.adj_r_squared, s[2], "adjusted R²"));
  EXPECT_TRUE(Near(fit.f, s[3], "F"));
  EXPECT_TRUE(Near(fit.p_f, s[4], "p of F"));
}

TEST(RegressionPeerTest, ConfidenceAndPredictionIntervalsMatchRPredict) {
  const RegressionFit fit = FitFixture();
  for (const auto& row : ReadCsv("predict.csv")) {
    const Eigen::Vector3d x0(std::stod(row[0]), std::stod(row[1]), std::stod(row[2]));
    const Prediction p = PredictResponse(fit, x0);
    EXPECT_TRUE(Near(p.fit, row[3], "fit"));
    EXPECT_TRUE(Near(p.se_fit, row[4], "se.fit"));
    EXPECT_TRUE(Near(p.confidence_low, row[5], "confidence low"));
    EXPECT_TRUE(Near(p.confidence_high, row[6], "confidence high"));
    EXPECT_TRUE(Near(p.prediction_low, row[7], "prediction low"));
    EXPECT_TRUE(Near(p.prediction_high, row[8], "prediction high"));
  }
}

TEST(RegressionPeerTest, SimpleRegressionMatchesClosedForm) {
  // b = Sxy/Sxx, a = ȳ - b x̄, SE(b) = s/√Sxx.
  Eigen::VectorXd x(6), y(6);
  x << 1, 2, 4, 5, 7, 8;
  y << 2.1, 3.9, 8.2, 9.8, 14.1, 16.3;
  const RegressionFit fit = FitRegression(x, y);
  const double xm = x.mean(), ym = y.mean();
  const double sxx = (x.array() - xm).square().sum();
  const double b = ((x.array() - xm) * (y.array() - ym)).sum() / sxx;
  const double a = ym - b * xm;
  const double s = std::sqrt(((y.array() - a - b * x.array()).square()).sum() / 4.0);
  EXPECT_NEAR(fit.coefficients[1].estimate, b, 1e-14 * std::abs(b));
  EXPECT_NEAR(fit.coefficients[0].estimate, a, 1e-13 * std::abs(a));
  EXPECT_NEAR(fit.coefficients[1].std_error, s / std::sqrt(sxx), 1e-12 * s);
}

TEST(RegressionPeerTest, CollinearRegressorIsRejectedByName) {
  Eigen::MatrixXd x(5, 2);
  x << 1, 2, 2, 4, 3, 6, 4, 8, 5, 10;
  const Eigen::VectorXd y = Eigen::VectorXd::LinSpaced(5, 1.0, 2.0);
  try {
    FitRegression(x, y, {"tav", "twice_tav"});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("linear combination"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vodoe::estimation
