// The report sections of the studies over a campaign run (doe/identification_bias.h, …): HTML
// fragments that results/report.cc places in the page, each a section with its table and a
// one-paragraph finding written from the numbers.
//
//   std::string html = IdentificationTruthSection(results);   // "<section id=\"ident-truth\">…"
#pragma once

#include <string>

#include "doe/campaign_result.h"

namespace vodoe::results {

// The identified models of every method × input against the generator's state-space dynamics:
// pooled bias, spread and RMSE of |eig A|, the relative H2 errors (input and noise channel), the
// largest relative frequency-response error and the characteristics, with the finding (which
// variant is closest to the truth, and by how much). Says so when no flight has a known
// state-space truth (the error model must be `components: [state_space]` alone).
std::string IdentificationTruthSection(const doe::CampaignResults& results);

// The identified noise models' own checks over the flights (doe/noise_model_checks.h): per
// method × input the share whose Σe is the covariance of their predictor's residuals and the range
// of that ratio, and the rejection rates at `alpha` of the residuals' Ljung–Box whiteness test and
// past-input correlation test, with the finding (which identification leaves structure in its
// residuals). Says so when no flight identified.
std::string NoiseModelChecksSection(const doe::CampaignResults& results, double alpha);

// The rejection rates of every response and source under each transform the run computed
// (CampaignResults::anova_transforms: none, log, Box–Cox side by side, with the pooled λ), each
// rate marked as power or type-I error where the truth says which, and the finding: per
// transform the mean distance of the null sources' type-I error from α and the mean power of
// the active ones. Says so when the results hold no transformed ANOVAs or fewer than two campaigns.
std::string TransformSection(const doe::CampaignResults& results, double alpha);
// The thesis' chapter 4 re-run on every campaign (doe/model_building_study.h): per model and
// candidate term the selection rate, the truth, bias and RMSE of the coefficient, and the
// finding (mean selection rate of the true and of the null terms, the cell predictions' relative
// RMSE per response). Says so for logged flights (no generator) or no complete campaign.
std::string ModelBuildingSection(const doe::CampaignResults& results);

// The thesis' matrix interpolation in TAV re-run on every campaign
// (doe/matrix_interpolation_study.h): per basis and TAV level (and held-out level) the share of
// campaigns whose interpolated predictor A − K C is stable, ρ(A − K C), |eig A| against the truth
// and the relative H2 error when the truth is known, with the finding and what the state basis
// implies. Says so when there is no scenario, no TAV factor with two levels or no identified campaign.
std::string InterpolationSection(const doe::CampaignResults& results);

// The Kalman predictors' cross-validation (doe/predictor_cross_validation.h): E_abs (eq. 3.70) of
// the predictor of another flight of the cell against the flight's own, and of the interpolation at
// a held-out TAV level, per output axis, beside the true predictor's, with the finding. Flies the
// first `max_campaigns` test campaigns again, on `threads` OpenMP threads (0: all cores).
std::string PredictorCrossValidationSection(const doe::CampaignResults& results, int max_campaigns = 4,
                                            int threads = 0);

}  // namespace vodoe::results
