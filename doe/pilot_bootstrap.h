// The parametric bootstrap of a flown pilot's fitted ANOVA model: what the pilot says about the
// truth of every cell of a two-level factorial (its mean and within-cell variance), drawn as many
// times as the augmentation planner (doe/pilot_augmentation.h) needs to carry the pilot's
// uncertainty into the power of the runs it recommends.
//
//   PilotFit fit = FitPilot(pilot, /*response=*/0, "auto");
//   TruthDraw t = DrawPilotTruth(fit, /*seed=*/1, /*response=*/0, /*draw=*/17);   // t.means[c], t.variances[c]
//
// The fitted model. Cells of the full 2^k design in standard order (first factor fastest), ±1
// (contr.sum) coded rows C_c of the terms, intercept first. The model is the scenario's
// analysis.anova.model resolved on the pilot's cells as the campaign analysis resolves it (auto:
// 2way when estimable with an error df, else main) — the mean structure the campaign ANOVA will
// fit. It predicts the cells the pilot never flew (a fraction): what the pilot says of an unflown
// cell is only what the model assumes. Not the saturated cell means even when every cell was
// flown twice: their draws would carry the pilot's noise into every higher-order interaction (a
// flat prior on 2^k means puts E[interaction²] at the observed square plus σ²/n), a lack of fit
// that inflates the combined campaign's error term (on the thesis 2^4 ×3 pilot: assurance 0.28
// of 6 more flights per cell against 0.32 with the 2way fit). A lack of fit the pilot does show
// stays in the residual variance. OLS: β̂ = G Σ_c n_c ȳ_c C_cᵀ, G = (Σ_c n_c C_cᵀC_c)⁻¹.
// Variances: s²_c with ν_c = n_c − 1 df in every cell flown at least 5 times (ν_c ≥ 4, so that
// the draws of σ²_c have a finite variance); the residual mean square s²_p = RSS/(N − p) with
// ν_p = N − p df in the others (one pooled value; for cell means, the pooled within-cell variance).
//
// One draw (the posterior of the normal linear model under the reference prior p(β, σ²) ∝ 1/σ²,
// Box & Tiao 1973, Bayesian Inference in Statistical Analysis, §2.7 and §2.8; the "parametric
// bootstrap" of the brief is this draw):
//   σ²*_c = s²_c ν_c / X_c,  X_c ~ χ²(ν_c)                  (per cell, independent)
//   σ²*_p = s²_p ν_p / X_p,  X_p ~ χ²(ν_p)                  (one for the pooled cells)
//   β* ~ N(β̂, G (Σ_c n_c σ²*_c C_cᵀC_c) G)                (the sandwich: σ²*_p G when all pooled)
//   μ*_c = C_c β*, for every cell of the full design.
// Hence E[σ²*] = s² ν/(ν − 2) (ν > 2; infinite at ν ≤ 2: a cell flown twice or three times says
// little of its spread, and the draws say so). The χ² variates are Boost.Math quantiles of
// uniforms from Random123 Philox streams keyed by (seed, response, draw), so a draw is the same on
// any thread count and in any order.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimation/linear_model/model_terms.h"

namespace vodoe::doe {

// The flights of a pilot campaign, as the augmentation planner reads them (doe/augment_pilot.h
// builds it from a results file).
struct PilotData {
  std::vector<std::string> factors;                     // two-level factors, scenario order
  std::vector<std::vector<std::string>> level_labels;   // per factor, its two labels
  std::vector<std::string> responses;                   // the named responses
  std::vector<int> cells;                               // per flight: full-design cell (standard order)
  std::vector<double> minutes;                          // per flight: duration, min
  std::vector<std::vector<double>> values;              // [response][flight], finite
  std::string source;                                   // the file, for messages
};

// Per cell of the full 2^k design (standard order, first factor fastest): the level (0/1) of every factor.
std::vector<std::vector<int>> FullDesignLevels(std::size_t factors);

struct PilotFit {
  std::string response;
  std::string model;                 // the resolved "main" / "2way" / "full"
  estimation::ModelTerms terms;
  Eigen::MatrixXd coded;             // cells × p: the ±1 rows C_c of every full-design cell
  Eigen::VectorXd beta;              // β̂ (p)
  Eigen::MatrixXd gram_inverse;      // G (p × p)
  std::vector<int> counts;           // pilot flights per cell
  std::vector<double> cell_means;    // ȳ_c (NaN where n_c = 0)
  std::vector<double> variances;     // s²_c where n_c ≥ 5, else s²_p
  std::vector<int> variance_df;      // ν_c, or ν_p for the pooled cells
  std::vector<bool> own_variance;    // n_c ≥ 5 (and the cell's flights differ)
  double pooled_variance = 0.0;      // s²_p
  int pooled_df = 0;                 // ν_p = N − p
};

// The fit of response `response` of `pilot`. `model_choice` is "auto", "main", "2way" or "full".
// Throws std::invalid_argument (naming the pilot's file, the response and the counts) when the
// pilot has too few flights for the model with an error df, or its values do not vary.
PilotFit FitPilot(const PilotData& pilot, std::size_t response, const std::string& model_choice);

// Weighted least squares on cells: β = G Σ_c sum_c C_cᵀ with G = (Σ_c n_c C_cᵀC_c)⁻¹ (sum_c the total of
// the n_c values of cell c; cells with n_c = 0 ignored): the OLS fit of the runs through their cells.
// `gram_inverse` (optional) receives G.
Eigen::VectorXd CellLeastSquares(const Eigen::MatrixXd& coded, const std::vector<int>& counts, const std::vector<double>& sums,
                                 Eigen::MatrixXd* gram_inverse = nullptr);

struct TruthDraw {
  std::vector<double> means, variances;  // per full-design cell
};

// Draw `draw` of the bootstrap (see the header). Pure function of (fit, seed, response, draw).
TruthDraw DrawPilotTruth(const PilotFit& fit, std::uint64_t seed, std::uint32_t response, std::uint32_t draw);

}  // namespace vodoe::doe
