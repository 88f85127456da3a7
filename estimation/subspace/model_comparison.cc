#include "estimation/subspace/model_comparison.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "estimation/subspace/model_invariants.h"

namespace vodoe::estimation {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::VectorXd SortedModuli(const Eigen::MatrixXd& a) {
  const Eigen::VectorXcd eig = SortedEigenvalues(a);  // decreasing modulus
  Eigen::VectorXd m(eig.size());
  for (Eigen::Index i = 0; i < eig.size(); ++i) m[i] = std::abs(eig[i]);
  return m;
}

// ‖m1 − m2‖₂ / ‖m2‖₂, NaN when either is unstable or ‖m2‖₂ = 0.
double RelativeH2(const StateSpaceModel& m1, const StateSpaceModel& m2) {
  try {
    const double truth = H2Norm(m2);
    if (!(truth > 0.0)) return kNaN;
    return H2NormOfDifference(m1, m2) / truth;
  } catch (const std::domain_error&) {
    return kNaN;
  }
}

// The noise channel (A, K Σe^½, C, Σe^½) of an innovation model.
StateSpaceModel NoiseChannel(const InnovationForm& f) {
  const Eigen::MatrixXd root = SymmetricSquareRoot(f.innovation_cov);
  return {.A = f.model.A, .B = f.K * root, .C = f.model.C, .D = root};
}

void Check(const InnovationForm& f, const char* what) {
  const StateSpaceModel& m = f.model;
  ValidateStateSpaceModel(m, what);
  if (f.K.rows() != m.Order() || f.K.cols() != m.Outputs()) {
    throw std::invalid_argument(std::string("The ") + what + " has a K of " + std::to_string(f.K.rows()) + " x " +
                                std::to_string(f.K.cols()) + ", expected order x outputs = " +
                                std::to_string(m.Order()) + " x " + std::to_string(m.Outputs()) + ".");
  }
  if (f.innovation_cov.rows() != m.Outputs() || f.innovation_cov.cols() != m.Outputs()) {
    throw std::invalid_argument(std::string("The ") + what + " has an innovation covariance of " +
                                std::to_string(f.innovation_cov.rows()) + " x " + std::to_string(f.innovation_cov.cols()) +
                                ", expected outputs x outputs = " + std::to_string(m.Outputs()) + " squared.");
  }
}

}  // namespace

InnovationForm MakeInnovationForm(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& c,
                                  const Eigen::MatrixXd& k, const Eigen::MatrixXd& innovation_cov) {
  return {.model = {.A = a, .B = b, .C = c, .D = Eigen::MatrixXd::Zero(c.rows(), b.cols())},
          .K = k,
          .innovation_cov = innovation_cov};
}

Eigen::MatrixXd SymmetricSquareRoot(const Eigen::MatrixXd& s) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (s + s.transpose()));
  const Eigen::VectorXd root = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return eig.eigenvectors() * root.asDiagonal() * eig.eigenvectors().transpose();
}

ModelComparison CompareInnovationModels(const InnovationForm& identified, const InnovationForm& truth, int grid_points) {
  Check(identified, "identified model");
  Check(truth, "true model");
  if (identified.model.Inputs() != truth.model.Inputs() || identified.model.Outputs() != truth.model.Outputs()) {
    throw std::invalid_argument("The identified model has " + std::to_string(identified.model.Inputs()) + " inputs and " +
                                std::to_string(identified.model.Outputs()) + " outputs, the true model " +
                                std::to_string(truth.model.Inputs()) + " and " + std::to_string(truth.model.Outputs()) +
                                "; they cannot be compared.");
  }
  if (grid_points < 2) throw std::invalid_argument("The frequency grid needs at least 2 points, not " + std::to_string(grid_points) + ".");
  ModelComparison c;
  c.eig_abs = SortedModuli(identified.model.A);
  c.eig_abs_true = SortedModuli(truth.model.A);
  c.rel_h2_error = RelativeH2(identified.model, truth.model);
  c.rel_h2_noise_error = RelativeH2(NoiseChannel(identified), NoiseChannel(truth));
  double worst = 0.0;
  for (int i = 0; i < grid_points; ++i) {
    const double omega = std::numbers::pi * i / (grid_points - 1);
    const Eigen::MatrixXcd g = FrequencyResponse(identified.model, omega), gt = FrequencyResponse(truth.model, omega);
    const double denom = Eigen::JacobiSVD<Eigen::MatrixXcd>(gt).singularValues()(0);
    const double num = Eigen::JacobiSVD<Eigen::MatrixXcd>(g - gt).singularValues()(0);
    if (!(denom > 0.0)) {
      worst = kNaN;
      break;
    }
    worst = std::max(worst, num / denom);
  }
  c.rel_freq_error = worst;
  return c;
}

}  // namespace vodoe::estimation
