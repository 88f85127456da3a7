// The identification-bias study: how far what a campaign run estimated lies from the truth the
// generator used — bias, spread, RMSE and the quantiles of the error over the flights of each
// design cell and over all of them — for the Allan noise-term fits (thesis section 2.1,
// eq. 2.19) of every axis, and for the identified innovation models of every method × input
// (FlightResult::ident_variants) against the generator's state-space dynamics, in
// state-basis-free terms; with the number of flights each row had to leave out and why.
//
//   std::vector<BiasRow> rows = NoiseTermBias(results);   // N_x … per cell, then pooled
//   rows[0].quantity; rows[0].bias;                       // "N_x", mean(fit − truth)
//   rows[0].error_quantiles.median;                       // median(fit − truth)
//   std::vector<BiasRow> m = IdentificationBias(results);  // eig_abs_1 …, rel_h2_error, …
//   m[0].dropped_unstable;                                // models left out: unstable
//
// Over the flights that completed, whose axis has an Allan deviation (τ not empty) and a finite
// fit, and whose truth is known (doe::AxisNoiseResult::truth_known: the noise component is the
// only error component). Definitions over the n flights used, with e_i = estimate_i − truth_i:
//   mean = Σ estimate_i / n,  bias = Σ e_i / n,  sd = sample standard deviation of e_i (n − 1;
//   within a cell the truth is constant, so it is the spread of the estimates),
//   rmse = sqrt(Σ e_i² / n) (so rmse² = bias² + (n−1)/n · sd²), truth = Σ truth_i / n (the cell's
//   truth; for the pooled row the mean truth over the cells, which differ),
//   error_quantiles = the 5, 25, 50, 75, 95 % quantiles of e_i (doe/sample_quantiles.h:
//   Hyndman–Fan type 7, numpy.percentile's default). Of the error, not of the estimate, so that
//   the pooled row's median is a robust bias although the cells' truths differ; within a cell
//   truth + quantile is the estimate's quantile. The relative errors have truth 0: there the
//   estimate is the error.
// Flights left out, counted per row (the pooled row sums its cells), so that
//   n + dropped_unstable + dropped_failed = the flights of the cell whose truth is known:
//   dropped_unstable — an identified model whose A (ρ(A) ≥ 1: no H2 norm) or Kalman predictor
//     A − K C (ρ ≥ 1) is not stable, whether the identification returned it or failed on it
//     (the predictor check of doe::IdentifyFlightModel); left out of every quantity of its
//     method × input, so that the rows of one variant and cell describe the same models;
//   dropped_failed — no usable value otherwise: the flight did not complete, its Allan analysis
//     or identification failed, or the value is not finite (e.g. eig_abs_i when the identified
//     order differs from the truth's). Noise-term rows have dropped_unstable 0.
// A quantity with no flight of known truth has no rows.
#pragma once

#include <string>
#include <vector>

#include "doe/campaign_result.h"
#include "doe/sample_quantiles.h"

namespace vodoe::doe {

struct BiasRow {
  std::string quantity;   // "N_x", …, "Q_B_z" (the terms of results.noise_model × axes)
  std::string method;     // "allan-fit", "po-moesp", "moesp"
  std::string input;      // "" for the Allan terms (no input signal); "vo_position" | "true_position"
  int cell = -1;          // 0-based design point; -1 for the pooled row over every cell
  double truth = 0.0, mean = 0.0, bias = 0.0, sd = 0.0, rmse = 0.0;  // sd NaN below 2 flights
  SampleQuantiles error_quantiles;  // of estimate − truth; NaN without flights
  int n = 0;              // flights used
  int dropped_unstable = 0;  // flights with known truth left out: unstable model (see above)
  int dropped_failed = 0;    // … no usable value (flight, analysis or identification failed)
};

// Per quantity (ResponseNames order): one row per cell that has a flight with a known truth, in
// design-point order (n = 0 and NaN statistics when every one was dropped), then the pooled row.
std::vector<BiasRow> NoiseTermBias(const CampaignResults& results);

// Per variant (method × input, in the flights' order), per quantity: eig_abs_1 … eig_abs_n
// (|eig A| sorted decreasing against the true model's, when the orders agree), rel_h2_error,
// rel_h2_noise_error (against the minimum-phase truth), rel_h2_noise_error_generator (against the
// generator's K and Σe), rel_freq_error (truth 0: the "estimate" is the relative error itself, so
// bias = its mean and rmse its root mean square), dsigma_B, sigma_G1_max … sigma_G3_max (against
// the same characteristics of the true matrices; dsigma_B = σmax(B) − σmin(B) is not a
// state-basis invariant, so its "bias" mixes the identification's error with the basis the
// method returns — the σ_G peaks and the rest are invariant). Over the completed flights whose
// state-space truth is the whole error (StateSpaceTruth::alone), whose model is not unstable and
// whose value is finite; per cell then pooled, as NoiseTermBias (every cell with a flight of
// known truth has its row). Empty when no flight has a known state-space truth.
std::vector<BiasRow> IdentificationBias(const CampaignResults& results);

// The summary of (estimate, truth) pairs as a BiasRow's numbers (quantity, method, input, cell
// and the dropped counts left for the caller). Throws std::invalid_argument for pairs of different lengths.
BiasRow SummarizeErrors(const std::vector<double>& estimates, const std::vector<double>& truths);

}  // namespace vodoe::doe
