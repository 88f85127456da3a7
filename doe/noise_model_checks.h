// The summary over a campaign run of the identified noise models' own checks
// (doe::IdentResult, estimation/subspace/subspace_identification.h): per identification
// (method × input) the share of flights whose Σe equals the covariance of their predictor's
// residuals, the spread of that ratio, and how often the residual tests reject at `alpha` — the
// Ljung–Box whiteness test and the past-input correlation test, per axis and on any axis.
//
//   std::vector<NoiseModelCheckSummary> s = SummarizeNoiseModelChecks(results, 0.05);
//   s[0].consistent_share;            // 1 on the prediction-error route
//   s[0].ljung_box_rejection_any;     // ≈ 1 − 0.95³ if every flight's residuals were white
//
// A model that passes the invariant but whose residuals are coloured or still hold the input
// has not captured the dynamics (a wrong order, the closed-loop bias of PO-MOESP on u = VO
// position, an error generator outside the model class); the rates say how often, over the
// flights that identified (ident.ok). Under a true model the rejection rates are alpha per axis.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "doe/campaign_result.h"

namespace vodoe::doe {

struct NoiseModelCheckSummary {
  std::string method, input;     // the variant; the primary identification when ident_variants is empty
  int flights = 0;               // completed flights considered
  int identified = 0;            // … whose identification succeeded (the rates are over these)
  double consistent_share = 0.0;            // noise_consistent
  double ratio_median = 0.0, ratio_min = 0.0, ratio_max = 0.0;  // innovation_cov_ratio over axes × flights
  std::array<double, kAxes> ljung_box_rejection{}, input_correlation_rejection{};  // p < alpha, per axis
  double ljung_box_rejection_any = 0.0, input_correlation_rejection_any = 0.0;     // on some axis
};

// One summary per variant of the flights (ident_variants order), or one for the primary
// identification (FlightResult::ident) when the flights have no variants. NaN rates when no
// flight identified.
std::vector<NoiseModelCheckSummary> SummarizeNoiseModelChecks(const CampaignResults& results, double alpha);

}  // namespace vodoe::doe
