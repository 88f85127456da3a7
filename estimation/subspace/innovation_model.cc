#include "estimation/subspace/innovation_model.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "estimation/subspace/riccati.h"

namespace vodoe::estimation {

namespace {

// The steady-state Kalman predictor of the noise model (Q, S, R already in `im`), or K = 0 when
// R is negligible against the output power.
void SolveInnovationForm(const StateSpaceModel& model, double mean_output_power, const InnovationModelOptions& options,
                         InnovationModel& im) {
  const double r_max = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(im.R, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
  if (!(r_max > options.deterministic_threshold * mean_output_power)) {
    im.deterministic = true;
    im.K = Eigen::MatrixXd::Zero(model.Order(), model.Outputs());
    im.innovation_cov = im.R;
    return;
  }
  const KalmanSteadyState ss = SolveKalmanDare(model.A, model.C, im.Q, im.R, im.S);
  im.K = ss.K;
  im.innovation_cov = ss.innovation_cov;
}

}  // namespace

InnovationModel EstimateInnovationModel(const StateSpaceModel& model, const Eigen::MatrixXd& states,
                                        const Eigen::Ref<const Eigen::MatrixXd>& u,
                                        const Eigen::Ref<const Eigen::MatrixXd>& y,
                                        const InnovationModelOptions& options) {
  const Eigen::Index n = model.Order();
  const Eigen::Index l = model.Outputs();
  const Eigen::Index T = states.cols();
  if (states.rows() != n || u.rows() != T || y.rows() != T || T < 2) {
    std::ostringstream msg;
    msg << "innovation model: " << states.cols() << " states of dimension " << states.rows() << " do not match "
        << u.rows() << " input and " << y.rows() << " output samples of a model of order " << n;
    throw std::invalid_argument(msg.str());
  }
  // Residual covariances accumulated over chunks of samples (no T-long temporaries).
  const Eigen::Index count = T - 1;
  constexpr Eigen::Index kChunk = 512;
  InnovationModel im;
  im.Q = Eigen::MatrixXd::Zero(n, n);
  im.S = Eigen::MatrixXd::Zero(n, l);
  im.R = Eigen::MatrixXd::Zero(l, l);
  Eigen::MatrixXd w(n, kChunk), v(l, kChunk);
  for (Eigen::Index t = 0; t < count; t += kChunk) {
    const Eigen::Index c = std::min(kChunk, count - t);
    auto wc = w.leftCols(c);
    auto vc = v.leftCols(c);
    wc = states.middleCols(t + 1, c);
    wc.noalias() -= model.A * states.middleCols(t, c);
    wc.noalias() -= model.B * u.middleRows(t, c).transpose();
    vc = y.middleRows(t, c).transpose();
    vc.noalias() -= model.C * states.middleCols(t, c);
    vc.noalias() -= model.D * u.middleRows(t, c).transpose();
    im.Q.noalias() += wc * wc.transpose();
    im.S.noalias() += wc * vc.transpose();
    im.R.noalias() += vc * vc.transpose();
  }
  const double scale = 1.0 / static_cast<double>(count);
  im.Q *= scale;
  im.S *= scale;
  im.R *= scale;
  SolveInnovationForm(model, y.squaredNorm() / static_cast<double>(T * l), options, im);
  return im;
}

InnovationModel InnovationModelFromResidualFactor(const StateSpaceModel& model, const Eigen::MatrixXd& residual_factor,
                                                  Eigen::Index samples, double mean_output_power,
                                                  const InnovationModelOptions& options) {
  const Eigen::Index n = model.Order();
  const Eigen::Index l = model.Outputs();
  if (residual_factor.rows() != n + l || samples < 1) {
    std::ostringstream msg;
    msg << "innovation model: a residual factor of " << residual_factor.rows() << " rows over " << samples
        << " samples does not fit a model of order " << n << " with " << l << " outputs (n + l rows are needed)";
    throw std::invalid_argument(msg.str());
  }
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(n + l, n + l);
  cov.selfadjointView<Eigen::Lower>().rankUpdate(residual_factor, 1.0 / static_cast<double>(samples));
  cov = cov.selfadjointView<Eigen::Lower>();
  InnovationModel im;
  im.Q = cov.topLeftCorner(n, n);
  im.S = cov.topRightCorner(n, l);
  im.R = cov.bottomRightCorner(l, l);
  SolveInnovationForm(model, mean_output_power, options, im);
  return im;
}

}  // namespace vodoe::estimation
