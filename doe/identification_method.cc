#include "doe/identification_method.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

#include "estimation/subspace/kalman_predictor.h"
#include "estimation/subspace/model_characteristics.h"
#include "estimation/subspace/model_invariants.h"
#include "estimation/subspace/subspace_identification.h"

namespace vodoe::doe {
namespace {

std::string Size(Eigen::Index rows, Eigen::Index cols) { return std::to_string(rows) + " x " + std::to_string(cols); }

void ExpectSize(const Eigen::MatrixXd& m, const char* name, Eigen::Index rows, Eigen::Index cols, const std::string& why) {
  if (m.rows() != rows || m.cols() != cols) {
    throw std::invalid_argument(std::string("the identified ") + name + " is " + Size(m.rows(), m.cols()) +
                                "; it must be " + Size(rows, cols) + " (" + why + ")");
  }
}

void ExpectFinite(const Eigen::MatrixXd& m, const char* name) {
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      if (!std::isfinite(m(i, j))) {
        throw std::invalid_argument(std::string("the identified ") + name + " holds " + std::to_string(m(i, j)) +
                                    " at row " + std::to_string(i) + ", column " + std::to_string(j) +
                                    " (0-based); every value must be finite");
      }
    }
  }
}

}  // namespace

void CheckIdentifiedModel(const IdentifiedModel& model, Eigen::Index m, Eigen::Index l, int order, bool feedthrough) {
  const Eigen::Index n = model.A.rows();
  if (n < 1) throw std::invalid_argument("the identified A is empty; a model needs at least one state");
  if (order > 0 && n != order) {
    throw std::invalid_argument("the identified model has order " + std::to_string(n) + " (A is " +
                                Size(model.A.rows(), model.A.cols()) + "); the analysis asks for order " +
                                std::to_string(order));
  }
  ExpectSize(model.A, "A", n, n, "square");
  ExpectSize(model.B, "B", n, m, "states x inputs");
  ExpectSize(model.C, "C", l, n, "outputs x states");
  if (model.D.size() != 0) ExpectSize(model.D, "D", l, m, "outputs x inputs");
  ExpectSize(model.K, "K", n, l, "states x outputs");
  ExpectSize(model.innovation_cov, "innovation covariance", l, l, "outputs x outputs");
  if (model.predictor_x0.size() != 0 && model.predictor_x0.size() != n) {
    throw std::invalid_argument("the identified x0 has " + std::to_string(model.predictor_x0.size()) +
                                " elements; it must have one per state (" + std::to_string(n) + ")");
  }
  ExpectFinite(model.A, "A");
  ExpectFinite(model.B, "B");
  ExpectFinite(model.C, "C");
  ExpectFinite(model.D, "D");
  ExpectFinite(model.K, "K");
  ExpectFinite(model.innovation_cov, "innovation covariance");
  ExpectFinite(model.predictor_x0, "x0");
  if (!feedthrough && model.D.size() != 0 && model.D.cwiseAbs().maxCoeff() != 0.0) {
    throw std::invalid_argument("the identified D is not zero, but the analysis has no feedthrough "
                                "(analysis.ident.feedthrough: false, D = 0)");
  }
  const Eigen::MatrixXd& s = model.innovation_cov;
  const double scale = s.cwiseAbs().maxCoeff();
  if ((s - s.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
    throw std::invalid_argument("the identified innovation covariance is not symmetric");
  }
  if (Eigen::LLT<Eigen::MatrixXd>(0.5 * (s + s.transpose())).info() != Eigen::Success || !(scale > 0.0)) {
    throw std::invalid_argument("the identified innovation covariance is not positive definite");
  }
}

IdentResult DescribeIdentifiedModel(const IdentifiedModel& model, const Eigen::MatrixXd& u, const Eigen::MatrixXd& y) {
  if (u.rows() != y.rows()) {
    throw std::invalid_argument("u has " + std::to_string(u.rows()) + " samples and y " + std::to_string(y.rows()));
  }
  const Eigen::Index n = model.A.rows();
  estimation::StateSpaceModel system{.A = model.A, .B = model.B, .C = model.C,
                                     .D = model.D.size() != 0 ? model.D : Eigen::MatrixXd::Zero(y.cols(), u.cols())};
  const Eigen::VectorXd x0 = model.predictor_x0.size() != 0 ? model.predictor_x0 : Eigen::VectorXd::Zero(n);

  IdentResult r;
  r.order = static_cast<int>(n);
  r.A = model.A;
  r.B = model.B;
  r.C = model.C;
  r.K = model.K;
  r.innovation_cov = model.innovation_cov;
  r.singular_values = model.singular_values;
  const Eigen::VectorXcd eig = estimation::SortedEigenvalues(model.A);
  r.eig_A.assign(eig.data(), eig.data() + eig.size());

  const estimation::ModelCharacteristics mc = estimation::ComputeModelCharacteristics(system, y, {});
  r.dsigma_B = mc.dsigma_B;
  for (int k = 0; k < kAxes && k < mc.sigma_G_max.size(); ++k) r.sigma_G_max[k] = mc.sigma_G_max[k];
  r.e_max = mc.e_max;

  IdentifiedModelChecks checks;
  if (model.checks) {
    checks = *model.checks;
  } else {
    // The checks IdentifySubspace makes of its own noise model, with its default options.
    estimation::SubspaceResult s;
    s.model = system;
    s.K = model.K;
    s.innovation_cov = model.innovation_cov;
    s.predictor_x0 = x0;
    estimation::CheckNoiseModel(u, y, estimation::SubspaceOptions{}, s);
    checks = {.innovation_cov_ratio = s.innovation_cov_ratio, .noise_consistent = s.noise_model_consistent,
              .residual_tests = s.residual_tests};
  }
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  r.innovation_cov_ratio.fill(kNaN);
  r.ljung_box_p.fill(kNaN);
  r.input_correlation_p.fill(kNaN);
  for (int k = 0; k < kAxes && k < checks.innovation_cov_ratio.size(); ++k) r.innovation_cov_ratio[k] = checks.innovation_cov_ratio[k];
  if (checks.residual_tests.lags > 0) {
    for (int k = 0; k < kAxes && k < checks.residual_tests.ljung_box_p.size(); ++k) {
      r.ljung_box_p[k] = checks.residual_tests.ljung_box_p[k];
      r.input_correlation_p[k] = checks.residual_tests.cross_p[k];
    }
  }
  r.noise_consistent = checks.noise_consistent;

  // The thesis' complete one-step predictor (eq. 3.59–3.63) from the predictor's own x̂(0) (the
  // one whose residuals Σe is the covariance of); CompletePredictor throws std::domain_error
  // when A − K C is not stable.
  const estimation::PredictorSystem predictor = estimation::CompletePredictor(system, model.K);
  const Eigen::MatrixXd y_hat = estimation::PredictOneStep(predictor, u, y, x0);
  for (int k = 0; k < kAxes && k < y.cols(); ++k) {
    const estimation::AbsoluteErrorStats stats = estimation::AbsoluteErrorStatistics(y.col(k), y_hat.col(k));
    r.predictor_abs_mean[k] = stats.mean;
    r.predictor_abs_std[k] = stats.sd;
  }
  r.ok = true;
  return r;
}

}  // namespace vodoe::doe
