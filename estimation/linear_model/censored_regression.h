// The left-censored normal linear model (Tobin 1958's "Tobit"), fitted by maximum likelihood, and
// its Type III likelihood-ratio test of every ANOVA source — for responses held at a lower bound
// in a share of the runs, such as a fitted noise coefficient (N, K) that the Allan fit puts at its
// bound 0 when the flight is too short to see it.
//
// Model: y*_i = x_i' β + σ ε_i, ε_i ~ N(0, 1); observed y_i = y*_i when y*_i > c_i, and y_i = c_i
// (censored) otherwise. Log-likelihood (Amemiya, Advanced Econometrics, 1985, eq. 10.2.5):
//   ℓ = Σ_uncensored [−½ log 2π − log σ − ½ ((y_i − x_i'β)/σ)²] + Σ_censored log Φ((c_i − x_i'β)/σ).
// It is maximised in Olsen's parametrisation δ = β/σ, θ = 1/σ (Olsen, "Note on the uniqueness of
// the maximum likelihood estimator for the Tobit model", Econometrica 46(5), 1978), in which ℓ is
// globally concave, by Newton's method with the analytic gradient and Hessian and step halving,
// on the values divided by their spread (β, σ and ℓ mapped back: the fit is scale-equivariant,
// and Newton on raw values of 1e-4 stalled on an ill-conditioned Hessian);
// with λ(u) = φ(u)/Φ(u) the inverse Mills ratio and u_i = θ c_i − x_i'δ, per run
//   uncensored: g_δ = r_i x_i, g_θ = 1/θ − r_i y_i (r_i = θ y_i − x_i'δ), H = −[x x', −y x; −y x', 1/θ² + y²];
//   censored:   g_δ = −λ x_i, g_θ = λ c_i, H = h [x x', −c x; −c x', c²], h = −λ (u + λ) ∈ (−1, 0).
// The MLE does not exist when the censored runs can be separated from the others by the model
// (e.g. a cell of the design whose runs are all at the bound: its mean goes to −∞); the fit then
// reports converged = false with the reason, and the test does not claim a p-value.
//
// Type III test. Term t is tested by the likelihood ratio LR_t = 2 (ℓ_full − ℓ_{−t}) of the model
// without t's effect-coded columns (the Type III hypothesis of sum-to-zero coding, as for the F
// test), expressed on the F scale: F_t = (exp(LR_t / n) − 1) · df_E / df_t against F(df_t, df_E).
// Without censored runs the Gaussian LR is n log(1 + df_t F / df_E), so this is exactly the ANOVA
// F test (and its small-sample exactness) there; with censoring it is the LR test with the same
// small-sample scale, instead of the χ²(df_t) limit that is liberal with 5 error df.
//
// With a scale model (log σ_i = z_i'γ, heteroscedastic_censored_regression.h) every fit, full and
// reduced, has the same Z. Where the F scale is not small-sample exact (censoring, unequal spreads,
// 5 error df) the reference distribution can be a parametric bootstrap instead (Efron & Tibshirani,
// An Introduction to the Bootstrap, 1993, §16.4; for the LR test Davison & Hinkley 1997, §4.2.3):
// for term t, B data sets drawn under its reduced fit (β̂₀, σ̂₀ᵢ) — latent y*_i = x_i'β̂₀ + σ̂₀ᵢ ε_i,
// censored at c_i —, both models refitted to each, and p = (1 + #{LR* ≥ LR} + failed)/(1 + B): a
// draw whose full or reduced refit has no maximum counts as exceeding LR, so p stays a valid
// (conservative) p-value whatever made the draw fail, and `failed_draws` says how many there were.
// The standard normals ε come from the caller (keyed streams, so p is the same on any thread count).
//
//   CensoredFit fit = FitLeftCensored(X, y, limits);     // y_i ≤ limits_i: censored at limits_i
//   CensoredAnova test = CensoredTypeIII(model, y, limits);   // test.p[t], test.f[t], test.lr[t]
//   CensoredAnova boot = CensoredTypeIII(model, y, limits, {}, {.scale_design = Z, .bootstrap = 199,
//                                        .normals = [&](std::size_t t) { return draws_of(t); }});
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimation/linear_model/anova.h"

