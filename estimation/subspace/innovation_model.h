// The stochastic part of an identified model: the innovation form
//   x(t+1) = A x(t) + B u(t) + K e(t),   y(t) = C x(t) + D u(t) + e(t),   cov e = innovation_cov,
// from the residual covariances of an estimated state sequence and the Riccati equation.
//
// Given states x(t) (for PO-MOESP, PoMoespStateMap / PoMoespStateSequence), the residuals
//   w(t) = x(t+1) - A x(t) - B u(t),   v(t) = y(t) - C x(t) - D u(t)
// give Q, S, R = sample covariances of [w; v] (positive semidefinite by construction), and the
// steady-state Kalman predictor of that noise model (riccati.h) gives K and the innovation
// covariance. When R is negligible against the output power the data are deterministic: K = 0
// (like SLICOT IB01BD's warning 5).
//
// Two ways to the same covariances: from the states and the data (any state estimate), or from a
// factor G of the residuals, [w; v] = G Q with Q Q^T = I, whose covariance is G G^T / T — what
// PoMoespResidualFactor gives from the RQ factor without touching the data again (the route
// IdentifySubspace takes; SLICOT IB01PD does the same).
//
//   InnovationModel im = EstimateInnovationModel(model, states, u.middleRows(s, j), y.middleRows(s, j));
//   InnovationModel same = InnovationModelFromResidualFactor(model, PoMoespResidualFactor(model, cs, map), j,
//                                                            PoMoespOutputEnergy(cs, m, l) / (j * l));
#pragma once

#include <Eigen/Core>

#include "estimation/subspace/state_space.h"

namespace vodoe::estimation {

struct InnovationModel {
  Eigen::MatrixXd K;               // n x l steady-state Kalman gain
  Eigen::MatrixXd innovation_cov;  // l x l
  Eigen::MatrixXd Q, S, R;         // residual covariances: n x n, n x l, l x l
  bool deterministic = false;      // R negligible: K = 0, innovation_cov = R
};

struct InnovationModelOptions {
  // R is negligible when its largest eigenvalue is below this fraction of the mean output
  // power; then the data are treated as noise-free. 1e-20 ~ residuals at rounding level.
  double deterministic_threshold = 1e-20;
};

// states: n x T, the state at the times of the T rows of u (T x m) and y (T x l).
InnovationModel EstimateInnovationModel(const StateSpaceModel& model, const Eigen::MatrixXd& states,
                                        const Eigen::Ref<const Eigen::MatrixXd>& u,
                                        const Eigen::Ref<const Eigen::MatrixXd>& y,
                                        const InnovationModelOptions& options = {});

// residual_factor: (n + l) x p, the residuals over `samples` samples are residual_factor times
// p orthonormal rows (rows w, then v). mean_output_power: mean of y^2 over those samples and
// the outputs, for the deterministic test.
InnovationModel InnovationModelFromResidualFactor(const StateSpaceModel& model, const Eigen::MatrixXd& residual_factor,
                                                  Eigen::Index samples, double mean_output_power,
                                                  const InnovationModelOptions& options = {});

}  // namespace vodoe::estimation
