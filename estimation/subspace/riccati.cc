#include "estimation/subspace/riccati.h"

#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace vodoe::estimation {

KalmanSteadyState SolveKalmanDare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, const Eigen::MatrixXd& Q,
                                  const Eigen::MatrixXd& R, const Eigen::MatrixXd& S, const DareOptions& options) {
  const Eigen::Index n = A.rows();
  const Eigen::Index l = C.rows();
  if (A.cols() != n || C.cols() != n || Q.rows() != n || Q.cols() != n || R.rows() != l || R.cols() != l ||
      S.rows() != n || S.cols() != l) {
    throw std::invalid_argument("Riccati equation: the sizes of A, C, Q, R and S do not agree");
  }
  Eigen::LLT<Eigen::MatrixXd> r_llt(R);
  if (r_llt.info() != Eigen::Success) {
    throw std::invalid_argument(
        "Riccati equation: the output noise covariance R is not positive definite; the Kalman gain is undefined");
  }
  // Remove the cross term: A_bar = A - S R^{-1} C, Q_bar = Q - S R^{-1} S^T. The filter DARE
  // is then the control-form DARE X = F^T X (I + G X)^{-1} F + H with F = A_bar^T,
  // G = C^T R^{-1} C, H = Q_bar, which the doubling iteration solves (X = lim H_k).
  const Eigen::MatrixXd r_inv_c = r_llt.solve(C);
  const Eigen::MatrixXd r_inv_st = r_llt.solve(S.transpose());
  Eigen::MatrixXd a_k = (A - S * r_inv_c).transpose();
  Eigen::MatrixXd g_k = C.transpose() * r_inv_c;
  Eigen::MatrixXd h_k = Q - S * r_inv_st;
  h_k = 0.5 * (h_k + h_k.transpose());
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  KalmanSteadyState ss;
  bool converged = false;
  for (int it = 1; it <= options.max_iterations; ++it) {
    Eigen::PartialPivLU<Eigen::MatrixXd> w(identity + g_k * h_k);
    const Eigen::MatrixXd w_inv_a = w.solve(a_k);
    const Eigen::MatrixXd w_inv_g = w.solve(g_k);
    Eigen::MatrixXd h_next = h_k + a_k.transpose() * h_k * w_inv_a;
    Eigen::MatrixXd g_next = g_k + a_k * w_inv_g * a_k.transpose();
    a_k = a_k * w_inv_a;
    h_next = 0.5 * (h_next + h_next.transpose());
    g_next = 0.5 * (g_next + g_next.transpose());
    const double change = (h_next - h_k).norm();
    h_k = std::move(h_next);
    g_k = std::move(g_next);
    ss.iterations = it;
    if (!h_k.allFinite()) break;
    if (change <= options.relative_tolerance * std::max(1.0, h_k.norm())) {
      converged = true;
      break;
    }
  }
  if (!converged) {
    std::ostringstream msg;
    msg << "Riccati equation: the doubling algorithm did not converge in " << ss.iterations
        << " steps; the model has no stabilising Kalman predictor ((A, C) not detectable or a mode on the unit "
           "circle that the noise does not reach)";
    throw std::runtime_error(msg.str());
  }
  ss.P = h_k;
  ss.innovation_cov = C * ss.P * C.transpose() + R;
  ss.innovation_cov = 0.5 * (ss.innovation_cov + ss.innovation_cov.transpose());
  const Eigen::MatrixXd apct_s = A * ss.P * C.transpose() + S;
  ss.K = ss.innovation_cov.llt().solve(apct_s.transpose()).transpose();  // eq. 3.50 at steady state
  return ss;
}

}  // namespace vodoe::estimation
