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
// Standard errors. The estimates at neighbouring τ share most of their samples and are strongly
// correlated, so (JᵀWJ)⁻¹ — what a weighted fit of independent points would report — is too
// small (K's by a factor ~1.9 on simulated flights). Given the Allan estimate itself (its m,
// length, rate and estimator), the fit computes the covariance C of the estimates under the
// fitted model (estimation/allan/allan_covariance.h, exact for Gaussian noise) and reports the
// sandwich covariance of the weighted LS estimator,
//   Cov(θ̂) = (JᵀWJ)⁻¹ JᵀW C W J (JᵀWJ)⁻¹,     J = ∂σ²(τ_i)/∂(N, K, T_B, Q_B, R),
// (the estimator is kept — its point estimates are the thesis' — and only its uncertainty is
// corrected; a GLS fit with C⁻¹ would be more efficient but, with neighbours correlated up to
// 0.9 and a model that may be wrong, it is known to fit below all the points, Peelle's puzzle).
// se_method says which was used: "correlated", or "independent" (the list form of
// FitNoiseModel, which has no series length, and series beyond kAllanCovarianceMaxLength).
// A term at its bound (zero, or T_B at the edge of the τ range) has no standard error (NaN), is
// listed in `at_bound` and flagged in BoundMask.
//
// Goodness of fit. chi2 = Σ w_i (σ̂²_i − σ²(τ_i))² with the fit's weights. Under the fitted
// model it is distributed as a quadratic form of correlated Gaussians, approximated by
// Satterthwaite's scaled g·χ²_h with the exact mean tr(PΣ̃) and variance 2tr((PΣ̃)²)
// (Σ̃ = W^{1/2} C W^{1/2}, P the residual projection of the weighted fit; independent τ give
// g = 1, h = dof). The fit is a misfit (`misfit`, the one-line warning of the tools) when chi2
// exceeds the 99.9 % point of that distribution, or when the fitted curve leaves the pointwise
// envelope of the data: at some τ, ν σ̂²/σ²(τ) outside the two-sided 1 − 0.001/n interval of
// χ²_ν (ν the estimate's EDF, Bonferroni over the n τ) — a test against the data alone that no
// extra term loosens, where the χ² test weighs with the fitted model's covariance (a rate ramp's
// inflates it: an nkgmr curve 8× off at long τ passed with reduced χ² 30, issue 21). `misfit_threshold` is that point divided by
// dof, on the scale of reduced_chi2. Why 99.9 %: a campaign fits thousands of axes, and a 1 %
// or 5 % level would flag tens of correctly modelled flights; the estimates at long τ have few
// degrees of freedom and heavier tails than the Gaussian approximation, which costs a further
// factor of a few in false alarms (measured by tests/estimation/allan_fit_honesty_test.cc: on
// 600 simulated thesis-length flights whose truth is the fitted nk model, 3 axes (0.5 %) are
// flagged), while a model that misses the data by 2× over a decade of τ gives reduced χ² of
// 40–700 there (173 on the EuRoC log of issue 13).
//
// Nesting. nk ⊂ nkgm ⊂ nkgmr, and a model never fits worse than the one it contains: where the
// reweighted fit from the data ends with a higher χ² than the nested model's (each χ² weighs with
// its own model, so this happens — T_B at the edge of the τ range on real VIO errors), the fit is
// started again from the nested model's solution, and the nested solution itself (its extra term
// at 0, at its bound) is kept when still better. So χ²(nkgmr) ≤ χ²(nkgm) ≤ χ²(nk) on every axis.
//
// Model choice (NoiseModelKind::kAuto). Every candidate nk, nkgm, nkgmr is fitted and the one of
// smallest AICc kept among those that are not a misfit (all of them when every one is, and the
// chosen fit then says misfit). Why AICc: there are 10–20 τ for up to 5 parameters (n/k < 40, where AIC's
// bias is not negligible; Hurvich & Tsai, Biometrika 76, 1989; Burnham & Anderson, Model
// Selection and Multimodel Inference, 2002, §2.4); the candidates are nested, so a likelihood-
// ratio test would need a chain of tests and a level; BIC's log n penalty is meant for n → ∞
// with the true model among the candidates, not for a short flight whose error may be none of
// them. The correlated τ carry the information of only n_eff = EffectiveCount(C) independent
// points (about 5 of the 10 octave τ of a 1600-sample flight), so χ² overstates the evidence by
// ĉ = n / n_eff; the score is the quasi-likelihood AICc of Burnham & Anderson §6.2,
//   AICc = χ²/ĉ + 2k + 2k(k+1)/(n − k − 1),
// with one ĉ for all candidates, from the most general model fitted (their rule), k the
// model's parameters. The small-sample term keeps n: with n_eff in it (n_eff − k − 1 ≤ 0 for
// 4–5 parameters on a thesis flight) no Gauss–Markov model could ever be chosen, while ĉ already
// scales the evidence to n_eff points. A candidate with n − k − 1 ≤ 0 has AICc = ∞.
// `candidates` holds every candidate's scores; the chosen fit is the result. (A fixed model's
// `aicc` uses its own ĉ, for information.)
//
//   NoiseFit fit = FitNoiseModel(r, ci, {.model = NoiseModelKind::kNKGM});
//   std::cout << fit.terms.n << " ± " << fit.se.n;
//   if (fit.misfit) std::cout << NoiseFitWarning(fit);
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
  kAuto,   // "auto":  the candidate of smallest AICc (see above); NoiseFit::model is the one chosen
};

