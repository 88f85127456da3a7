#include "estimation/subspace/kalman_predictor.h"

#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "estimation/subspace/model_invariants.h"

namespace vodoe::estimation {

namespace {

PredictorSystem BuildPredictor(const StateSpaceModel& model, const Eigen::MatrixXd& K,
                               const std::vector<Eigen::Index>& outputs, const char* name,
                               const PredictorOptions& options) {
  ValidateStateSpaceModel(model, std::string(name));
  if (K.rows() != model.Order() || K.cols() != model.Outputs()) {
    std::ostringstream msg;
    msg << name << ": the gain K is " << K.rows() << " x " << K.cols() << "; it must be " << model.Order() << " x "
        << model.Outputs() << " (order x outputs)";
    throw std::invalid_argument(msg.str());
  }
  const Eigen::Index n = model.Order();
  const Eigen::Index m = model.Inputs();
  const Eigen::Index q = static_cast<Eigen::Index>(outputs.size());
  const Eigen::MatrixXd k_sel = K(Eigen::all, outputs);
  const Eigen::MatrixXd c_sel = model.C(outputs, Eigen::all);
  const Eigen::MatrixXd d_sel = model.D(outputs, Eigen::all);
  PredictorSystem p;
  p.A = model.A - k_sel * c_sel;
  p.B.resize(n, m + q);
  p.B << model.B - k_sel * d_sel, k_sel;
  p.C = model.C;
  p.D = Eigen::MatrixXd::Zero(model.Outputs(), m + q);
  p.D.leftCols(m) = model.D;
  p.measured_outputs = outputs;
  p.spectral_radius = SpectralRadius(p.A);
  p.stable = p.spectral_radius < 1.0;
  if (!p.stable && !options.allow_unstable) {
    std::ostringstream msg;
    msg << name << ": the predictor matrix A - K C has spectral radius " << p.spectral_radius
        << " >= 1, so the one-step predictions would diverge; the gain K does not stabilise this model "
           "(re-estimate K from the model's own Riccati equation, or set allow_unstable to study it)";
    throw std::domain_error(msg.str());
  }
  return p;
}

}  // namespace

PredictorSystem CompletePredictor(const StateSpaceModel& model, const Eigen::MatrixXd& K,
                                  const PredictorOptions& options) {
  std::vector<Eigen::Index> all(static_cast<std::size_t>(model.Outputs()));
  std::iota(all.begin(), all.end(), Eigen::Index{0});
  return BuildPredictor(model, K, all, "complete Kalman predictor (eq. 3.59-3.63)", options);
}

PredictorSystem PartialPredictor(const StateSpaceModel& model, const Eigen::MatrixXd& K, Eigen::Index measured_output,
                                 const PredictorOptions& options) {
  if (measured_output < 0 || measured_output >= model.Outputs()) {
    std::ostringstream msg;
    msg << "partial Kalman predictor (eq. 3.64-3.68): output " << measured_output << " does not exist; the model has "
        << model.Outputs() << " outputs (0-based)";
    throw std::invalid_argument(msg.str());
  }
  return BuildPredictor(model, K, {measured_output}, "partial Kalman predictor (eq. 3.64-3.68)", options);
}

Eigen::MatrixXd PredictOneStep(const PredictorSystem& predictor, const Eigen::MatrixXd& u, const Eigen::MatrixXd& y,
                               const Eigen::VectorXd& x0) {
  const Eigen::Index m = predictor.B.cols() - static_cast<Eigen::Index>(predictor.measured_outputs.size());
  if (u.rows() != y.rows() || u.cols() != m || y.cols() != predictor.C.rows() || x0.size() != predictor.A.rows()) {
    throw std::invalid_argument("one-step prediction: the sizes of u, y and x0 do not fit the predictor");
  }
  const Eigen::Index q = static_cast<Eigen::Index>(predictor.measured_outputs.size());
  Eigen::MatrixXd y_hat(y.rows(), y.cols());
  Eigen::VectorXd x = x0;
  Eigen::VectorXd input(m + q);
  for (Eigen::Index t = 0; t < y.rows(); ++t) {
    input.head(m) = u.row(t).transpose();
    for (Eigen::Index i = 0; i < q; ++i) input[m + i] = y(t, predictor.measured_outputs[static_cast<std::size_t>(i)]);
    y_hat.row(t) = (predictor.C * x + predictor.D * input).transpose();
    x = predictor.A * x + predictor.B * input;  // eq. 3.59 / 3.64
  }
  return y_hat;
}

TimeVaryingPrediction PredictTimeVarying(const StateSpaceModel& model, const KalmanNoiseModel& noise,
                                         const Eigen::MatrixXd& u, const Eigen::MatrixXd& y) {
  ValidateStateSpaceModel(model, "time-varying Kalman predictor (eq. 3.57)");
  const Eigen::Index n = model.Order();
  const Eigen::Index l = model.Outputs();
  const Eigen::MatrixXd S = noise.S.size() == 0 ? Eigen::MatrixXd::Zero(n, l) : noise.S;
  if (noise.W.rows() != n || noise.W.cols() != n || noise.V.rows() != l || noise.V.cols() != l || S.rows() != n ||
      S.cols() != l || noise.x1.size() != n || noise.P1.rows() != n || noise.P1.cols() != n || u.rows() != y.rows() ||
      u.cols() != model.Inputs() || y.cols() != l) {
    throw std::invalid_argument(
        "time-varying Kalman predictor (eq. 3.57): the sizes of W, V, S, x1, P1, u and y do not fit the model");
  }
  TimeVaryingPrediction out;
  out.y_hat.resize(y.rows(), l);
  out.K.reserve(static_cast<std::size_t>(y.rows()));
  Eigen::VectorXd x = noise.x1;   // eq. 3.54 / 3.57: x(1|0) = x1
  Eigen::MatrixXd P = noise.P1;   // eq. 3.55
  for (Eigen::Index t = 0; t < y.rows(); ++t) {
    const Eigen::VectorXd ut = u.row(t).transpose();
    const Eigen::VectorXd y_pred = model.C * x + model.D * ut;  // eq. 3.42
    out.y_hat.row(t) = y_pred.transpose();
    const Eigen::MatrixXd lambda = model.C * P * model.C.transpose() + noise.V;  // eq. 3.48
    Eigen::LDLT<Eigen::MatrixXd> ldlt(lambda);
    if (ldlt.info() != Eigen::Success) {
      std::ostringstream msg;
      msg << "time-varying Kalman predictor (eq. 3.57): the innovation covariance H P H^T + V is singular at step " << t
          << "; V must be positive definite";
      throw std::runtime_error(msg.str());
    }
    const Eigen::MatrixXd gain =
        ldlt.solve((model.A * P * model.C.transpose() + S).transpose()).transpose();  // eq. 3.50
    x = model.A * x + model.B * ut + gain * (y.row(t).transpose() - y_pred);      // eq. 3.57
    P = model.A * P * model.A.transpose() + noise.W - gain * lambda * gain.transpose();  // eq. 3.52
    P = 0.5 * (P + P.transpose());
    out.K.push_back(gain);
  }
  out.P_final = P;
  return out;
}

AbsoluteErrorStats AbsoluteErrorStatistics(const Eigen::MatrixXd& y, const Eigen::MatrixXd& y_hat) {
  if (y.rows() != y_hat.rows() || y.cols() != y_hat.cols() || y.rows() < 2) {
    throw std::invalid_argument("E_abs statistics (eq. 3.70): y and yy must have the same size and at least 2 samples");
  }
  AbsoluteErrorStats st;
  st.e_abs = (y - y_hat).rowwise().norm();
  st.mean = st.e_abs.mean();
  st.sd = std::sqrt((st.e_abs.array() - st.mean).square().sum() / static_cast<double>(st.e_abs.size() - 1));
  return st;
}

}  // namespace vodoe::estimation
