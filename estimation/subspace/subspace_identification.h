// Subspace identification of a MIMO discrete-time model in innovation form from input-output
// data (thesis section 3.1): MOESP or PO-MOESP for the column space of the observability
// matrix, the order from its singular values, A and C by shift invariance, B, D and x(0) by
// regression, then the noise model K, Σe:
//  - first from the residual covariances of the PO-MOESP state estimate and the Riccati equation
//    (innovation_model.h; read off the RQ factor, PoMoespResidualFactor, as SLICOT IB01PD does);
//  - then, by default, refined by prediction error (prediction_error_noise_model.h): K and the
//    predictor's x̂(0) that minimise det of the one-step prediction errors' covariance with A, B,
//    C, D fixed, and Σe = that covariance. The first step alone is wrong by orders of magnitude
//    on smooth inputs such as a quadrotor's position (its state map Γ⁺ R32 R22⁻¹ is
//    ill-conditioned there); the refinement depends only on the model and the data.
// Every identification checks its invariant — Σe against the sample covariance of the returned
// predictor's residuals, per output (innovation_cov_ratio) — and tests the residuals for
// whiteness and for correlation with past inputs (residual_tests.h).
//
//   x(t+1) = A x(t) + B u(t) + K e(t),   y(t) = C x(t) + D u(t) + e(t)
//
//   SubspaceOptions opt;            // PO-MOESP, 10 block rows, automatic order
//   opt.feedthrough = false;        // D = 0, as in the thesis
//   SubspaceResult r = IdentifySubspace(u, y, opt);   // u: N x m, y: N x l
//   r.model.A, r.K, r.innovation_cov, r.predictor_x0, r.singular_values ...
//
// Closed loop: PO-MOESP is consistent only when the input is independent of the noise. When the
// input is u = r + F y (the VO position is the true position plus the VO error, F = I) with the
// reference r measured, IdentifyThroughReference identifies the open-loop model from r and
// converts it to the model from u.
#pragma once

#include <string>

#include <Eigen/Core>

#include "estimation/subspace/data_rq.h"
#include "estimation/subspace/po_moesp.h"
#include "estimation/subspace/prediction_error_noise_model.h"
#include "estimation/subspace/residual_tests.h"
#include "estimation/subspace/state_space.h"
#include "estimation/subspace/system_matrices.h"

