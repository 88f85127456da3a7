// The left-censored normal linear model with a log-linear scale model (the heteroscedastic Tobit),
// fitted by maximum likelihood — for responses held at a lower bound whose spread differs between
// cells, such as a fitted noise coefficient N whose flight-to-flight spread follows the flight's
// duration (20× between the thesis' cells, the cells near the bound spreading most).
//
// Model (Amemiya, Advanced Econometrics, 1985, §10.4.2; Greene, Econometric Analysis, 7th ed.,
// §19.3.3, eq. 19-16): y*_i = x_i'β + σ_i ε_i, ε_i ~ N(0, 1), log σ_i = z_i'γ (1);
// observed y_i = y*_i when y*_i > c_i, and y_i = c_i (censored) otherwise. Log-likelihood
//   ℓ = Σ_uncensored [−½ log 2π − z_i'γ − ½ r_i²] + Σ_censored log Φ(u_i),            (2)
//   r_i = (y_i − x_i'β)/σ_i,  u_i = (c_i − x_i'β)/σ_i.
// Its gradient and Hessian in (β, γ), with λ = φ(u)/Φ(u) and h = −λ(u + λ) (3):
//   uncensored: g_β = r/σ x, g_γ = (r² − 1) z, H_ββ = −x x'/σ², H_βγ = −2r/σ x z', H_γγ = −2r² z z';
//   censored:   g_β = −λ/σ x, g_γ = −λ u z,   H_ββ = h/σ² x x', H_βγ = (h u + λ)/σ x z',
//               H_γγ = (h u² + λ u) z z'.
// With z = 1 alone this is the common-σ model of censored_regression.h, whose fit (Olsen's concave
// parametrisation) is returned unchanged. Otherwise ℓ is not globally concave in (β, γ): Newton's
// method with Levenberg–Marquardt damping (−H + μ·diag(−H) while −H is not positive definite or a
// step does not ascend; Nocedal & Wright, Numerical Optimization, 2nd ed., §10.3) and step halving,
// started from the common-σ fit, on the values divided by their spread as there (β, γ, ℓ mapped
// back: z must span the constant so that the scale shift log s is a change of γ).
// One scale per stratum (survreg's strata()) is the saturated z of the stratum factors.
//
//   HeteroscedasticCensoredFit fit = FitLeftCensoredHeteroscedastic(X, Z, y, limits);
//   fit.beta;  fit.gamma;  fit.sigma_i;  fit.log_likelihood;
//
// The MLE does not exist (converged = false, `error` says why) when the runs above the bound are
// no more than the p + q coefficients, when they do not determine the scale model (a stratum of z
// with no run above the bound: its σ runs off), or when a σ_i collapses towards 0.
#pragma once

#include <string>

#include <Eigen/Core>

#include "estimation/linear_model/censored_regression.h"

namespace vodoe::estimation {

struct HeteroscedasticCensoredFit {
  bool converged = false;
  std::string error;         // why not
  Eigen::VectorXd beta;      // on the columns of X
  Eigen::VectorXd gamma;     // on the columns of Z: log σ_i = z_i'γ
  Eigen::VectorXd sigma_i;   // per run
  double log_likelihood = 0.0;
  int iterations = 0;
  int censored = 0;
};

// ML fit of (1). A run is censored when y_i ≤ limits_i. Throws std::invalid_argument for
// mismatched sizes, non-finite values or a Z whose columns do not span the constant.
HeteroscedasticCensoredFit FitLeftCensoredHeteroscedastic(const Eigen::MatrixXd& x, const Eigen::MatrixXd& z,
                                                          const Eigen::VectorXd& y, const Eigen::VectorXd& limits,
                                                          const CensoredFitOptions& options = {});

// ℓ of (2) at (β, γ), with its gradient (p + q) and Hessian when `derivatives` (for the fit and for
// the tests that check (3) against finite differences).
struct HeteroscedasticCensoredEvaluation {
  double value = 0.0;
  Eigen::VectorXd gradient;
  Eigen::MatrixXd hessian;
};
HeteroscedasticCensoredEvaluation EvaluateHeteroscedasticCensored(const Eigen::MatrixXd& x, const Eigen::MatrixXd& z,
                                                                  const Eigen::VectorXd& y,
                                                                  const Eigen::VectorXd& limits,
                                                                  const Eigen::VectorXd& beta,
                                                                  const Eigen::VectorXd& gamma, bool derivatives);

}  // namespace vodoe::estimation
