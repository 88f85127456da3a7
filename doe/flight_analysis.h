// The analysis of one simulated flight as the thesis analysed each of its flights: per axis the
// Allan variance of the VO error and the fit of the noise terms (section 2.1), next to the
// generator's true coefficients; then the PO-MOESP innovation model from the VO position to the
// VO error (section 3.1, eq. 3.31), its characteristics (section 3.3) and its steady-state
// complete Kalman predictor run over the same flight (section 3.2, eq. 3.59–3.63 and 3.70).
//
//   sim::FlightRecord record = sim::SimulateFlight(spec, scenario.simulation.flight);
//   FlightResult r = AnalyzeFlight(record, scenario.analysis);
//   r.noise[2].fit.n - r.noise[2].truth.n;           // error of N on axis z
//   if (r.ident.ok) r.ident.sigma_G_max[0];
//
// Details:
//  - The VO error samples are the series, treated as rate data (DESIGN.md conventions, the
//    thesis): σ²(τ) at τ = m / rate with rate = the VO rate the
//    generator used (record.spec.error.rate), 68.27 % chi-squared intervals with the
//    Greenhall–Riley EDF, then FitNoiseModel with the spec's noise model.
//  - truth = the coefficients the generator used for that axis (after the non-positive policy);
//    truth_known only when the noise component is the only error component, since the
//    state-space and physical parts add Allan variance that eq. 2.19 does not describe.
//  - Identification against the truth: with analysis.ident.methods × inputs, one identification
//    per pair (ident_variants, the primary first; u = VO or true position); when the state-space
//    component is the only error component, each is compared with TrueModelForInput
//    (estimation/subspace/model_comparison.h) and the true model's characteristics.
//  - Identification: u = VO position, y = VO error (both T × 3), the spec's method, order,
//    block rows and feedthrough, noise model (K, innovation covariance by prediction error, with
//    its invariant and residual tests). Predictor from its own x̂(0); |y_k − ŷ_k| statistics per
//    output (eq. 3.70 taken per axis). indirect-po-moesp with u = VO position identifies from the
//    true position and converts (the loop u = p + y is known), consistent in closed loop.
//
// Nothing is thrown for a flight that cannot be analysed: an identification that fails (too
// few samples, an input that is not persistently exciting, an unstable predictor A − K C) gives
// ident.ok = false and ident.error; an axis whose Allan analysis cannot run (too few samples for
// the fit) keeps empty τ/ADEV and a zero fit, and the status then reads
// "<flight status>: not analysed: <why>". Otherwise status is sim::FlightStatusName: a flight
// that ended early (collision) is analysed on the samples it has.
//
// campaign and run are the caller's to set (AnalyzeFlight knows only the record); design_point
// and replicate are the record's stream key's (SimulateAndAnalyze sets replicate to the cell's
// replicate in the design instead of the campaign's stream replicate).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "doe/analysis_spec.h"
#include "doe/campaign_result.h"
#include "doe/identification_method.h"
#include "estimation/subspace/model_comparison.h"
#include "sim/flight_simulator.h"

namespace vodoe::doe {

// The result does not depend on the caller's thread settings (Eigen is built with
// EIGEN_DONT_PARALLELIZE, see CMakeLists.txt). The identification methods are built for the call
// (MakeIdentificationMethods with a default context).
FlightResult AnalyzeFlight(const sim::FlightRecord& record, const AnalysisSpec& spec);

// What the identification methods of a flight's analysis are given beside its series.
struct FlightIdentificationContext {
  // One object per analysis.ident.methods entry (MakeIdentificationMethods), shared by every
  // flight of a run; null: built for the call.
  const std::vector<std::unique_ptr<IdentificationMethod>>* methods = nullptr;
  std::string flight{};                     // "c0-r3": in the methods' files and the notes
  std::vector<IdentificationLevel> levels{};  // the run's factor levels
};

// The same with the run's method objects and the flight's labels. A method that is not built in
// (registered or external) and fails adds one line to the flight's notes: "c0-r3: the
// identification mine.vo_position failed: <reason>"; its model is also checked
// (CheckIdentifiedModel: sizes, finite values, Σe positive definite, the method's order).
FlightResult AnalyzeFlight(const sim::FlightRecord& record, const AnalysisSpec& spec,
                           const FlightIdentificationContext& context);

// The noise-term fit of one axis alone (the first half of AnalyzeFlight), for tests and tools.
// Throws std::invalid_argument when the series is too short for the grid or the fit.
AxisNoiseResult AnalyzeAxisNoise(const Eigen::Ref<const Eigen::VectorXd>& error, double rate_hz,
                                 const AnalysisSpec& spec);

// The generator's state-space truth of a flight (FlightResult::state_space_truth).
StateSpaceTruth StateSpaceTruthOf(const sim::VoErrorParameters& error);

// Fills t.K_min_phase and t.innovation_cov_min_phase from t's matrices (the generator's form when
// there is no stable-predictor factor, e.g. Σe = 0). Never throws.
void SetMinimumPhaseTruth(StateSpaceTruth& t);
// An identified model (A, B, C, K, Σe of `ident`, D = 0) as an innovation form.
estimation::InnovationForm InnovationFormOf(const IdentResult& ident);

// The true innovation model from the identification input `input` to y: the generator's
// matrices when `input` is its own input, else the same loop seen from the other signal — the
// generator driven by u = p + y seen from p: (A + BC, B, C, K + B); driven by p seen from
// u = p + y: (A − BC, B, C, K − B). Σe is the same.
estimation::InnovationForm TrueModelForInput(const StateSpaceTruth& truth, IdentInput input);

// TrueModelForInput with the minimum-phase K and Σe: the truth a consistent method converges to.
estimation::InnovationForm ReachableModelForInput(const StateSpaceTruth& truth, IdentInput input);
// Fills the comparison fields of `v` (identified with `input` on outputs y) against the truth;
// NaN and truth_known = false when the identification failed. Never throws.
void CompareWithTruth(IdentVariant& v, const StateSpaceTruth& truth, IdentInput input, const Eigen::MatrixXd& y);

// The identification part alone; never throws (failures are in ok / error). The method
// indirect-po-moesp on an input that is not the loop's is PO-MOESP.
IdentResult IdentifyFlightModel(const Eigen::MatrixXd& vo_position, const Eigen::MatrixXd& vo_error,
                                const AnalysisSpec& spec);
// The closed-loop identification of the model from u = VO position = reference + y (the
// indirect route, estimation::IdentifyThroughReference with F = I) from the true position
// `reference`; never throws.
IdentResult IdentifyFlightModelThroughReference(const Eigen::MatrixXd& reference, const Eigen::MatrixXd& vo_error,
                                                const AnalysisSpec& spec);

}  // namespace vodoe::doe
