// The plain results of a campaign run (`vodoe run`): what the per-flight analysis found on each
// simulated flight, next to the truth the generator used, and the campaign-level ANOVA of every
// response, for every Monte Carlo replicate of the whole campaign. Value types only: the runner
// (doe/campaign_runner.h) fills them, the store (results/campaign_store.h) writes and reads them,
// the report (results/report.h) draws them.
//
// Indices: a campaign run has `campaigns` Monte Carlo replicates of the scenario's design (each a
// whole campaign, every run of the run sheet once); a flight is one (campaign, run) unit. Its
// random streams are keyed (seed, design_point, campaign * design replicates + run replicate),
// so every flight is a pure function of the scenario, the seed and its indices: the results are
// identical on any number of threads, shards or ranks.
//
//   std::vector<FlightResult> flights = RunFlights(scenario, design, {.campaigns = 100}, {}, {});
//   flights[i].noise[0].fit.n - flights[i].noise[0].truth.n;        // error of N on axis x
//   std::vector<CampaignAnova> anova = AnalyzeCampaigns(scenario, design, flights);
//   anova[c].responses[j].sources[k].p;                              // campaign c, response j
#pragma once

#include <array>
#include <complex>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "doe/design.h"
#include "estimation/allan/noise_fit.h"
#include "estimation/allan/noise_terms.h"
#include "estimation/ingest/relative_pose_error.h"
#include "estimation/ingest/trajectory_error.h"
#include "estimation/linear_model/anova.h"

namespace vodoe::doe {

inline constexpr int kAxes = 3;                      // x, y, z
inline constexpr std::array<const char*, kAxes> kAxisNames = {"x", "y", "z"};

// The Allan analysis of one axis of one flight's VO error (thesis section 2.1).
struct AxisNoiseResult {
  estimation::NoiseTerms truth;    // the generator's coefficients (after the non-positive policy)
  bool truth_known = false;        // the noise component is the only error component
  estimation::NoiseTerms fit;      // the fitted terms (model of the scenario's analysis)
  estimation::NoiseTermErrors se;  // their standard errors (NaN at a bound)
  double reduced_chi2 = 0.0;
  // Goodness of fit and model choice (estimation/allan/noise_fit.h): the model fitted on this
  // axis (with analysis.noise_model auto, the one chosen by AICc), the terms held at a bound
  // (estimation::kBoundN | kBoundK | …), χ² on dof, the reduced χ² above which the model does
  // not describe the data and whether it does not, how the standard errors were computed
  // (true: with the covariance of the correlated τ estimates), and with auto the AICc of nk,
  // nkgm, nkgmr (NaN otherwise or where a candidate could not be fitted).
  estimation::NoiseModelKind model = estimation::NoiseModelKind::kNKGM;
  int at_bound = 0;
  double chi2 = 0.0;
  int dof = 0;
  double misfit_threshold = std::numeric_limits<double>::quiet_NaN();
  bool misfit = false;
  // The fitted curve leaves the data's pointwise 99.9 % envelope (estimation/allan/noise_fit.h);
  // where, and σ_fit/σ̂ there. Not stored in results files (misfit is).
  bool point_misfit = false;
  double worst_point_tau = std::numeric_limits<double>::quiet_NaN();
  double worst_point_ratio = std::numeric_limits<double>::quiet_NaN();
  bool se_correlated = false;
  std::array<double, 3> aicc = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN(),
                                std::numeric_limits<double>::quiet_NaN()};
  // The overlapping Allan deviation the fit used, with its 68 % interval.
  std::vector<double> tau, adev, ci_low, ci_high;
};

// The identified 3x3 innovation model of one flight (thesis section 3.1-3.3).
struct IdentResult {
  bool ok = false;                 // false: identification failed; `error` says why
  std::string error;
  int order = 0;
  Eigen::MatrixXd A, B, C, K, innovation_cov;
  Eigen::VectorXd singular_values;
  std::vector<std::complex<double>> eig_A;
  double dsigma_B = 0.0;                        // σ_max(B) − σ_min(B)
  std::array<double, kAxes> sigma_G_max{};      // peak of each singular value of G(e^{jω})
  double e_max = 0.0;                           // max_t ‖y(t)‖
  // eq. 3.70 on the flight itself: mean and standard deviation of |y − ŷ| of the steady-state
  // complete predictor, per output.
  std::array<double, kAxes> predictor_abs_mean{}, predictor_abs_std{};
  // The noise model's checks on the flight (estimation/subspace/subspace_identification.h), per
  // output: Σe_ii over the power of the predictor's own residuals (the invariant: 1 to rounding),
  // the Ljung–Box p-value of the residuals' whiteness and the p-value of their correlation with
  // past inputs (residual_tests.h); NaN where not computed. noise_consistent: false when a ratio
  // is more than 5 % from 1 (the model is marked, and the bias study leaves it out); true where the
  // check passed or was not made (a noise-free model, a file of vodoe before the check).
  static constexpr double kNotComputed = std::numeric_limits<double>::quiet_NaN();
  std::array<double, kAxes> innovation_cov_ratio{kNotComputed, kNotComputed, kNotComputed};
  std::array<double, kAxes> ljung_box_p{kNotComputed, kNotComputed, kNotComputed};
  std::array<double, kAxes> input_correlation_p{kNotComputed, kNotComputed, kNotComputed};
  bool noise_consistent = true;
};

