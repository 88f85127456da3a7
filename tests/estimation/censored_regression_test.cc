// The left-censored (Tobit) fit and its Type III likelihood-ratio test against R's
// survival::survreg (tests/peers/tobit_survival.R wrote tests/fixtures/tobit/): the maximised
// log-likelihood of the full model and of every Type III reduced model, the scale and the
// linear predictor; and against the ordinary ANOVA where nothing is censored (the F form of the
// LR is then the F test exactly).
#include <cmath>
#include <string>
#include <utility>
#include <vector>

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

// One case of tests/fixtures/tobit (tests/peers/tobit_survival.R): its row of cases.csv (id,
// factors, model, rows, censored), its data and its model.
struct TobitCase {
  int id = 0;
  std::vector<std::string> row;
  peer::CsvTable data;
  AnovaModel model;
  Eigen::VectorXd y, limits;
};
std::vector<TobitCase> TobitCases() {
  std::vector<TobitCase> out;
  for (const auto& c : peer::ReadFixtureCsv("tobit/cases.csv").rows) {
    const int id = std::stoi(c[0]);
    const std::size_t factors = std::stoul(c[1]);
    char name[64];
    std::snprintf(name, sizeof name, "tobit/data_%02d.csv", id);
    peer::CsvTable data = peer::ReadFixtureCsv(name);
    AnovaModel model(peer::FactorsOf(data, factors), TermsOf(c[2], factors));
    const Eigen::VectorXd y = data.Numbers("y"), limits = data.Numbers("limit");
    out.push_back({id, c, std::move(data), std::move(model), y, limits});
  }
  return out;
}

TEST(CensoredRegression, LikelihoodsScaleAndPredictorEqualSurvreg) {
  const std::vector<TobitCase> cases = TobitCases();
  ASSERT_EQ(cases.size(), 4u);
  for (const TobitCase& k : cases) {
    const int id = k.id;
    const std::vector<std::string>& c = k.row;
    const AnovaModel& model = k.model;
    const Eigen::VectorXd& y = k.y;
    const Eigen::VectorXd& limits = k.limits;
    char name[64];
    std::snprintf(name, sizeof name, "tobit/survreg_%02d.csv", id);
    const peer::CsvTable survreg = peer::ReadFixtureCsv(name);
    std::snprintf(name, sizeof name, "tobit/lp_%02d.csv", id);
    const Eigen::VectorXd lp = peer::ReadFixtureCsv(name).Numbers("lp");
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

// The fit is equivariant in the scale of y: at the scale of a fitted N (1e-4) it is the fit at
// scale 1 with β, σ scaled and ℓ shifted by −n_uncensored·log s — and converges. (Newton used to
// stall there: θ = 1/σ near 1e4 beside δ near 1 made the Hessian ill-conditioned, and 300 thesis
// values of N_y at 49 % censoring "did not converge in 200 iterations".)
TEST(CensoredRegression, TheFitIsEquivariantInTheScaleOfTheResponse) {
  for (const TobitCase& k : TobitCases()) {
    const int id = k.id;
    const AnovaModel& model = k.model;
    const Eigen::VectorXd& y = k.y;
    const Eigen::VectorXd& limits = k.limits;
    const CensoredFit one = FitLeftCensored(model.Design().matrix, y, limits);
    ASSERT_TRUE(one.converged) << "case " << id << ": " << one.error;
    for (double scale : {1e-4, 1e-6, 1e3}) {
      const CensoredFit small = FitLeftCensored(model.Design().matrix, scale * y, scale * limits);
      ASSERT_TRUE(small.converged) << "case " << id << " scale " << scale << ": " << small.error;
      const double uncensored = static_cast<double>(y.size() - one.censored);
      EXPECT_NEAR(small.log_likelihood, one.log_likelihood - uncensored * std::log(scale),
                  kLogLikelihoodTolerance * std::abs(one.log_likelihood))
          << "case " << id << " scale " << scale;
      EXPECT_NEAR(small.sigma / scale, one.sigma, kScaleTolerance * one.sigma) << "case " << id;
      for (Eigen::Index j = 0; j < one.beta.size(); ++j) {
        EXPECT_NEAR(small.beta[j] / scale, one.beta[j], kPredictorTolerance * (1.0 + std::abs(one.beta[j])))
            << "case " << id << " coefficient " << j;
      }
    }
  }
}

// A cell of the thesis' fitted N_y at its own scale (values near 1e-4, 148 of 300 at the bound):
// the mean-only fit equals survreg's (fitted at 1e4 times the scale, tests/peers/tobit_thesis_cell.R).
// Newton used to stall here ("did not converge in 200 iterations"), which left the cell-centred
// calibration of the Tobit test on N_y and K_y empty ("no calibration").
TEST(CensoredRegression, ACellOfFittedNAtItsOwnScaleEqualsSurvreg) {
  const Eigen::VectorXd y = peer::ReadFixtureCsv("tobit/thesis_n_y_cell_2.csv").Numbers("y");
  const peer::CsvTable survreg = peer::ReadFixtureCsv("tobit/survreg_thesis_n_y_cell_2.csv");
  const CensoredFit fit = FitLeftCensored(Eigen::MatrixXd::Ones(y.size(), 1), y, Eigen::VectorXd::Zero(y.size()));
  ASSERT_TRUE(fit.converged) << fit.error;
  EXPECT_EQ(fit.censored, 148);
  const double mean = survreg.Numbers("mean")[0], scale = survreg.Numbers("scale")[0];
  const double loglik = survreg.Numbers("loglik")[0];
  EXPECT_NEAR(fit.beta[0], mean, kPredictorTolerance * scale);
  EXPECT_NEAR(fit.sigma, scale, kScaleTolerance * scale);
  EXPECT_NEAR(fit.log_likelihood, loglik, kLogLikelihoodTolerance * std::abs(loglik));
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