namespace vodoe::estimation {

struct CensoredFitOptions {
  // Newton stops when its decrement g'(−H)⁻¹g / 2 — the gain in ℓ the quadratic model still
  // promises — is below this (ℓ units; the LR tests compare ℓ to ~1e-9).
  double decrement_tolerance = 1e-13;
  // Iterations before the fit is declared not converged (Newton on a concave ℓ takes < 30).
  int max_iterations = 200;
  // σ below this fraction of the uncensored values' spread is taken as a diverging fit (the
  // censored runs separated: ℓ unbounded).
  double min_scale_ratio = 1e-8;
};

struct CensoredFit {
  bool converged = false;
  std::string error;                // why not
  Eigen::VectorXd beta;             // coefficients on the columns of X
  double sigma = 0.0;               // scale
  double log_likelihood = 0.0;
  int iterations = 0;
  int censored = 0;                 // runs at their limit
};

// ML fit of the left-censored model. A run is censored when y_i ≤ limits_i (then y_i is taken as
// limits_i). Throws std::invalid_argument for mismatched sizes or non-finite values. When the
// uncensored runs are too few to leave a residual (no more than the columns), or σ collapses
// towards 0, converged is false and `error` says so. When censored runs are separated (a cell all
// at the bound), ℓ has a supremum it does not attain: the fit stops at the decrement tolerance
// with that cell's mean far below its limit, ℓ within the tolerance of the supremum, and the
// likelihood ratio of such fits is the generalised one (sup over sup), still a valid statistic.
CensoredFit FitLeftCensored(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const Eigen::VectorXd& limits,
                            const CensoredFitOptions& options = {});

// The scale both censored fits divide the values by before Newton (β, σ and ℓ are mapped back):
// the spread of the runs above their limits, or — when they are one value — the largest magnitude
// of the values with each censored one taken at its limit, or 1 when all are 0.
double CensoredStandardisingScale(const Eigen::VectorXd& y, const Eigen::VectorXd& limits);

struct CensoredAnova {
  bool ok = false;
  std::string error;                // why there is no test (a fit did not converge)
  std::vector<double> lr, f, p;     // per term of the model, in model order
  std::vector<int> failed_draws;    // per term, bootstrap draws whose refit had no maximum (0 without bootstrap)
  double df_error = 0.0;
  CensoredFit full;                 // with a scale model: sigma is the geometric mean of full_sigma_i
  Eigen::VectorXd full_sigma_i;     // the full fit's σ per run
};

// The scale model and the reference distribution of the Type III LR test.
struct CensoredTestOptions {
  // n × q scale design, log σ_i = z_i'γ, used by the full and every reduced fit; it must contain
  // the intercept. Empty: one σ (the common-σ fit of FitLeftCensored).
  Eigen::MatrixXd scale_design;
  // Parametric bootstrap draws per term; 0: F(df_t, df_E) on the F scale.
  int bootstrap = 0;
  // With bootstrap > 0: for term t, n × bootstrap independent standard normals.
  std::function<Eigen::MatrixXd(std::size_t term)> normals;
};

// The Type III LR test of every term of `model` (its design matrix and terms; the sums of
// squares type is not used: the reduced model is always "every other term").
// Throws std::invalid_argument for a bootstrap without normals or normals of the wrong size.
CensoredAnova CensoredTypeIII(const AnovaModel& model, const Eigen::VectorXd& y, const Eigen::VectorXd& limits,
                              const CensoredFitOptions& options = {}, const CensoredTestOptions& test = {});

}  // namespace vodoe::estimation
