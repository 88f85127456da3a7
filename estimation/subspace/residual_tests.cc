#include "estimation/subspace/residual_tests.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <boost/math/distributions/chi_squared.hpp>

#include "estimation/subspace/block_hankel.h"

namespace vodoe::estimation {

namespace {

double ChiSquaredUpperTail(double statistic, double df) {
  if (!(df > 0.0) || !std::isfinite(statistic)) return std::numeric_limits<double>::quiet_NaN();
  return boost::math::cdf(boost::math::complement(boost::math::chi_squared(df), std::max(statistic, 0.0)));
}

}  // namespace

ResidualTests TestResiduals(const Eigen::MatrixXd& e, const Eigen::MatrixXd& u, int lags) {
  const Eigen::Index T = e.rows();
  const Eigen::Index l = e.cols();
  const Eigen::Index m = u.cols();
  if (lags < 1 || T < 4 * static_cast<Eigen::Index>(lags) || (m > 0 && u.rows() != T)) {
    std::ostringstream msg;
    msg << "residual tests: " << T << " residuals and " << u.rows() << " input samples do not allow " << lags
        << " lags (at least 4 samples a lag, the same count of both)";
    throw std::invalid_argument(msg.str());
  }
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  ResidualTests rt;
  rt.lags = lags;
  rt.ljung_box_q.resize(l);
  rt.ljung_box_p.resize(l);
  rt.cross_statistic = Eigen::VectorXd::Constant(l, kNaN);
  rt.cross_df = Eigen::VectorXd::Constant(l, kNaN);
  rt.cross_p = Eigen::VectorXd::Constant(l, kNaN);
  const double t = static_cast<double>(T);
  for (Eigen::Index j = 0; j < l; ++j) {
    const Eigen::VectorXd c = e.col(j).array() - e.col(j).mean();
    const double c0 = c.squaredNorm();
    double q = 0.0;
    for (int k = 1; k <= lags; ++k) {
      const double rk = c0 > 0.0 ? c.head(T - k).dot(c.tail(T - k)) / c0 : 0.0;
      q += rk * rk / (t - k);
    }
    rt.ljung_box_q[j] = t * (t + 2.0) * q;
    rt.ljung_box_p[j] = ChiSquaredUpperTail(rt.ljung_box_q[j], lags);
  }
  if (m == 0) return rt;

  // Rows t = h .. T-1: e(t) against [u(t-1) … u(t-h)] and a constant (the columns' means), by
  // the normal equations: the Gram matrix of the lagged inputs is that of their block-Hankel
  // matrix (block row b holds u(b .. b+rows-1), i.e. lag h − b), which BlockHankelGram sums in
  // O(h m² T) instead of the O(T (h m)²) of a QR of the regressors.
  const Eigen::Index rows = T - lags;
  const Eigen::Index p = m * lags;
  const RowMajorMatrixXd signal = u;
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(p + 1, p + 1);
  gram.topLeftCorner(p, p) = BlockHankelGram(signal, lags, rows);
  Eigen::VectorXd sums(p);
  for (Eigen::Index b = 0; b < lags; ++b) sums.segment(b * m, m) = u.middleRows(b, rows).colwise().sum().transpose();
  gram.topRightCorner(p, 1) = sums;
  gram.bottomLeftCorner(1, p) = sums.transpose();
  gram(p, p) = static_cast<double>(rows);
  // Unit diagonal, so that the rank threshold reads as a share of each regressor's own size.
  const Eigen::VectorXd scale = gram.diagonal().cwiseMax(std::numeric_limits<double>::min()).cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd scaled = scale.asDiagonal() * gram * scale.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(scaled);
  // Smooth inputs make the lagged columns nearly dependent (a sum of q sinusoids spans 2q
  // dimensions whatever the lags): directions of the scaled Gram matrix below 1e-10 of its
  // largest eigenvalue are left out, and the degrees of freedom are the directions kept.
  const Eigen::VectorXd lambda = eig.eigenvalues();
  const double cutoff = 1e-10 * lambda.maxCoeff();
  Eigen::Index kept = 0;
  for (Eigen::Index i = 0; i <= p; ++i) kept += lambda[i] > cutoff;
  const double rank = static_cast<double>(kept - 1);  // less the constant
  for (Eigen::Index j = 0; j < l; ++j) {
    const Eigen::VectorXd target = e.col(j).tail(rows).array() - e.col(j).tail(rows).mean();
    const double total = target.squaredNorm();
    if (!(total > 0.0) || rank <= 0.0) continue;
    Eigen::VectorXd b(p + 1);
    for (Eigen::Index k = 0; k < lags; ++k) b.segment(k * m, m) = u.middleRows(k, rows).transpose() * target;
    b[p] = 0.0;  // the centred target against the constant
    // ‖projection‖² = bᵀ G⁺ b over the kept directions.
    const Eigen::VectorXd c = eig.eigenvectors().transpose() * scale.cwiseProduct(b);
    double fitted = 0.0;
    for (Eigen::Index i = 0; i <= p; ++i) {
      if (lambda[i] > cutoff) fitted += c[i] * c[i] / lambda[i];
    }
    const double r2 = std::min(fitted / total, 1.0);
    rt.cross_statistic[j] = static_cast<double>(rows) * r2;
    rt.cross_df[j] = rank;
    rt.cross_p[j] = ChiSquaredUpperTail(rt.cross_statistic[j], rank);
  }
  return rt;
}

}  // namespace vodoe::estimation