namespace vodoe::estimation {

enum class SubspaceMethod {
  kMoesp,    // eq. 3.6-3.22: exact without noise, biased under coloured noise
  kPoMoesp,  // eq. 3.25-3.30: past inputs and outputs as instruments (the thesis' method)
  // PO-MOESP from the reference r of a known feedback loop u = r + F y, converted to the model
  // from u (IdentifyThroughReference); consistent in closed loop, where PO-MOESP on u is not.
  kIndirectPoMoesp,
};

// Where K and Σe come from.
enum class NoiseModelRoute {
  kPredictionError,  // the Riccati gain refined by prediction error (default; Σe = residual covariance)
  kRiccati,          // the Riccati equation of the state-estimate residuals alone (the thesis' route)
};

struct SubspaceOptions {
  SubspaceMethod method = SubspaceMethod::kPoMoesp;
  // s, the block rows of the (past and of the future) Hankel matrices; must exceed the order.
  // More rows average more noise but cost O(s^2) per sample; 10 is the thesis-sized default.
  Eigen::Index block_rows = 10;
  // Model order n, 1 <= n < s; 0 = automatic (largest logarithmic singular-value gap).
  Eigen::Index order = 0;
  ShiftSolver shift_solver = ShiftSolver::kLeastSquares;
  // PO-MOESP only. kR32 (Verhaegen 1994, SLICOT) by default: its singular values separate the
  // order clearly; the thesis' R32 R22^T (eq. 3.29) has the same range in the limit but roughly
  // squares the spread of the singular values, which misleads the largest-gap order choice.
  PoMoespWeighting weighting = PoMoespWeighting::kR32;
  bool feedthrough = true;     // false: D = 0 (`--no-feedthrough`, the thesis' choice)
  bool initial_state = true;   // estimate x(0) with B and D
  bool noise_model = true;     // estimate K and the innovation covariance
  NoiseModelRoute noise_route = NoiseModelRoute::kPredictionError;
  PredictionErrorOptions prediction_error;
  // Lags h of the residual tests (Ljung–Box and past-input correlation); fewer when the data
  // are short (at most a quarter of the samples).
  int residual_test_lags = 20;
  // |Σe_ii / cov(e)_ii − 1| above this marks the noise model inconsistent with its residuals.
  double consistency_tolerance = 0.05;
  DataRqOptions rq;            // RQ route (Cholesky with QR fallback by default)
  // An input whose relative RQ pivot falls below this is not persistently exciting of order
  // 2s (PO-MOESP) or s (MOESP): the input block rows are linearly dependent (eq. 3.11, 3.13).
  double excitation_tolerance = 1e-9;
};

struct SubspaceResult {
  StateSpaceModel model;
  Eigen::VectorXd x0;               // estimated initial state of the deterministic model (zero if not estimated)
  Eigen::MatrixXd K;                // n x l Kalman gain (zero if !noise_model, deterministic or unavailable)
  Eigen::MatrixXd innovation_cov;   // l x l
  // x̂(0) of the Kalman predictor (x̂(t+1) = A x̂ + B u + K (y − C x̂ − D u)), whose one-step
  // residuals have covariance innovation_cov; x0 when the noise model is not refined.
  Eigen::VectorXd predictor_x0;
  // false: no noise model could be estimated (noise_model_note says why); A, B, C, D stand.
  bool noise_model_available = true;
  std::string noise_model_note;
  // The invariant, per output: Σe_ii / (1/T Σ_t e_i(t)²) of the predictor's own residuals e
  // on the identification data; 1 to rounding on the prediction-error route. NaN when there is
  // no noise model (deterministic or unavailable).
  Eigen::VectorXd innovation_cov_ratio;
  bool noise_model_consistent = true;  // every ratio within consistency_tolerance of 1
  ResidualTests residual_tests;        // of the predictor's residuals (lags = 0: not run)
  NoiseModelRoute noise_route = NoiseModelRoute::kPredictionError;  // the route taken
  Eigen::VectorXd singular_values;  // of the weighted projection, s*l values, decreasing
  Eigen::Index order = 0;
  bool order_automatic = false;
  bool deterministic = false;       // noise negligible: K = 0
  RqRoute rq_route = RqRoute::kQr;  // the route the RQ factorisation took
};

// Throws std::invalid_argument with a whole sentence for: different sample counts, a NaN or
// infinite sample (naming the signal, channel and sample), too few samples for the block rows,
// an order not in 1..s-1, an input that is not persistently exciting. A noise model that cannot
// be estimated (the Riccati equation and the prediction-error fit both fail) does not throw: the
// deterministic part is returned with noise_model_available = false and the reason.
// kIndirectPoMoesp needs the reference: it throws here (use IdentifyThroughReference).
SubspaceResult IdentifySubspace(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y, const SubspaceOptions& options);

// The indirect closed-loop route (Ljung 1999, §13.5): the loop u = r + F y with F known (l ≥ 1
// outputs fed back into m inputs, F: m x l) and D = 0. Identified open loop from r (PO-MOESP,
// consistent because r is independent of the noise): x(t+1) = A' x + B r + K' e, y = C x + e;
// substituting r = u − F y gives the model from u,
//   A = A' − B F C,   K = K' − B F,   (B, C, Σe unchanged),
// whose Kalman predictor is the same filter (A − K C = A' − K' C, and B u + K y = B r + K' y), so
// the predictor residuals, Σe and x̂(0) carry over exactly. Throws std::invalid_argument when
// options.feedthrough is set (an algebraic loop) or F does not fit.
SubspaceResult IdentifyThroughReference(const Eigen::MatrixXd& r, const Eigen::MatrixXd& y, const Eigen::MatrixXd& F,
                                        const SubspaceOptions& options);

// The checks IdentifySubspace makes of its noise model on the identification data, for a model
// identified elsewhere: Σe against the covariance of the predictor's own residuals from
// result.predictor_x0 (innovation_cov_ratio, noise_model_consistent within
// options.consistency_tolerance) and the residual tests (options.residual_test_lags, at most a
// quarter of the samples). Reads result.model, K, innovation_cov, predictor_x0,
// noise_model_available and deterministic; nothing is checked when the noise model is unavailable
// (then noise_model_consistent = false) or deterministic.
void CheckNoiseModel(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y, const SubspaceOptions& options,
                     SubspaceResult& result);

// "moesp" / "po-moesp" / "indirect-po-moesp" and back; ParseSubspaceMethod throws
// std::invalid_argument on others.
std::string ToString(SubspaceMethod method);
SubspaceMethod ParseSubspaceMethod(const std::string& text);

// The extended observability matrix [C; CA; ...; CA^{s-1}] (eq. 3.2).
Eigen::MatrixXd ExtendedObservability(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, Eigen::Index block_rows);

}  // namespace vodoe::estimation
