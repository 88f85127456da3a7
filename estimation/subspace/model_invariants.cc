#include "estimation/subspace/model_invariants.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>

namespace vodoe::estimation {

Eigen::VectorXcd SortedEigenvalues(const Eigen::MatrixXd& A) {
  Eigen::VectorXcd eig = Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues();
  std::vector<std::complex<double>> v(eig.data(), eig.data() + eig.size());
  std::sort(v.begin(), v.end(), [](const std::complex<double>& a, const std::complex<double>& b) {
    const double ma = std::abs(a);
    const double mb = std::abs(b);
    if (std::abs(ma - mb) > 1e-12 * std::max(1.0, ma)) return ma > mb;
    return a.imag() < b.imag();
  });
  return Eigen::Map<Eigen::VectorXcd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

double EigenvalueMatchError(const Eigen::MatrixXd& A1, const Eigen::MatrixXd& A2) {
  if (A1.rows() != A2.rows()) {
    throw std::invalid_argument("eigenvalue comparison: the two state matrices have different orders");
  }
  const Eigen::VectorXcd e1 = SortedEigenvalues(A1);
  Eigen::VectorXcd e2 = SortedEigenvalues(A2);
  std::vector<bool> used(static_cast<std::size_t>(e2.size()), false);
  double worst = 0.0;
  for (Eigen::Index i = 0; i < e1.size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    Eigen::Index best_j = -1;
    for (Eigen::Index j = 0; j < e2.size(); ++j) {
      if (used[static_cast<std::size_t>(j)]) continue;
      const double d = std::abs(e1[i] - e2[j]);
      if (d < best) {
        best = d;
        best_j = j;
      }
    }
    used[static_cast<std::size_t>(best_j)] = true;
    worst = std::max(worst, best);
  }
  return worst;
}

std::vector<Eigen::MatrixXd> MarkovParameters(const StateSpaceModel& model, int count) {
  std::vector<Eigen::MatrixXd> h;
  if (count <= 0) return h;
  h.push_back(model.D);
  Eigen::MatrixXd ca = model.C;
  for (int k = 1; k < count; ++k) {
    h.push_back(ca * model.B);
    ca = ca * model.A;
  }
  return h;
}

Eigen::MatrixXcd FrequencyResponse(const StateSpaceModel& model, double omega) {
  const Eigen::Index n = model.Order();
  const std::complex<double> z = std::polar(1.0, omega);
  const Eigen::MatrixXcd zi_a = z * Eigen::MatrixXcd::Identity(n, n) - model.A.cast<std::complex<double>>();
  const Eigen::MatrixXcd x = zi_a.partialPivLu().solve(model.B.cast<std::complex<double>>());
  return model.C.cast<std::complex<double>>() * x + model.D.cast<std::complex<double>>();
}

double MaxFrequencyResponseError(const StateSpaceModel& m1, const StateSpaceModel& m2, int grid_points) {
  double worst = 0.0;
  const int points = std::max(grid_points, 2);
  for (int k = 0; k < points; ++k) {
    const double omega = std::numbers::pi * k / (points - 1);
    const Eigen::MatrixXcd diff = FrequencyResponse(m1, omega) - FrequencyResponse(m2, omega);
    worst = std::max(worst, Eigen::JacobiSVD<Eigen::MatrixXcd>(diff).singularValues()[0]);
  }
  return worst;
}

double SpectralRadius(const Eigen::MatrixXd& A) {
  if (A.rows() == 0) return 0.0;
  return Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues().cwiseAbs().maxCoeff();
}

double H2Norm(const StateSpaceModel& model) {
  const double rho = SpectralRadius(model.A);
  if (!(rho < 1.0)) {
    std::ostringstream msg;
    msg << "H2 norm: the state matrix has spectral radius " << rho << "; the H2 norm exists only for a stable model";
    throw std::domain_error(msg.str());
  }
  // Smith doubling: W_{k+1} = W_k + A_k W_k A_k^T, A_{k+1} = A_k^2, W_0 = B B^T.
  Eigen::MatrixXd a = model.A;
  Eigen::MatrixXd w = model.B * model.B.transpose();
  for (int it = 0; it < 200; ++it) {
    const Eigen::MatrixXd increment = a * w * a.transpose();
    w += increment;
    a = a * a;
    if (increment.norm() <= 1e-17 * w.norm() || a.norm() < 1e-300) break;
  }
  const double value = (model.C * w * model.C.transpose()).trace() + model.D.squaredNorm();
  return std::sqrt(std::max(0.0, value));
}

double H2NormOfDifference(const StateSpaceModel& m1, const StateSpaceModel& m2) {
  if (m1.Inputs() != m2.Inputs() || m1.Outputs() != m2.Outputs()) {
    throw std::invalid_argument("H2 norm of the difference: the two models have different numbers of inputs or outputs");
  }
  const Eigen::Index n1 = m1.Order();
  const Eigen::Index n2 = m2.Order();
  StateSpaceModel diff;
  diff.A = Eigen::MatrixXd::Zero(n1 + n2, n1 + n2);
  diff.A.topLeftCorner(n1, n1) = m1.A;
  diff.A.bottomRightCorner(n2, n2) = m2.A;
  diff.B.resize(n1 + n2, m1.Inputs());
  diff.B << m1.B, m2.B;
  diff.C.resize(m1.Outputs(), n1 + n2);
  diff.C << m1.C, -m2.C;
  diff.D = m1.D - m2.D;
  return H2Norm(diff);
}

}  // namespace vodoe::estimation
