// The thesis' model building (chapter 4) re-run on every Monte Carlo campaign of a run, against
// the generator's models — does the procedure recover the models it was fitted from?
//
// Per campaign, the fitted noise terms of its flights (one flight per run of the run sheet) are
// modelled as `vodoe fit` models a logged campaign (doe/noise_term_models.h): the ANOVA of the
// main effects selects the terms (the thesis' rule, p < α; or the K largest F), least squares
// in natural units gives the coefficients, one model per level of the split factor (the
// scenario's yaw-following factor by default, as eq. 4.1–4.70 are split by YF). Over the
// campaigns, against the generator's models (error_model.noise.source thesis or models, with
// noise.scale applied):
//   - per response (N_x, …), split level and candidate term: how often the term is selected —
//     the power for a true term, the false-selection rate for a null one — and the bias and RMSE
//     of its coefficient, an unselected term counting as 0 (what the re-fitted model predicts
//     with), with the mean over the campaigns that selected it beside (the selection bias);
//   - per response and design cell: the re-fitted model's prediction against the true cell
//     value the flights were generated with (after the non-positive policy), bias and RMSE.
// The cell truth is known for every noise source; the coefficient truth only for thesis and
// models (truth_known false otherwise, the term rows then compare with NaN).
//
//   ModelBuildingStudy s = RunModelBuildingStudy(results, scenario, {});   // p < 0.05, split by YF
//   for (const TermRecovery& t : s.terms) t.selected_rate …
//
// Cross-validation of the same models: CrossValidation below. The matrix interpolation in TAV
// (eq. 4.71–4.74) of the identified models is doe/matrix_interpolation_study.h, the CV of the
// Kalman predictors doe/predictor_cross_validation.h.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "doe/campaign_result.h"
#include "doe/scenario.h"
#include "estimation/linear_model/term_selection.h"

namespace vodoe::doe {

struct ModelBuildingOptions {
  estimation::TermSelectionRule rule;  // p < 0.05, Type III, by default
  // The factor to split by; unset: the scenario's yaw-following factor when it is a two-level
  // factor of the design, else no split. An empty string: no split.
  std::optional<std::string> split_by;
  int folds = 4;  // k of the k-fold cross-validation (>= 2)
};

// One candidate term (or the intercept) of one response's model at one split level.
struct TermRecovery {
  std::string response;       // "N_x"
  std::string split_level;    // label of the split factor's level; empty when not split
  std::string term;           // "(Intercept)" or a factor name
  bool truth_in_model = false;
  double truth = 0.0;         // the generator's coefficient (0 for a term it lacks); NaN when unknown
  int campaigns = 0;          // campaigns whose model of this response and level was fitted
  int selected = 0;           // of them, those whose model holds the term (the intercept: all)
  double selected_rate = 0.0;
  double mean = 0.0;          // over the fitted campaigns, 0 where not selected
  double bias = 0.0, rmse = 0.0;
  double mean_when_selected = 0.0;  // NaN when never selected
};

// The re-fitted models' prediction at one design cell.
struct CellPrediction {
  std::string response;
  int design_point = 0;       // 0-based cell
  std::string cell;           // "height=1, tav=0.2, yf=no, light=100"
  double truth = 0.0;         // the coefficient the cell's flights were generated with
  int campaigns = 0;
  double mean = 0.0, bias = 0.0, rmse = 0.0;
};

// Cross-validation of one response's re-fitted models (the validation the thesis lists as future
// work), root mean squares over the campaigns: leave-one-run-out (PRESS, by the hat matrix) and
// k-fold (runs i with i mod k = j held out) errors of the model with the campaign's selected
// terms, the in-sample residual RMS, and the actual error — the model's predictions against the
// fitted terms of the next complete campaign of the same design, an independent campaign the
// simulator flew. The terms are selected once on all runs, not inside each fold, so CV sees
// the coefficients' variance but not the selection's.
struct CrossValidation {
  std::string response;
  std::string split_level;
  std::string scheme;          // "loo" or "kfold"
  int k = 0;                   // runs per model (loo) or folds (kfold)
  double cv_rmse = 0.0, in_sample_rmse = 0.0, actual_rmse = 0.0;
  int campaigns = 0;           // campaigns whose CV error was defined (and a next campaign exists)
};

struct ModelBuildingStudy {
  bool coefficient_truth_known = false;  // noise.source thesis or models
  std::string split_factor;              // empty when not split
  std::string rule;                      // "p<0.05" or "top2"
  int campaigns = 0;                     // complete campaigns used
  int skipped_campaigns = 0;             // incomplete ones (a shard, a failed flight)
  std::vector<TermRecovery> terms;
  std::vector<CellPrediction> cells;
  std::vector<CrossValidation> cross_validation;
  std::vector<std::string> notes;        // responses that could not be fitted, with how often
};

// Empty (campaigns 0) when the scenario has no noise component or no campaign is complete.
// Throws std::invalid_argument for a split factor that is not a two-level factor of the design.
ModelBuildingStudy RunModelBuildingStudy(const CampaignResults& results, const Scenario& scenario,
                                         const ModelBuildingOptions& options);

}  // namespace vodoe::doe
