// Cross-validation of the identified Kalman predictors (the validation the thesis lists as future
// work, issue 10 part 3): is the one-step prediction error of a predictor on its own flight what
// it makes on a flight it was not identified on?
//
// Two schemes, over the complete campaigns of a run:
//   - "flight": the steady-state complete predictor (eq. 3.59–3.63) of the model identified on
//     flight i is run on a held-out flight j of the same design cell — another replicate of the
//     cell in the same campaign when the design has replicates, else the same run of the previous
//     complete campaign — beside flight j's own predictor on flight j (in-sample);
//   - "tav_level" (designs with ≥ 3 TAV levels): the models of one campaign interpolated in TAV
//     (doe/matrix_interpolation_study.h, output basis C = I when every model allows it, else the
//     identified one) without the flights of one TAV level, evaluated at that level and run on its
//     flights, beside the interpolation fitted on every level (in-sample).
// Each with the error of the true model's predictor on the same flights when the truth is known
// (the state-space component alone): the predictor of its minimum-phase innovations form
// (doe::ReachableModelForInput — the generator's own K where its A − K C is stable, the stable
// spectral factor where not, as at the thesis' TAV 0.2), the floor a perfect identification reaches.
//
// The error is E_abs of eq. 3.70 — E_abs(t) = ‖y(t) − ŷ(t)‖₂ — averaged over the flight (response
// "E_abs"), and per output axis |y_k(t) − ŷ_k(t)| (responses "E_abs_x" … as IdentResult's
// predictor_abs_mean), then averaged over the (model, flight) pairs. Every predictor starts from
// x_p(0) = 0 (the generator's state starts at rest; a held-out flight has no estimate of its own),
// so the in-sample values differ slightly from IdentResult::predictor_abs_mean, which starts from
// the identification's estimated x(0). A pair whose held-out predictor is unstable (an interpolated
// A − K C with ρ ≥ 1) is left out of the means and counted.
//
// The flights' series are not in the results file, so the held-out flights are flown again: each
// flight is a pure function of (scenario, seed, campaign, run) (doe/campaign_runner.h), so the
// re-flown series are the ones the stored models were identified on. That costs one simulated
// flight per test flight; `max_campaigns` bounds it.
//
//   PredictorCrossValidation cv = RunPredictorCrossValidation(results, scenario, {.max_campaigns = 4});
//   for (const PredictorValidation& v : cv.rows) v.held_out / v.in_sample …
#pragma once

#include <string>
#include <vector>

#include "doe/campaign_result.h"
#include "doe/campaign_runner.h"
#include "doe/flight_reuse.h"
#include "doe/matrix_interpolation_study.h"
#include "doe/scenario.h"

namespace vodoe::doe {

struct PredictorCrossValidationOptions {
  // Campaigns whose flights are flown again as held-out data (the first complete ones after the
  // one that gives the models); 0: all. Each costs one campaign's simulated flights.
  int max_campaigns = 4;
  int threads = 0;  // OpenMP threads over the re-flown flights; 0: the OpenMP default
  MatrixInterpolationStudyOptions interpolation;  // the TAV interpolation of "tav_level"
};

struct PredictorValidation {
  std::string response;        // "E_abs" (eq. 3.70) or "E_abs_x", "E_abs_y", "E_abs_z"
  std::string scheme;          // "flight" | "tav_level"
  int k = 0;                   // flight: 1 held-out flight per model; tav_level: the TAV levels, one held out at a time
  double held_out = 0.0;       // m: mean E_abs of the held-out predictors
  double in_sample = 0.0;      // m: mean E_abs of the in-sample predictors on the same flights
  double truth = 0.0;          // m: of the true model's predictor on the same flights; NaN when unknown
  int pairs = 0;               // (model, flight) pairs in the means
  int unstable = 0;            // pairs left out: held-out predictor unstable
  int campaigns = 0;           // test campaigns with at least one pair
};

struct PredictorCrossValidation {
  std::string method, input;   // the identifications validated (the first variant)
  std::string held_out_flight; // "replicate" | "previous campaign"
  std::string tav_basis;       // basis of the "tav_level" interpolation; empty without that scheme
  int campaigns = 0;           // test campaigns flown again
  int flights_flown = 0;
  std::vector<PredictorValidation> rows;  // flight then tav_level; E_abs, E_abs_x, _y, _z each
  std::vector<std::string> notes;
};

// Empty rows (and a note) when the run has fewer than two complete campaigns and no replicates,
// or no identified models. Throws std::invalid_argument for max_campaigns < 0, and what the flight
// setup throws for a scenario that cannot be flown.
PredictorCrossValidation RunPredictorCrossValidation(const CampaignResults& results, const Scenario& scenario,
                                                     const PredictorCrossValidationOptions& options);

// E_abs (eq. 3.70) of the complete predictor of `model` (A, B, C, K, D = 0) on (u, y) from
// x_p(0) = 0: element 0 the mean of ‖y − ŷ‖₂, then the mean of |y_k − ŷ_k| per output. NaN
// everywhere when A − K C is not stable.
std::vector<double> PredictorAbsoluteErrors(const estimation::InnovationForm& model, const Eigen::MatrixXd& u,
                                            const Eigen::MatrixXd& y);

}  // namespace vodoe::doe