// The trajectory error of a logged flight's aligned VO against its MOCAP, as the VO community
// reports it (estimation/ingest/trajectory_error.h): computed by `vodoe analyze`, not for
// simulated flights (computed = false, whose ATE is NaN).
struct TrajectoryErrorResult {
  bool computed = false;
  estimation::ErrorStatistics ate;                // m: ‖VO − MOCAP‖ after the alignment
  // deg: evo's rotation APE (angle of (R_a R_vo)ᵀ R_mocap per pair, estimation/ingest/trajectory_error.h)
  // after the alignment; count 0 (NaN statistics) when a log has no orientation.
  estimation::ErrorStatistics rotation_deg;
  // The scale c of a Sim(3) (Umeyama) alignment of the VO onto the MOCAP positions on the pairs the
  // flight's alignment was fitted on, whatever that alignment is — evo's "Scale correction" of
  // `evo_ape -as`: c < 1 means the VO overestimates distances. NaN when it cannot be fitted
  // (fewer than 3 pairs, collinear).
  double sim3_scale = std::numeric_limits<double>::quiet_NaN();
  // The fraction of the analysed series' samples that lie between VO samples (resampling across
  // missing frames, estimation::kInterpolatedWeight) rather than on one; 0 when not resampled.
  double interpolated_fraction = 0.0;
  std::vector<estimation::RelativeError> rpe;     // per sub-trajectory length; empty: no orientations
  // evo_rpe's relative pose errors (ingest.evo_rpe: per delta setting, per pose relation, in the
  // manifest's order); empty when none was asked for or a log has no orientations.
  std::vector<estimation::RelativePoseErrorResult> evo_rpe;
};

// The generator's state-space error dynamics of a flight (thesis eq. 4.71–4.74 evaluated at the
// flight's TAV): x(t+1) = A x + B u_gen + K e, y = C x + e, e ~ N(0, Σe), u_gen the generator's
// input (error_model.state_space.input). Empty matrices when the scenario has no state-space
// component.
struct StateSpaceTruth {
  bool present = false;      // the state-space component is used
  bool alone = false;        // … and is the only error component: the dynamics are all of y
  double tav = 0.0;          // the factor value the matrices were evaluated at
  std::string generator_input = "vo_position";  // "vo_position" | "true_position"
  Eigen::MatrixXd A, B, C, K, innovation_cov;
  // The minimum-phase innovations form of the same noise (estimation/subspace/minimum_phase_form.h):
  // the K and Σe that a method fitted to data can reach (equal to K, Σe when A − K C is stable; the
  // thesis' TAV 0.2 model has ρ(A − K C) = 1.009). The noise channel is scored against it.
  Eigen::MatrixXd K_min_phase, innovation_cov_min_phase;
};

// One identification of a flight (one method × input of analysis.ident) and, when the truth is
// known (StateSpaceTruth::alone), its state-basis-free comparison with the true model for that
// input (estimation/subspace/model_comparison.h) and the characteristics of the true model.
struct IdentVariant {
  std::string method;        // "po-moesp" | "moesp"
  std::string input;         // "vo_position" | "true_position"
  IdentResult ident;
  bool truth_known = false;  // the comparison below was computed (NaN otherwise)
  std::vector<double> eig_abs, eig_abs_true;  // |eig A| sorted decreasing
  // rel_h2_noise_error: the noise channel against the reachable (minimum-phase) truth;
  // rel_h2_noise_error_generator: against the generator's own K and Σe.
  double rel_h2_error = 0.0, rel_h2_noise_error = 0.0, rel_h2_noise_error_generator = 0.0, rel_freq_error = 0.0;
  double dsigma_B_true = 0.0;
  std::array<double, kAxes> sigma_G_max_true{};
  double e_max_true = 0.0;   // of the flight's y, as e_max (the same samples)
};

