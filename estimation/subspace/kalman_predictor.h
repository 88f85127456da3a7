// One-step-ahead Kalman predictors of an identified model (thesis section 3.2): the
// time-varying predictor with the difference Riccati equation (eq. 3.49-3.57), and the
// steady-state predictors the thesis applies to every run, complete (eq. 3.59-3.63) and partial,
// z-only (eq. 3.64-3.68), with the E_abs statistics of eq. 3.70.
//
//   PredictorSystem p = CompletePredictor(model, K);          // throws if A - K C is unstable
//   Eigen::MatrixXd yy = PredictOneStep(p, u, y, x0);          // yy(t) = C x_p(t) (+ D u(t))
//   AbsoluteErrorStats st = AbsoluteErrorStatistics(y, yy);   // st.mean, st.sd
//
// A steady-state predictor is a filter x_p(t+1) = A_p x_p(t) + B_p [u(t); y_sel(t)]; it is only
// usable when A_p is stable. The thesis' interpolated model (thesis_models.yaml) has
// rho(A - K C) = 1.009 at TAV = 0.2, so the constructors check the spectral radius and throw
// (or flag, with allow_unstable) rather than let the prediction diverge silently.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "estimation/subspace/state_space.h"

namespace vodoe::estimation {

struct PredictorOptions {
  // false: throw std::domain_error when the predictor matrix has spectral radius >= 1.
  // true: build it anyway with stable = false (for studying the divergence).
  bool allow_unstable = false;
};

struct PredictorSystem {
  Eigen::MatrixXd A;  // A_p = A - K_sel C_sel                 (eq. 3.60 / 3.65)
  Eigen::MatrixXd B;  // B_p = [B - K_sel D_sel, K_sel]        (eq. 3.61 / 3.66; D = 0 in the thesis)
  Eigen::MatrixXd C;  // C_p = C                               (eq. 3.62 / 3.67)
  Eigen::MatrixXd D;  // [D, 0]: the feedthrough of the predicted output
  std::vector<Eigen::Index> measured_outputs;  // outputs fed back: all (complete) or {z} (partial)
  double spectral_radius = 0.0;
  bool stable = false;
};

// eq. 3.59-3.63: all l outputs fed back through the full gain K (n x l).
PredictorSystem CompletePredictor(const StateSpaceModel& model, const Eigen::MatrixXd& K,
                                  const PredictorOptions& options = {});

// eq. 3.64-3.68: only output `measured_output` (the thesis: z, index 2) is fed back, through
// column `measured_output` of K and row `measured_output` of C. (The OCR of eq. 3.65 prints the
// third *column* of C, which does not fit the dimensions; the innovation of a z-only measurement
// is y_z - C(z,:) x, so the row is used.)
PredictorSystem PartialPredictor(const StateSpaceModel& model, const Eigen::MatrixXd& K, Eigen::Index measured_output,
                                 const PredictorOptions& options = {});

// Runs the predictor from x_p(0) = x0 over u (T x m) and y (T x l); returns the one-step
// predictions yy (T x l), row t predicted from data up to t-1 (and u(t) through D).
Eigen::MatrixXd PredictOneStep(const PredictorSystem& predictor, const Eigen::MatrixXd& u, const Eigen::MatrixXd& y,
                               const Eigen::VectorXd& x0);

// Noise model of eq. 3.32/3.56: cov w = W (n x n), cov v = V (l x l), cov(w, v) = S (n x l;
// zero in the thesis, K Re for a model in innovation form), x(1) ~ N(x1, P1).
struct KalmanNoiseModel {
  Eigen::MatrixXd W, V, S;
  Eigen::VectorXd x1;
  Eigen::MatrixXd P1;
};

struct TimeVaryingPrediction {
  Eigen::MatrixXd y_hat;            // T x l one-step predictions (eq. 3.57)
  std::vector<Eigen::MatrixXd> K;   // K(N) of eq. 3.50, one per step
  Eigen::MatrixXd P_final;          // P after the last step (eq. 3.52)
};

// The time-varying predictor of eq. 3.57 with K(N) = (F P H^T + S)(H P H^T + V)^{-1} (eq. 3.50)
// and P(N+1) = F P F^T + W - K(N)(H P H^T + V) K(N)^T, the difference Riccati equation 3.52
// (the OCR drops the inverse in 3.52; this is the standard form it abbreviates).
TimeVaryingPrediction PredictTimeVarying(const StateSpaceModel& model, const KalmanNoiseModel& noise,
                                         const Eigen::MatrixXd& u, const Eigen::MatrixXd& y);

// eq. 3.70: E_abs(t) = ||y(t) - yy(t)||_2, its mean and standard deviation (n - 1 divisor).
struct AbsoluteErrorStats {
  Eigen::VectorXd e_abs;
  double mean = 0.0;
  double sd = 0.0;
};
AbsoluteErrorStats AbsoluteErrorStatistics(const Eigen::MatrixXd& y, const Eigen::MatrixXd& y_hat);

}  // namespace vodoe::estimation
