#include "estimation/linear_model/regression.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/QR>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/students_t.hpp>

namespace vodoe::estimation {


RegressionFit FitRegression(const Eigen::Ref<const Eigen::MatrixXd>& x, const Eigen::Ref<const Eigen::VectorXd>& y,
                            const std::vector<std::string>& names, const RegressionOptions& options) {
  const Eigen::Index n = x.rows();
  if (y.size() != n) {
    throw std::invalid_argument("The response has " + std::to_string(y.size()) + " values but the regressors have " +
                                std::to_string(n) + " rows.");
  }
  if (!names.empty() && static_cast<Eigen::Index>(names.size()) != x.cols()) {
    throw std::invalid_argument("There are " + std::to_string(names.size()) + " regressor names for " +
                                std::to_string(x.cols()) + " regressor columns.");
  }
  if (!(options.confidence > 0.0 && options.confidence < 1.0)) {
    throw std::invalid_argument("The confidence level " + std::to_string(options.confidence) +
                                " is not in (0, 1).");
  }
  std::vector<std::string> labels;
  if (options.intercept) labels.push_back("(Intercept)");
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    labels.push_back(names.empty() ? "x" + std::to_string(j + 1) : names[static_cast<std::size_t>(j)]);
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!std::isfinite(y[i])) {
      throw std::invalid_argument("The response is not finite in row " + std::to_string(i + 1) + ".");
    }
    for (Eigen::Index j = 0; j < x.cols(); ++j) {
      if (!std::isfinite(x(i, j))) {
        throw std::invalid_argument("Regressor '" + labels[static_cast<std::size_t>(j + (options.intercept ? 1 : 0))] +
                                    "' is not finite in row " + std::to_string(i + 1) + ".");
      }
    }
  }
  const Eigen::Index p = x.cols() + (options.intercept ? 1 : 0);
  if (p == 0) throw std::invalid_argument("A regression needs at least one regressor or an intercept.");
  if (n <= p) {
    throw std::invalid_argument("The regression has " + std::to_string(p) + " coefficients for " + std::to_string(n) +
                                " observations, so no degrees of freedom are left for the residual.");
  }
  Eigen::MatrixXd a(n, p);
  if (options.intercept) a.col(0).setOnes();
  a.rightCols(x.cols()) = x;
  // Column scaling to unit norm.
  Eigen::VectorXd scale = a.colwise().norm().transpose();
  for (Eigen::Index j = 0; j < p; ++j) {
    if (scale[j] == 0.0) {
      throw std::invalid_argument("Regressor '" + labels[static_cast<std::size_t>(j)] +
                                  "' is zero in every row, so its coefficient cannot be estimated.");
    }
  }
  // The factorization is done in long double (64-bit mantissa on x86-64): the ill-conditioned
  // polynomial problems lose about log10(cond) digits, which double alone cannot spare.
  using MatrixL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  using VectorL = Eigen::Matrix<long double, Eigen::Dynamic, 1>;
  // Scaled in long double too: scaling in double would perturb every entry by 1e-16 relative.
  const MatrixL as = a.cast<long double>() * scale.cast<long double>().cwiseInverse().asDiagonal();
  const VectorL yl = y.cast<long double>();
  Eigen::ColPivHouseholderQR<MatrixL> qr(as);
  qr.setThreshold(static_cast<long double>(options.rank_tolerance));
  if (qr.rank() < p) {
    const Eigen::Index bad = qr.colsPermutation().indices()[qr.rank()];
    throw std::invalid_argument("Regressor '" + labels[static_cast<std::size_t>(bad)] +
                                "' is (numerically) a linear combination of the other regressors, so the "
                                "coefficients are not identifiable; drop one of them.");
  }
  VectorL bs = qr.solve(yl);
  for (int k = 0; k < options.refinement_steps; ++k) bs += qr.solve(VectorL(yl - as * bs));
  const Eigen::VectorXd beta = (bs.array() / scale.cast<long double>().array()).cast<double>();
  const VectorL residual_l = yl - as * bs;

  RegressionFit fit;
  fit.intercept = options.intercept;
  fit.confidence = options.confidence;
  fit.residuals = residual_l.cast<double>();
  fit.fitted = y - fit.residuals;
  fit.df_residual = static_cast<double>(n - p);
  fit.ss_residual = static_cast<double>(residual_l.squaredNorm());
  double ss_total;
  if (options.intercept) {
    const double m0 = y.mean();
    const double m = m0 + (y.array() - m0).mean();
    ss_total = (y.array() - m).matrix().squaredNorm();
  } else {
    ss_total = y.squaredNorm();
  }
  fit.ss_regression = ss_total - fit.ss_residual;
  fit.residual_sd = std::sqrt(fit.ss_residual / fit.df_residual);
  fit.r_squared = 1.0 - fit.ss_residual / ss_total;
  const double df_model = static_cast<double>(p - (options.intercept ? 1 : 0));
  const double df_total = static_cast<double>(n - (options.intercept ? 1 : 0));
  fit.adj_r_squared = 1.0 - (1.0 - fit.r_squared) * df_total / fit.df_residual;
  if (df_model > 0) {
    fit.f = (fit.ss_regression / df_model) / (fit.ss_residual / fit.df_residual);
    if (std::isfinite(fit.f) && fit.f > 0) {
      fit.p_f = boost::math::cdf(boost::math::complement(
          boost::math::fisher_f_distribution<double>(df_model, fit.df_residual), fit.f));
    } else {
      fit.p_f = std::isinf(fit.f) ? 0.0 : 1.0;
    }
  }
  // (X'X)^{-1} = D^{-1} P R^{-1} R^{-T} P' D^{-1}.
  const MatrixL r = qr.matrixR().topLeftCorner(p, p).triangularView<Eigen::Upper>();
  const MatrixL r_inv = r.triangularView<Eigen::Upper>().solve(MatrixL::Identity(p, p));
  const Eigen::MatrixXd cov_perm = (r_inv * r_inv.transpose()).cast<double>();
  Eigen::MatrixXd cov_scaled(p, p);
  const auto& perm = qr.colsPermutation().indices();
  for (Eigen::Index i = 0; i < p; ++i) {
    for (Eigen::Index j = 0; j < p; ++j) cov_scaled(perm[i], perm[j]) = cov_perm(i, j);
  }
  fit.unscaled_covariance = scale.cwiseInverse().asDiagonal() * cov_scaled * scale.cwiseInverse().asDiagonal();

  const boost::math::students_t_distribution<double> t_dist(fit.df_residual);
  const double t_quantile = boost::math::quantile(boost::math::complement(t_dist, (1.0 - options.confidence) / 2));
  for (Eigen::Index j = 0; j < p; ++j) {
    Coefficient c;
    c.name = labels[static_cast<std::size_t>(j)];
    c.estimate = beta[j];
    c.std_error = fit.residual_sd * std::sqrt(fit.unscaled_covariance(j, j));
    c.t = c.estimate / c.std_error;
    c.p = (c.std_error > 0.0) ? 2.0 * boost::math::cdf(boost::math::complement(t_dist, std::abs(c.t)))
                              : (c.estimate == 0.0 ? 1.0 : 0.0);
    c.ci_low = c.estimate - t_quantile * c.std_error;
    c.ci_high = c.estimate + t_quantile * c.std_error;
    fit.coefficients.push_back(c);
  }
  return fit;
}