// One flight (simulated or logged) and its analysis.
struct FlightResult {
  std::string name;          // logged: the manifest's flight name; simulated: empty (FlightName labels it)
  int campaign = 0;          // 0-based Monte Carlo replicate of the campaign
  int run = 0;               // 1-based run of the run sheet
  int design_point = 0;      // 0-based cell
  int replicate = 0;         // 0-based replicate of the cell inside the design
  std::string status;        // sim::FlightStatusName
  double duration = 0.0;     // s flown
  double tracking_rms = 0.0; // m
  int vo_samples = 0;
  std::array<AxisNoiseResult, kAxes> noise;
  IdentResult ident;         // the primary identification (first method × first input)
  TrajectoryErrorResult trajectory;
  // What the ingest of a logged flight did that the user should know (repeated timestamps
  // dropped, samples not associated, rate warnings), one note a line; empty for simulated flights.
  std::string notes;
  StateSpaceTruth state_space_truth;
  // Every method × input of analysis.ident, methods outer, the primary first (its IdentResult
  // equals `ident`); empty for flights analysed before the variants existed, or logged flights.
  std::vector<IdentVariant> ident_variants;
};

// The flight's name, or for a simulated flight "c<campaign>-r<run>" (campaign 0-based, run the run
// sheet's 1-based number, as everywhere: README, "Files and indices"), e.g. "c0-r3".
std::string FlightName(const FlightResult& flight);

// The names of the per-flight responses the campaign ANOVA analyses, in this order:
// N_x, N_y, N_z, K_x, …, Q_B_z (noise terms of the fitted model; every term of nkgmr for auto,
// a term the chosen model of a flight lacks being 0), then dsigma_B, sigma_G1_max, sigma_G2_max,
// sigma_G3_max, e_max (model characteristics).
std::vector<std::string> ResponseNames(estimation::NoiseModelKind model);
// The value of response `index` (of ResponseNames) for a flight; NaN when it is missing
// (identification failed).
double ResponseValue(const FlightResult& flight, estimation::NoiseModelKind model, std::size_t index);

// The ANOVA of one response over the runs of one campaign.
struct ResponseAnova {
  std::string response;
  bool ok = false;           // false: not analysable (a missing value, no error df); `error` says why
  std::string error;
  std::vector<estimation::AnovaRow> sources;
  estimation::AnovaRow residual;
  estimation::AnovaRow total;  // corrected total: ss, df (NaN in files written before it was stored)
  // The Box–Cox λ the response was transformed with (analysis.anova.transform boxcox); NaN
  // for none and log.
  double lambda = std::numeric_limits<double>::quiet_NaN();
};

struct CampaignAnova {
  int campaign = 0;
  std::vector<ResponseAnova> responses;  // in ResponseNames order
};

// The campaign ANOVAs of every response under one transform (doe/anova_transforms.h).
struct TransformedAnova {
  std::string transform;                 // "none" | "log" | "boxcox"
  std::vector<CampaignAnova> anova;      // as CampaignResults::anova
};

// Everything `vodoe run` produced.
struct CampaignResults {
  std::string scenario_name;
  std::string scenario_text;     // the YAML, for provenance
  std::uint64_t seed = 1;
  Design design;
  int campaigns = 1;             // Monte Carlo replicates of the whole campaign
  estimation::NoiseModelKind noise_model = estimation::NoiseModelKind::kNKGM;
  std::string anova_model;       // "main", "2way" or "full": the terms of every ANOVA
  int shard_index = 0, shard_count = 1;  // which flights this file holds (flight i: i % count == index)
  // flight.reuse of the run: "none" (every flight flown) or "cell" (replicates of a design point
  // share a flight path per block of flight_reuse_block stream replicates, 0 = one for the run,
  // each with its own VO error); "none" for logged campaigns and files without the attribute.
  std::string flight_reuse = "none";
  int flight_reuse_block = 0;
  std::string vodoe_version;
  std::vector<FlightResult> flights;   // sorted by (campaign, run)
  std::vector<CampaignAnova> anova;    // one per complete campaign, sorted; empty in a partial shard
  std::string anova_transform = "none";  // analysis.anova.transform of `anova`
  // The same ANOVAs under none, log and boxcox side by side (empty when not computed: a
  // partial shard, a logged campaign, a file of before).
  std::vector<TransformedAnova> anova_transforms;
};

}  // namespace vodoe::doe
