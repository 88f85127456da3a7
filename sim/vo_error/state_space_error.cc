#include "sim/vo_error/state_space_error.h"

#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <unsupported/Eigen/KroneckerProduct>

namespace vodoe::sim {

double SpectralRadius(const Eigen::Matrix3d& a) {
  return Eigen::EigenSolver<Eigen::Matrix3d>(a, false).eigenvalues().cwiseAbs().maxCoeff();
}

StateSpaceMatrices StateSpaceErrorModel::At(double v) const {
  StateSpaceMatrices m;
  m.A = a0 + v * a1;
  m.B = b0 + v * b1;
  m.C = c0 + v * c1;
  m.K = k0 + v * k1;
  m.innovation_covariance = innovation_covariance;
  m.variable_value = v;
  const double rho = SpectralRadius(m.A);
  if (!(rho < 1.0)) {
    std::ostringstream msg;
    msg << "The state-space VO error model is unstable at " << variable << " = " << v
        << ": A has an eigenvalue of modulus " << rho << " (it must be below 1); use " << variable
        << " within the range the model was identified on.";
    throw std::invalid_argument(msg.str());
  }
  if (!innovation_covariance.isApprox(innovation_covariance.transpose(), 1e-12) ||
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(innovation_covariance).eigenvalues().minCoeff() < 0.0) {
    throw std::invalid_argument("The innovation covariance of the state-space VO error model must be symmetric and "
                                "positive semi-definite.");
  }
  return m;
}

StateSpaceErrorGenerator::StateSpaceErrorGenerator(const StateSpaceMatrices& m, const StreamKey& key)
    : m_(m), rng_(key) {
  // LDLᵀ tolerates a singular Σe (e.g. an axis without innovation).
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m.innovation_covariance);
  chol_ = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
}

Eigen::Vector3d StateSpaceErrorGenerator::Output() {
  const Eigen::Vector3d z(rng_.Normal(), rng_.Normal(), rng_.Normal());
  e_ = chol_ * z;
  return m_.C * x_ + e_;
}

void StateSpaceErrorGenerator::Advance(const Eigen::Vector3d& u) { x_ = m_.A * x_ + m_.B * u + m_.K * e_; }

std::vector<Eigen::Matrix3d> ImpliedOutputCovariance(const StateSpaceMatrices& m, int max_lag) {
  const Eigen::Matrix3d f = m.A + m.B * m.C;
  const Eigen::Matrix3d g = m.B + m.K;
  if (!(SpectralRadius(f) < 1.0)) {
    throw std::invalid_argument("The closed loop A + BC of the state-space VO error model is not stable.");
  }
  // vec(P) = (I − F ⊗ F)⁻¹ vec(G Σe Gᵀ).
  const Eigen::Matrix3d q = g * m.innovation_covariance * g.transpose();
  const Eigen::Matrix<double, 9, 9> lhs =
      Eigen::Matrix<double, 9, 9>::Identity() - Eigen::kroneckerProduct(f, f).eval();
  const Eigen::Matrix<double, 9, 1> vec_p = lhs.partialPivLu().solve(Eigen::Map<const Eigen::Matrix<double, 9, 1>>(q.data()));
  const Eigen::Matrix3d p = Eigen::Map<const Eigen::Matrix3d>(vec_p.data());
  std::vector<Eigen::Matrix3d> r(max_lag + 1);
  r[0] = m.C * p * m.C.transpose() + m.innovation_covariance;
  Eigen::Matrix3d f_pow = Eigen::Matrix3d::Identity();  // F^{k−1}
  for (int k = 1; k <= max_lag; ++k) {
    r[k] = m.C * f_pow * (f * p * m.C.transpose() + g * m.innovation_covariance);
    f_pow = f * f_pow;
  }
  return r;
}

}  // namespace vodoe::sim
