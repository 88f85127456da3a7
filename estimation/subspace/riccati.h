// The discrete algebraic Riccati equation of the steady-state Kalman predictor, solved by the
// structure-preserving doubling algorithm (Chu, Fan & Lin 2005; quadratically convergent, only
// Eigen LU solves), and the steady-state gain it gives.
//
// For x(t+1) = A x + w, y = C x + v with cov([w; v]) = [Q S; S^T R], the prediction-error
// covariance P solves (thesis eq. 3.52 at its fixed point, with the cross term S)
//   P = A P A^T + Q - (A P C^T + S)(C P C^T + R)^{-1}(A P C^T + S)^T,
// and the predictor gain of eq. 3.50 becomes K = (A P C^T + S)(C P C^T + R)^{-1}.
//
//   KalmanSteadyState ss = SolveKalmanDare(A, C, Q, R, S);   // ss.K, ss.P, ss.innovation_cov
#pragma once

#include <Eigen/Core>

namespace vodoe::estimation {

struct KalmanSteadyState {
  Eigen::MatrixXd P;               // n x n stabilising solution
  Eigen::MatrixXd K;               // n x l predictor gain
  Eigen::MatrixXd innovation_cov;  // l x l: C P C^T + R
  int iterations = 0;              // doubling steps taken
};

struct DareOptions {
  int max_iterations = 100;        // doubling steps; each squares the contraction
  double relative_tolerance = 1e-13;  // stop when ||P_{k+1} - P_k|| <= tol ||P_{k+1}||
};

// Throws std::invalid_argument on mismatched sizes or an R that is not positive definite, and
// std::runtime_error when the doubling does not converge (no stabilising solution: (A, C) not
// detectable, or a mode on the unit circle that the noise does not reach).
KalmanSteadyState SolveKalmanDare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, const Eigen::MatrixXd& Q,
                                  const Eigen::MatrixXd& R, const Eigen::MatrixXd& S, const DareOptions& options = {});

}  // namespace vodoe::estimation
