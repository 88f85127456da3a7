// The system matrices from an estimate of the extended observability matrix: A and C by shift
// invariance (thesis eq. 3.15), then B, D and the initial state by the linear regression of
// eq. 3.16-3.22 in Kronecker / vec form.
//
//   AcEstimate ac = EstimateAc(cs.Observability(n), l, ShiftSolver::kLeastSquares);
//   BdEstimate bd = EstimateBdx0(ac.A, ac.C, u, y, {.feedthrough = false});
#pragma once

#include <Eigen/Core>

namespace vodoe::estimation {

enum class ShiftSolver {
  kLeastSquares,       // Gamma_up A = Gamma_down in the least-squares sense (eq. 3.15)
  kTotalLeastSquares,  // errors in both sides: SVD of [Gamma_up Gamma_down] (Golub & Van Loan 6.3)
};

struct AcEstimate {
  Eigen::MatrixXd A;  // n x n
  Eigen::MatrixXd C;  // l x n: the first l rows of Gamma_s
};

// gamma: (s*l) x n with s >= 2 and (s-1)*l >= n. Throws std::invalid_argument otherwise, and
// std::runtime_error when the total-least-squares problem has no solution (singular V22).
AcEstimate EstimateAc(const Eigen::MatrixXd& gamma, Eigen::Index outputs, ShiftSolver solver);

struct BdOptions {
  // Estimate D; false forces D = 0 (the thesis' choice, section 3.2.2; `--no-feedthrough`).
  bool feedthrough = true;
  // Estimate x(0) as part of the regression; false assumes x(0) = 0.
  bool initial_state = true;
};

struct BdEstimate {
  Eigen::MatrixXd B;   // n x m
  Eigen::MatrixXd D;   // l x m (zero when !feedthrough)
  Eigen::VectorXd x0;  // n (zero when !initial_state)
};

// Solves eq. 3.22: min over x0, vec(B), vec(D) of sum_t || y(t) - C A^t x0
//   - sum_{r<t} (u(r)^T kron C A^{t-r-1}) vec(B) - (u(t)^T kron I_l) vec(D) ||^2
// (eq. 3.21) by Householder QR with column pivoting of the N l x (n + n m + l m) regressor.
// u: N x m, y: N x l.
BdEstimate EstimateBdx0(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, const Eigen::MatrixXd& u,
                        const Eigen::MatrixXd& y, const BdOptions& options);

}  // namespace vodoe::estimation
