#include "estimation/subspace/innovation_model.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "estimation/subspace/riccati.h"

namespace vodoe::estimation {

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
  const double output_power = y.squaredNorm() / static_cast<double>(T * l);
  const double r_max = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(im.R, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
  if (!(r_max > options.deterministic_threshold * output_power)) {
    im.deterministic = true;
    im.K = Eigen::MatrixXd::Zero(n, l);
    im.innovation_cov = im.R;
    return im;
  }
  const KalmanSteadyState ss = SolveKalmanDare(model.A, model.C, im.Q, im.R, im.S);
  im.K = ss.K;
  im.innovation_cov = ss.innovation_cov;
  return im;
}

}  // namespace vodoe::estimation
