// The thesis' matrix interpolation in TAV (section 4.3, eq. 4.71–4.74) re-run on every Monte Carlo
// campaign of a run: does an interpolated model recover the true dynamics at each TAV level, and
// is its one-step predictor A − K C stable there? (The thesis' own interpolation is not at TAV 0.2:
// ρ(A − K C) = 1.009, see sim/vo_error/state_space_error.h.)
//
// Per complete campaign, the identified matrices A, B, C, K and Σe of the first method × input
// (FlightResult::ident) of its flights are interpolated in the TAV factor with
// estimation::InterpolateMatrices (an entry is linear when its level means differ by more than
// the threshold, else the mean of every flight), evaluated at every TAV level of the design, and
// compared — when the state-space component is the only error component — with the true model
// seen from the identification input in its minimum-phase form (doe::ReachableModelForInput: the
// stable predictor of the same noise, which the identification converges to) at that TAV, in state-basis-free
// terms (estimation/subspace/model_comparison.h): |eig A| sorted, relative H2 errors of the input
// and noise channels, relative frequency-response error. Without that truth only the stability
// is reported.
//
// State basis. Entry-wise interpolation across flights is only meaningful when every flight's
// realisation is in the same state basis. MOESP / PO-MOESP return the basis in which the
// extended observability matrix is the first n left singular vectors of the (data-weighted)
// projection (estimation/subspace/po_moesp.cc, eq. 3.30): each flight's basis depends on its own
// data, and each singular vector's sign is arbitrary, so the same true system identified on two
// flights gives entries that differ by a change of basis (at least by signs ±1 of rows and columns).
// Two bases are therefore interpolated side by side:
//   - "identified": the matrices as the identification returned them, as the thesis did;
//   - "output": every model first brought to the basis x' = C x in which C = I (possible when the
//     order equals the outputs, 3 × 3 as in the thesis, and C is invertible): A' = C A C⁻¹,
//     B' = C B, K' = C K. That basis is unique — the state is the noise-free output — so flights
//     of one TAV level agree entry by entry up to identification error, and the interpolation
//     interpolates the system, not the bases. (The true matrices, affine in TAV in the generator's
//     basis, are not affine in this one: with three or more TAV levels a line misses them.)
// The held-out-level rows refit the interpolation without one TAV level (when the design has ≥ 3)
// and evaluate it there: the validation at a TAV level not used to fit it.
//
//   MatrixInterpolationStudy s = RunMatrixInterpolationStudy(results, scenario, {});
//   for (const InterpolationLevel& l : s.levels) l.basis, l.tav, l.predictor_stable_rate …
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "doe/campaign_result.h"
#include "doe/scenario.h"
#include "estimation/linear_model/matrix_interpolation.h"
#include "estimation/subspace/model_comparison.h"

namespace vodoe::doe {

struct MatrixInterpolationStudyOptions {
  // An entry is linear in TAV when its level means differ by more than this (the entries' own
  // units, the same for A, B, C, K and Σe). The thesis gives no number; its linear entries
  // (eq. 4.71–4.74) differ between TAV 0.2 and 0.6 by 0.0068 (A₂₃) to 0.66 (K₂₃) and every B
  // entry is constant, which 0.005 reproduces. 0: every entry that varies is linear.
  double mean_difference_threshold = 0.005;
  // If > 0, the range indicator too (see estimation/linear_model/matrix_interpolation.h).
  double range_difference_threshold = 0.0;
  int grid_points = 256;  // frequencies of the relative frequency-response error
};

// The interpolated matrices of one campaign in one basis (InterpolateMatrices of each).
struct InterpolatedModels {
  estimation::MatrixModel A, B, C, K, innovation_cov;
  // The innovation model at factor value x (D = 0).
  estimation::InnovationForm At(double x) const;
};

// The state basis of "output": A' = C A C⁻¹, B' = C B, C' = I, K' = C K, Σe unchanged. Throws
// std::invalid_argument when C is not square or is singular (condition number above 1e12).
IdentResult ToOutputBasis(const IdentResult& model);

// The flights of every campaign of `results` whose run sheet is complete — every run present, in
// run order, completed, and with `identified` its primary identification ok — in campaign order.
// `skipped` (may be null) receives the number of campaigns left out.
std::vector<std::vector<const FlightResult*>> CompleteCampaigns(const CampaignResults& results, bool identified,
                                                                int* skipped = nullptr);

// The method and input of the identification the studies of identified models use: the flights'
// first variant, or the scenario's first method × input for flights analysed before the
// variants existed.
struct PrimaryIdentification {
  std::string method, input;
};
PrimaryIdentification PrimaryIdentificationOf(const FlightResult& flight, const Scenario& scenario);

// Interpolates `models` (one per flight, all ok and of one size) in `tav` (one value per model).
// Throws what estimation::InterpolateMatrices throws (e.g. a single TAV value).
InterpolatedModels InterpolateModels(const std::vector<IdentResult>& models, const std::vector<double>& tav,
                                     const MatrixInterpolationStudyOptions& options);

// One basis × TAV level × (all levels fitted | this level held out), over the campaigns.
struct InterpolationLevel {
  std::string basis;           // "identified" | "output"
  double tav = 0.0;
  bool held_out = false;       // true: fitted on the other TAV levels only
  int campaigns = 0;           // campaigns whose interpolation was built
  int predictor_stable = 0;    // of them, those with ρ(A − K C) < 1 at this TAV
  double predictor_stable_rate = 0.0;
  int a_stable = 0;            // … with ρ(A) < 1
  double a_stable_rate = 0.0;
  double mean_predictor_radius = 0.0;  // mean of ρ(A − K C)
  double mean_linear_entries = 0.0;    // entries of A, B, C, K modelled linearly, mean
  bool truth_known = false;
  // ρ(A − K C) of the true model's minimum-phase form (NaN without truth; < 1 by construction:
  // the generator's own ρ at the thesis' TAV 0.2 is 1.009).
  double true_predictor_radius = 0.0;
  std::vector<double> eig_abs_true;    // |eig A| of the true model, sorted decreasing
  std::vector<double> eig_abs_mean, eig_abs_rmse;  // of the interpolated A, over the campaigns
  // Over the campaigns where defined (interpolated A stable): median relative errors.
  int compared = 0;
  double median_rel_h2_error = 0.0, median_rel_h2_noise_error = 0.0, median_rel_freq_error = 0.0;
};

struct MatrixInterpolationStudy {
  std::string method, input;   // of the interpolated identifications (the first variant)
  std::string tav_factor;      // the design factor interpolated in
  double threshold = 0.0;
  int campaigns = 0;           // complete campaigns with every identification ok
  int skipped_campaigns = 0;   // incomplete, or a failed identification, or a basis unavailable
  bool truth_known = false;
  std::vector<double> tav_levels;
  std::vector<InterpolationLevel> levels;  // basis outer, then fitted / held out, then TAV
  std::vector<std::string> notes;
};

// Empty (campaigns 0, a note saying why) when the TAV factor is not a design factor with at least
// two levels, or no campaign is complete with identified models.
MatrixInterpolationStudy RunMatrixInterpolationStudy(const CampaignResults& results, const Scenario& scenario,
                                                     const MatrixInterpolationStudyOptions& options);

}  // namespace vodoe::doe
