// The response-transform study: the campaign ANOVA of every response under no transform, the
// logarithm and Box–Cox (analysis.anova.transform, estimation/linear_model/response_transform.h)
// side by side, so that the rejection rates over the Monte Carlo campaigns show which transform
// gives the nominal type-I error on null sources and the most power on active ones. The fitted
// noise terms are far from homoscedastic (within-cell variance ratios of 54 to 563 on the thesis
// scenario), which is what the transforms are for.
//
//   std::vector<TransformedAnova> t = AnalyzeEveryTransform(scenario, design, flights);
//   t[1].transform;                          // "log"
//   t[2].anova[c].responses[j].lambda;       // the pooled Box–Cox λ of response j
//
// Box–Cox λ: one per response, by profile likelihood (Box & Cox 1964, eq. 8) on the pooled
// complete campaigns with the cell-means model (each design point its own mean: the within-cell
// variation is what the transform should stabilise); with a single campaign of one run per cell
// the campaign ANOVA's own model matrix instead. A response with a value ≤ 0 anywhere has no λ
// and is not analysed under log or Box–Cox (the thesis' N_z is 0 on most flights).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "doe/analysis_spec.h"
#include "doe/campaign_result.h"
#include "doe/campaign_runner.h"
#include "doe/design.h"
#include "doe/scenario.h"
#include "estimation/linear_model/response_transform.h"

namespace vodoe::doe {

// AnalyzeCampaigns (doe/campaign_runner.h) with analysis.anova.transform set to none, log and
// boxcox in turn; the ANOVA of the scenario's own transform is one of them. Each uses the
// scenario's analysis.anova.test where it applies to that scale (TransformStudyTest): f and
// permutation under every transform; tobit and fit_se weights (their bound 0 and standard errors
// are on the untransformed scale) under none only, the F test under log and Box–Cox.
// `lambdas` (may be null) as in AnalyzeCampaigns: the pooled λ of the whole run for boxcox.
std::vector<TransformedAnova> AnalyzeEveryTransform(const Scenario& scenario, const Design& design,
                                                    const std::vector<FlightResult>& flights,
                                                    const BoxCoxLambdas* lambdas = nullptr);

// The test of the transform study's column `transform` for the scenario's `spec` (see above).
AnovaTest TransformStudyTest(const AnalysisSpec::Anova& spec, estimation::ResponseTransform transform);

// The pooled Box–Cox λ of one response: values[c] the response over the runs of complete
// campaign c (run-sheet order), cells[i] the design point of run i, model_matrix the campaign
// ANOVA's model matrix (used when the cells leave no within-cell degrees of freedom). NaN, with
// the reason in *why, when a value is not positive or finite, or when every run has its own cell
// and model_matrix does not have a row per run (no model to pool over).
double PooledBoxCoxLambda(const std::vector<Eigen::VectorXd>& values, const std::vector<int>& cells,
                          const Eigen::MatrixXd& model_matrix, std::string* why);

}  // namespace vodoe::doe
