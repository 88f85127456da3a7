// The noise part of an innovation-form model fitted by prediction error: with A, B, C, D fixed,
// the Kalman gain K and the predictor's initial state x̂(0) that minimise det Σ(K, x̂(0)), the
// determinant of the sample covariance of the one-step prediction errors (the Gaussian
// maximum-likelihood criterion, Ljung 1999, System Identification, §7.3 and §10.2), and
// Σe = that covariance — so that the returned Σe is, by construction, the covariance of the
// model's own one-step prediction residuals on the identification data.
//
//   x̂(t+1) = A x̂(t) + B u(t) + K e(t),   e(t) = y(t) − C x̂(t) − D u(t),   Σe = (1/T) Σ_t e eᵀ
//
// Why: a subspace method's K and Σe come from a state estimate (for PO-MOESP, Γ⁺ R32 R22⁻¹ Z,
// po_moesp.h) that a smooth, nearly collinear input — a quadrotor's position — makes
// ill-conditioned; on the thesis' flights that Σe was 10³–10⁴ times the residuals' covariance.
// The criterion here depends only on the model and the data, so the ill-conditioning of the
// state map cannot reach it, and the minimiser over stable predictors converges to the
// minimum-phase (stable-predictor) innovations form of the true noise model.
//
// The search: Gauss–Newton on Σ_t eᵀ W e with W = Σ⁻¹ of the current residuals (its stationary
// points are those of log det Σ), Levenberg–Marquardt damping, the gradient of e by the
// sensitivity recursion ∂x̂(t+1) = (A − K C) ∂x̂(t) + ∂K e(t), ∂e = −C ∂x̂, every step kept inside
// ρ(A − K C) < max_spectral_radius. Several starting gains (the caller's, K = 0 when A is stable,
// and the gain of the Riccati equation with unit weights, which stabilises every detectable
// (A, C)); the best start is refined.
//
//   PredictionErrorNoiseModel pe = FitNoiseModelByPredictionError(model, u, y, {K_subspace}, x0);
//   pe.K, pe.innovation_cov, pe.x0;   // pe.innovation_cov == covariance of the residuals
#pragma once

#include <vector>

#include <Eigen/Core>

#include "estimation/subspace/state_space.h"

namespace vodoe::estimation {

struct PredictionErrorOptions {
  // Gauss–Newton steps at most; each costs one pass over the data of O(T n² l (n + 1)).
  int max_iterations = 100;
  // Stop when a step lowers log det Σ by less than this (log det is scale-free: 1e-9 is a
  // relative change of det Σ of 1e-9; Σe then changes in its 9th digit).
  double log_det_tolerance = 1e-9;
  // Largest ρ(A − K C) a step may reach: the predictor must stay stable, and a pole at 1 would
  // make the initial state's effect last for ever.
  double max_spectral_radius = 0.9999;
  // Estimate x̂(0) jointly with K (false: keep the caller's x̂(0)).
  bool estimate_initial_state = true;
};

struct PredictionErrorNoiseModel {
  Eigen::MatrixXd K;               // n × l predictor gain
  Eigen::MatrixXd innovation_cov;  // l × l: the sample covariance of e(t) over the data
  Eigen::VectorXd x0;              // x̂(0), the predictor's state at the first sample
  double log_det = 0.0;            // log det innovation_cov at the solution
  double spectral_radius = 0.0;    // ρ(A − K C)
  int iterations = 0;              // Gauss–Newton steps accepted
  bool converged = false;          // the last step met log_det_tolerance (else max_iterations)
};

// u: T × m, y: T × l (one sample per row); starting_gains: n × l candidates (unstable ones are
// skipped); x0: the starting x̂(0) (size n). Throws std::invalid_argument on sizes that do not fit
// or fewer samples than twice the parameters, and std::runtime_error when no starting gain gives a
// stable predictor ((A, C) not detectable) or the residuals are singular (noise-free data: there
// is no noise model to fit).
PredictionErrorNoiseModel FitNoiseModelByPredictionError(const StateSpaceModel& model, const Eigen::MatrixXd& u,
                                                         const Eigen::MatrixXd& y,
                                                         const std::vector<Eigen::MatrixXd>& starting_gains,
                                                         const Eigen::VectorXd& x0,
                                                         const PredictionErrorOptions& options = {});

// The one-step prediction errors e(t) of the predictor (A, B, C, D, K) from x̂(0) = x0 over the
// data (T × l), the residuals whose covariance the fit above returns.
Eigen::MatrixXd OneStepPredictionErrors(const StateSpaceModel& model, const Eigen::MatrixXd& K,
                                        const Eigen::MatrixXd& u, const Eigen::MatrixXd& y, const Eigen::VectorXd& x0);

}  // namespace vodoe::estimation
