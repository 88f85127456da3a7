#include "estimation/subspace/minimum_phase_form.h"

#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "estimation/subspace/model_invariants.h"
#include "estimation/subspace/riccati.h"

namespace vodoe::estimation {

namespace {

// P = F P Fᵀ + W by the Kronecker form vec P = (I − F ⊗ F)⁻¹ vec W: n² unknowns, small here.
Eigen::MatrixXd SolveStein(const Eigen::MatrixXd& F, const Eigen::MatrixXd& W) {
  const Eigen::Index n = F.rows();
  Eigen::MatrixXd kron(n * n, n * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) kron.block(i * n, j * n, n, n) = F(i, j) * F;
  }
  const Eigen::MatrixXd lhs = Eigen::MatrixXd::Identity(n * n, n * n) - kron;
  const Eigen::VectorXd vec_p = lhs.partialPivLu().solve(Eigen::Map<const Eigen::VectorXd>(W.data(), n * n));
  Eigen::MatrixXd P = Eigen::Map<const Eigen::MatrixXd>(vec_p.data(), n, n);
  return 0.5 * (P + P.transpose());
}

}  // namespace

InnovationForm MinimumPhaseInnovationForm(const InnovationForm& model) {
  ValidateStateSpaceModel(model.model, "innovation form");
  const Eigen::MatrixXd& A = model.model.A;
  const Eigen::MatrixXd& C = model.model.C;
  const Eigen::MatrixXd& K = model.K;
  const Eigen::MatrixXd& sigma = model.innovation_cov;
  const Eigen::Index n = A.rows();
  const Eigen::Index l = C.rows();
  if (K.rows() != n || K.cols() != l || sigma.rows() != l || sigma.cols() != l) {
    throw std::invalid_argument("minimum-phase innovation form: K or Σe does not fit the model's sizes");
  }
  if (sigma.llt().info() != Eigen::Success) {
    throw std::invalid_argument("minimum-phase innovation form: Σe is not positive definite");
  }
  if (SpectralRadius(A - K * C) < 1.0) return model;

  // The noise w = K e, v = e has Q = K Σe Kᵀ, S = K Σe, R = Σe, so Q − S R⁻¹ Sᵀ = 0: the doubling
  // of riccati.h would stay at the non-stabilising solution P = 0. Newton's method on the Riccati
  // equation (Hewer 1971) converges from any stabilising gain to the stabilising solution:
  //   P_i = (A − K_i C) P_i (A − K_i C)ᵀ + (K − K_i) Σe (K − K_i)ᵀ,
  //   K_{i+1} = (A P_i Cᵀ + K Σe)(C P_i Cᵀ + Σe)⁻¹,
  // started from the gain of the Riccati equation with unit weights.
  Eigen::MatrixXd gain =
      SolveKalmanDare(A, C, Eigen::MatrixXd::Identity(n, n), Eigen::MatrixXd::Identity(l, l), Eigen::MatrixXd::Zero(n, l))
          .K;
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, n);
  constexpr int kMaxNewtonSteps = 100;
  bool converged = false;
  for (int it = 0; it < kMaxNewtonSteps; ++it) {
    const Eigen::MatrixXd F = A - gain * C;
    if (!(SpectralRadius(F) < 1.0)) break;
    const Eigen::MatrixXd dk = K - gain;
    P = SolveStein(F, dk * sigma * dk.transpose());
    const Eigen::MatrixXd re = C * P * C.transpose() + sigma;
    const Eigen::MatrixXd next = re.llt().solve((A * P * C.transpose() + K * sigma).transpose()).transpose();
    const double change = (next - gain).norm();
    gain = next;
    if (change <= 1e-13 * std::max(1.0, gain.norm())) {
      converged = true;
      break;
    }
  }
  if (!converged || !(SpectralRadius(A - gain * C) < 1.0)) {
    throw std::runtime_error(
        "minimum-phase innovation form: Newton's method on the Riccati equation did not reach a stable predictor "
        "(the noise channel has a zero on the unit circle)");
  }
  InnovationForm reachable = model;
  reachable.K = gain;
  reachable.innovation_cov = C * P * C.transpose() + sigma;
  reachable.innovation_cov = 0.5 * (reachable.innovation_cov + reachable.innovation_cov.transpose());
  return reachable;
}

}  // namespace vodoe::estimation