Prediction PredictResponse(const RegressionFit& fit, const Eigen::Ref<const Eigen::VectorXd>& x0) {
  const auto p = static_cast<Eigen::Index>(fit.coefficients.size());
  const Eigen::Index regressors = p - (fit.intercept ? 1 : 0);
  if (x0.size() != regressors) {
    throw std::invalid_argument("A prediction needs " + std::to_string(regressors) + " regressor values, got " +
                                std::to_string(x0.size()) + ".");
  }
  Eigen::VectorXd a(p);
  if (fit.intercept) a[0] = 1.0;
  a.tail(regressors) = x0;
  Prediction out;
  for (Eigen::Index j = 0; j < p; ++j) out.fit += a[j] * fit.coefficients[static_cast<std::size_t>(j)].estimate;
  const double leverage = a.dot(fit.unscaled_covariance * a);
  out.se_fit = fit.residual_sd * std::sqrt(leverage);
  const double se_new = fit.residual_sd * std::sqrt(1.0 + leverage);
  const boost::math::students_t_distribution<double> t_dist(fit.df_residual);
  const double t = boost::math::quantile(boost::math::complement(t_dist, (1.0 - fit.confidence) / 2));
  out.confidence_low = out.fit - t * out.se_fit;
  out.confidence_high = out.fit + t * out.se_fit;
  out.prediction_low = out.fit - t * se_new;
  out.prediction_high = out.fit + t * se_new;
  return out;
}

}  // namespace vodoe::estimation
