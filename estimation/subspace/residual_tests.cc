#include "estimation/subspace/residual_tests.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/QR>
#include <boost/math/distributions/chi_squared.hpp>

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

  // Rows t = h .. T-1: e(t) against [u(t-1) … u(t-h)], every column centred.
  const Eigen::Index rows = T - lags;
  Eigen::MatrixXd phi(rows, m * lags);
  for (int k = 1; k <= lags; ++k) phi.middleCols((k - 1) * m, m) = u.middleRows(lags - k, rows);
  phi.rowwise() -= phi.colwise().mean();
  // Smooth inputs make the lagged columns nearly dependent (a sum of q sinusoids spans 2q
  // dimensions whatever the lags): the rank is read off the pivoted QR with a threshold, and the
  // fit is the projection onto the first `rank` Householder directions (ColPivHouseholderQR's
  // solve would use every pivot above rounding, fitting noise directions).
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(phi);
  qr.setThreshold(1e-10);
  const Eigen::Index rank_cols = qr.rank();
  const double rank = static_cast<double>(rank_cols);
  const Eigen::MatrixXd basis = qr.householderQ() * Eigen::MatrixXd::Identity(rows, rank_cols);
  for (Eigen::Index j = 0; j < l; ++j) {
    const Eigen::VectorXd target = e.col(j).tail(rows).array() - e.col(j).tail(rows).mean();
    const double total = target.squaredNorm();
    if (!(total > 0.0) || rank == 0.0) continue;
    const double r2 = (basis.transpose() * target).squaredNorm() / total;
    rt.cross_statistic[j] = static_cast<double>(rows) * r2;
    rt.cross_df[j] = rank;
    rt.cross_p[j] = ChiSquaredUpperTail(rt.cross_statistic[j], rank);
  }
  return rt;
}

}  // namespace vodoe::estimation
