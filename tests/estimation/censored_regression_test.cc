// The left-censored (Tobit) fit and its Type III likelihood-ratio test against R's
// survival::survreg (tests/peers/tobit_survival.R wrote tests/fixtures/tobit/): the maximised
// log-likelihood of the full model and of every Type III reduced model, the scale and the
// linear predictor; and against the ordinary ANOVA where nothing is censored (the F form of the
// LR is then the F test exactly).
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "estimation/linear_model/anova.h"
#include "estimation/linear_model/censored_regression.h"
#include "peer_csv.h"

namespace vodoe::estimation {
namespace {

// survreg stops at a relative change of 1e-13 in ℓ; its σ and β then carry ~7 digits.
constexpr double kLogLikelihoodTolerance = 1e-8;
constexpr double kScaleTolerance = 1e-6;
constexpr double kPredictorTolerance = 1e-6;
constexpr double kExactTolerance = 1e-9;

ModelTerms TermsOf(const std::string& model, std::size_t factors) {
  if (model == "main") return ModelTerms::MainEffects(factors);
  if (model == "2way") return ModelTerms::TwoWay(factors);
  return ModelTerms::Full(factors);
}

TEST(CensoredRegression, LikelihoodsScaleAndPredictorEqualSurvreg) {
  const peer::CsvTable cases = peer::ReadFixtureCsv("tobit/cases.csv");
  ASSERT_EQ(cases.rows.size(), 4u);
  for (const auto& c : cases.rows) {
    const int id = std::stoi(c[0]);
    const std::size_t factors = std::stoul(c[1]);
    char name[64];
    std::snprintf(name, sizeof name, "tobit/data_%02d.csv", id);
    const peer::CsvTable data = peer::ReadFixtureCsv(name);
    std::snprintf(name, sizeof name, "tobit/survreg_%02d.csv", id);
    const peer::CsvTable survreg = peer::ReadFixtureCsv(name);
    std::snprintf(name, sizeof name, "tobit/lp_%02d.csv", id);
    const Eigen::VectorXd lp = peer::ReadFixtureCsv(name).Numbers("lp");
    const AnovaModel model(peer::FactorsOf(data, factors), TermsOf(c[2], factors));
    const Eigen::VectorXd y = data.Numbers("y"), limits = data.Numbers("limit");
    const CensoredAnova test = CensoredTypeIII(model, y, limits);
    ASSERT_TRUE(test.ok) << "case " << id << ": " << test.error;
    EXPECT_EQ(test.full.censored, std::stoi(c[4])) << "case " << id;
    const Eigen::VectorXd loglik = survreg.Numbers("loglik"), scale = survreg.Numbers("scale");
    EXPECT_NEAR(test.full.log_likelihood, loglik[0], kLogLikelihoodTolerance * std::abs(loglik[0])) << "case " << id;
    EXPECT_NEAR(test.full.sigma, scale[0], kScaleTolerance * scale[0]) << "case " << id;
    // The predictor of the uncensored runs (a cell whose runs are all censored has no finite MLE:
    // both tools stop somewhere far below the bound there).
    const Eigen::VectorXd ours = model.Design().matrix * test.full.beta;
    for (Eigen::Index i = 0; i < y.size(); ++i) {
      if (y[i] > limits[i]) EXPECT_NEAR(ours[i], lp[i], kPredictorTolerance) << "case " << id << " run " << i + 1;
    }
    for (std::size_t r = 1; r < survreg.rows.size(); ++r) {
      const std::string& term = survreg.rows[r][0];
      std::size_t t = 0;
      while (t < model.TermNames().size() && model.TermNames()[t] != term) ++t;
      ASSERT_LT(t, model.TermNames().size()) << "case " << id << " term " << term;
      const double lr = 2.0 * (loglik[0] - loglik[static_cast<Eigen::Index>(r)]);
      EXPECT_NEAR(test.lr[t], lr, kLogLikelihoodTolerance * std::abs(loglik[0]) * 4.0) << "case " << id << " " << term;
    }
  }
}

TEST(CensoredRegression, WithoutCensoredRunsTheTestIsTheAnovaFTest) {
  const peer::CsvTable data = peer::ReadFixtureCsv("tobit/data_04.csv");
  const AnovaModel model(peer::FactorsOf(data, 4), ModelTerms::TwoWay(4));
  // Every value shifted above the bound: nothing censored.
  const Eigen::VectorXd y = data.Numbers("y").array() + 10.0;
  const CensoredAnova test = CensoredTypeIII(model, y, Eigen::VectorXd::Zero(y.size()));
  ASSERT_TRUE(test.ok) << test.error;
  EXPECT_EQ(test.full.censored, 0);
  const AnovaTable table = model.Analyze(y);
  for (std::size_t t = 0; t < table.sources.size(); ++t) {
    EXPECT_NEAR(test.f[t], table.sources[t].f, kExactTolerance * table.sources[t].f + 1e-12) << table.sources[t].name;
    EXPECT_NEAR(test.p[t], table.sources[t].p, kExactTolerance) << table.sources[t].name;
  }
  // The ML scale of uncensored data is √(SSE / n).
  EXPECT_NEAR(test.full.sigma, std::sqrt(table.error.ss / static_cast<double>(y.size())), kExactTolerance);
}

TEST(CensoredRegression, TooFewUncensoredRunsIsReportedNotFitted) {
  const peer::CsvTable data = peer::ReadFixtureCsv("tobit/data_02.csv");
  const AnovaModel model(peer::FactorsOf(data, 4), ModelTerms::TwoWay(4));  // 11 columns, 16 runs
  Eigen::VectorXd y = data.Numbers("y");
  for (Eigen::Index i = 0; i < 8; ++i) y[i] = 0.0;  // 8 at the bound: ≤ 11 above it
  const CensoredAnova test = CensoredTypeIII(model, y, Eigen::VectorXd::Zero(y.size()));
  EXPECT_FALSE(test.ok);
  EXPECT_NE(test.error.find("not more than the 11 coefficients"), std::string::npos) << test.error;
}

TEST(CensoredRegression, ACellAllAtTheBoundGivesAFiniteLikelihoodRatio) {
  // Separation: the cell's latent mean has no finite MLE, the supremum of ℓ is still reached
  // within the tolerance and the LR of sup over sup is finite.
  const peer::CsvTable data = peer::ReadFixtureCsv("tobit/data_01.csv");
  const AnovaModel model(peer::FactorsOf(data, 3), ModelTerms::MainEffects(3));
  Eigen::VectorXd y = data.Numbers("y").array() + 2.0;
  for (Eigen::Index i = 0; i < 3; ++i) y[i] = 0.0;  // the three runs of cell (1, 1, 1)
  const CensoredAnova test = CensoredTypeIII(model, y, Eigen::VectorXd::Zero(y.size()));
  ASSERT_TRUE(test.ok) << test.error;
  for (std::size_t t = 0; t < test.p.size(); ++t) {
    EXPECT_TRUE(std::isfinite(test.lr[t]));
    EXPECT_GE(test.p[t], 0.0);
    EXPECT_LE(test.p[t], 1.0);
  }
}

TEST(CensoredRegression, BadInputNamesTheRow) {
  const Eigen::MatrixXd x = Eigen::MatrixXd::Ones(4, 1);
  Eigen::VectorXd y(4);
  y << 1.0, std::nan(""), 2.0, 3.0;
  try {
    FitLeftCensored(x, y, Eigen::VectorXd::Zero(4));
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("row 2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vodoe::estimation
