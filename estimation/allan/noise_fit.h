// Identification of the thesis' noise terms from a measured Allan variance: a weighted
// least-squares fit of the closed forms (eq. 2.7, 2.10, 2.17, R²τ²/2) that keeps every variance
// non-negative and T_B positive, with standard errors; and the classic IEEE Std 952 slope
// read-outs (N at τ = 1 s, K at τ = 3 s, B from the flat minimum) as a second answer.
//
// Model: σ²(τ) = N²/τ + K²τ/3 + Q_B·g(τ; T_B) + R²τ²/2, g the Gauss–Markov form of eq. 2.17 with
// Q_B = 1. It is linear in θ = (N², K², Q_B, R²) for fixed T_B, so the fit profiles T_B: for each
// T_B on a log grid over [τ_min, τ_max] (then refined by Brent's method on log T_B) θ is the
// non-negative weighted LS solution (exact: every active set of the ≤ 4 coefficients is solved by
// Eigen's column-pivoting QR and the best feasible one kept). The weights are 1/Var(σ̂²) =
// edf / (2 σ²(τ)²) (chi-squared), with σ²(τ) the current model value (iteratively reweighted,
// starting from the measured values), so that low estimates do not get undue weight.
// Standard errors come from the Jacobian of the weighted residuals with respect to
// (N, K, T_B, Q_B, R) at the solution, (JᵀJ)⁻¹, unscaled (the weights are absolute); a term at its
// bound (zero, or T_B at the edge of the τ range) has no standard error (NaN) and is listed in
// `at_bound`. Like every fit of this kind it treats the estimates at different τ as independent,
// which they are not on an overlapping grid; `reduced_chi2` shows how far that matters.
//
//   NoiseFit fit = FitNoiseModel(r, ci, {.model = NoiseModelKind::kNKGM});
//   std::cout << fit.terms.n << " ± " << fit.se.n;
#pragma once

#include <string>
#include <vector>

#include "estimation/allan/allan_confidence.h"
#include "estimation/allan/allan_variance.h"
#include "estimation/allan/noise_terms.h"

namespace vodoe::estimation {

enum class NoiseModelKind {
  kNK,     // "nk":    N, K
  kNKGM,   // "nkgm":  N, K, T_B, Q_B (the thesis' model without R)
  kNKGMR,  // "nkgmr": N, K, T_B, Q_B, R (the thesis' model with R)
};

struct NoiseFitOptions {
  NoiseModelKind model = NoiseModelKind::kNKGM;
  // Points of the log-spaced T_B profile over [τ_min, τ_max] before the Brent refinement.
  // More points find narrow minima; each costs one ≤ 16-subset NNLS solve.
  int t_b_grid_points = 60;
  // Reweighting passes (weights from the model of the previous pass); 1 = weights from the data.
  int reweight_passes = 4;
};

// One standard error per term; NaN where the term is not in the model or sits at its bound.
struct NoiseTermErrors {
  double n = 0.0, k = 0.0, t_b = 0.0, q_b = 0.0, r = 0.0;
};

struct NoiseFit {
  NoiseModelKind model = NoiseModelKind::kNKGM;
  NoiseTerms terms;             // b = f0 = 0 (not fitted)
  NoiseTermErrors se;
  std::vector<std::string> at_bound;  // names of terms held at a bound ("N", "K", "T_B", "Q_B", "R")
  double chi2 = 0.0;            // Σ w_i (σ̂²_i − σ²(τ_i))² at the solution
  int dof = 0;                  // number of τ minus free parameters
  double reduced_chi2 = 0.0;    // chi2 / dof (NaN when dof ≤ 0)
  std::vector<double> model_avar;  // fitted σ²(τ_i)
};

// Fits `avar` (at `tau`, each with `edf` degrees of freedom). Throws std::invalid_argument when
// the sizes differ, fewer τ than parameters are given, or a value is not positive and finite.
NoiseFit FitNoiseModel(const std::vector<double>& tau, const std::vector<double>& avar,
                       const std::vector<double>& edf, const NoiseFitOptions& options = {});
NoiseFit FitNoiseModel(const AllanResult& result, const AllanIntervals& intervals,
                       const NoiseFitOptions& options = {});

// IEEE Std 952 (Annex C) read-outs on the Allan deviation σ(τ): the line of slope −1/2 through the
// point whose local log-log slope is closest to −1/2 gives N = σ(1 s); slope +1/2 gives
// K = σ(3 s); the minimum gives B = σ_min / √(2 ln 2 / π) (the floor of eq. 2.13). A read-out is
// `found` only when a local slope lies within `slope_tolerance` of the target (±0.15 by default)
// or, for B, when the minimum is interior.
struct SlopeReadout {
  double value = 0.0;
  double tau = 0.0;  // where it was read
  bool found = false;
};
struct SlopeReadouts {
  SlopeReadout n, k, b;
};
SlopeReadouts ReadSlopes(const AllanResult& result, double slope_tolerance = 0.15);

// "nk" / "nkgm" / "nkgmr" and back; the parser throws std::invalid_argument naming the word.
std::string NoiseModelName(NoiseModelKind model);
NoiseModelKind ParseNoiseModel(const std::string& name);

}  // namespace vodoe::estimation
