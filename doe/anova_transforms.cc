#include "doe/anova_transforms.h"

#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "doe/campaign_runner.h"
#include "estimation/linear_model/response_transform.h"

namespace vodoe::doe {

double PooledBoxCoxLambda(const std::vector<Eigen::VectorXd>& values, const std::vector<int>& cells,
                          const Eigen::MatrixXd& model_matrix, std::string* why) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Index runs = static_cast<Eigen::Index>(cells.size());
  const Eigen::Index n = runs * static_cast<Eigen::Index>(values.size());
  if (n == 0) {
    if (why) *why = "no complete campaign to estimate the Box–Cox lambda on";
    return kNaN;
  }
  Eigen::VectorXd y(n);
  for (std::size_t c = 0; c < values.size(); ++c) y.segment(static_cast<Eigen::Index>(c) * runs, runs) = values[c];
  if (const Eigen::Index bad = estimation::FirstNonPositive(y); bad >= 0) {
    if (why) {
      *why = "the Box–Cox transform needs positive values; campaign " + std::to_string(bad / runs + 1) + ", run " +
             std::to_string(bad % runs + 1) + " has " + std::to_string(y[bad]);
    }
    return kNaN;
  }
  std::map<int, Eigen::Index> column;
  for (int cell : cells) column.emplace(cell, static_cast<Eigen::Index>(column.size()));
  Eigen::MatrixXd x;
  if (static_cast<Eigen::Index>(column.size()) < n) {
    x = Eigen::MatrixXd::Zero(n, static_cast<Eigen::Index>(column.size()));
    for (Eigen::Index i = 0; i < n; ++i) x(i, column[cells[static_cast<std::size_t>(i % runs)]]) = 1.0;
  } else {
    // One flight per cell and no campaign ANOVA model to pool over (it has no error df, e.g. a
    // 2^(3−1) flown once: the runner leaves the matrix empty): nothing to estimate λ from. Before,
    // the empty matrix was copied into n rows and `vodoe run` crashed.
    if (model_matrix.rows() != runs || model_matrix.cols() == 0) {
      if (why) *why = "no within-cell replicates and no campaign ANOVA model with an error df to estimate the Box–Cox lambda on";
      return kNaN;
    }
    x.resize(n, model_matrix.cols());
    for (std::size_t c = 0; c < values.size(); ++c) x.middleRows(static_cast<Eigen::Index>(c) * runs, runs) = model_matrix;
  }
  try {
    return estimation::EstimateBoxCoxLambda(x, y).lambda;
  } catch (const std::invalid_argument& e) {
    if (why) *why = e.what();
    return kNaN;
  }
}

AnovaTest TransformStudyTest(const AnalysisSpec::Anova& spec, estimation::ResponseTransform transform) {
  // The Tobit model's bound 0 and the fits' standard errors are on the untransformed scale
  // (AnalysisSpec refuses them with a transform): on log or Box–Cox values they would censor at
  // the wrong place and weigh with the wrong variances, so those columns use the F test.
  if (transform == estimation::ResponseTransform::kNone) return spec.test;
  return spec.test == AnovaTest::kTobit ? AnovaTest::kF : spec.test;
}

std::vector<TransformedAnova> AnalyzeEveryTransform(const Scenario& scenario, const Design& design,
                                                    const std::vector<FlightResult>& flights,
                                                    const BoxCoxLambdas* lambdas) {
  std::vector<TransformedAnova> out;
  for (const auto t : {estimation::ResponseTransform::kNone, estimation::ResponseTransform::kLog,
                       estimation::ResponseTransform::kBoxCox}) {
    Scenario s = scenario;
    s.analysis.anova.transform = t;
    s.analysis.anova.test = TransformStudyTest(scenario.analysis.anova, t);
    if (t != estimation::ResponseTransform::kNone) s.analysis.anova.weights = AnovaWeights::kNone;
    out.push_back({.transform = estimation::ResponseTransformName(t), .anova = AnalyzeCampaigns(s, design, flights, lambdas)});
  }
  return out;
}

}  // namespace vodoe::doe