struct NoiseFitOptions {
  NoiseModelKind model = NoiseModelKind::kNKGM;
  // Points of the log-spaced T_B profile over [τ_min, τ_max] before the Brent refinement.
  // More points find narrow minima; each costs one ≤ 16-subset NNLS solve.
  int t_b_grid_points = 60;
  // Reweighting passes (weights from the model of the previous pass); 1 = weights from the data.
  int reweight_passes = 4;
  // Upper-tail probability of the misfit test (see the header); 0.001 = the 99.9 % point.
  double misfit_probability = 1e-3;
  // With an AllanResult: the correlated standard errors (false: treat the τ as independent, the
  // behaviour before issue 13, for comparisons).
  bool correlated_errors = true;
};

// Bits of NoiseFit::BoundMask (and of the stored at_bound of doe::AxisNoiseResult).
inline constexpr int kBoundN = 1, kBoundK = 2, kBoundTB = 4, kBoundQB = 8, kBoundR = 16;

// One candidate of the automatic model choice.
struct NoiseModelScore {
  NoiseModelKind model = NoiseModelKind::kNK;
  double chi2 = 0.0;
  int dof = 0;
  double reduced_chi2 = 0.0;
  double effective_points = 0.0;
  double aicc = 0.0;         // +inf when n_eff − k − 1 ≤ 0
  bool misfit = false;
};

// One standard error per term; NaN where the term is not in the model or sits at its bound.
struct NoiseTermErrors {
  double n = 0.0, k = 0.0, t_b = 0.0, q_b = 0.0, r = 0.0;
};

struct NoiseFit {
  NoiseModelKind model = NoiseModelKind::kNKGM;  // the model fitted (never kAuto: the chosen one)
  bool automatic = false;       // chosen by kAuto among `candidates`
  NoiseTerms terms;             // b = f0 = 0 (not fitted)
  NoiseTermErrors se;
  std::string se_method = "independent";  // "correlated" (sandwich with C) or "independent"
  std::vector<std::string> at_bound;  // names of terms held at a bound ("N", "K", "T_B", "Q_B", "R")
  double chi2 = 0.0;            // Σ w_i (σ̂²_i − σ²(τ_i))² at the solution
  int dof = 0;                  // number of τ minus free parameters
  double reduced_chi2 = 0.0;    // chi2 / dof (NaN when dof ≤ 0)
  double misfit_threshold = 0.0;  // reduced χ² above which the model does not describe the data
  // The pointwise envelope (see the header): true when the fitted curve leaves some estimate's
  // two-sided 99.9 %/n interval; worst_point_* the τ of the smallest p and σ_fit/σ̂ there.
  bool point_misfit = false;
  double worst_point_tau = 0.0, worst_point_ratio = 0.0;
  bool misfit = false;          // reduced_chi2 > misfit_threshold, or point_misfit
  double effective_points = 0.0;  // n_eff of the τ estimates (n when C is not known)
  double aicc = 0.0;
  std::vector<NoiseModelScore> candidates;  // kAuto: nk, nkgm, nkgmr in this order; else empty
  std::vector<double> model_avar;  // fitted σ²(τ_i)

  int BoundMask() const;        // kBoundN | kBoundK | … of at_bound
};

// "nkgm does not describe the data: reduced chi2 173 > 3.2 (99.9 % point)" — the one-line
// warning of tables and reports, without a trailing period; empty when the fit is not a misfit.
std::string NoiseFitWarning(const NoiseFit& fit);
// The same from stored numbers (doe::AxisNoiseResult keeps these, not the NoiseFit).
std::string NoiseFitWarning(NoiseModelKind model, double reduced_chi2, double threshold);
std::string NoiseFitWarning(NoiseModelKind model, double reduced_chi2, double threshold, bool point_misfit,
                            double worst_ratio, double worst_tau);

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

// "nk" / "nkgm" / "nkgmr" / "auto" and back; the parser throws std::invalid_argument naming the word.
std::string NoiseModelName(NoiseModelKind model);
NoiseModelKind ParseNoiseModel(const std::string& name);

}  // namespace vodoe::estimation
