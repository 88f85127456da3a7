#include "estimation/linear_model/weighted_anova.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/QR>

#include "estimation/linear_model/anova.h"

namespace vodoe::estimation {

WeightedAnova WeightedTypeIII(const DesignMatrix& design, const Eigen::VectorXd& y, const Eigen::VectorXd& weights) {
  const Eigen::MatrixXd& x = design.matrix;
  const Eigen::Index n = x.rows(), p = x.cols();
  if (y.size() != n || weights.size() != n) {
    throw std::invalid_argument("The weighted ANOVA was given " + std::to_string(y.size()) + " values and " +
                                std::to_string(weights.size()) + " weights for a design of " + std::to_string(n) +
                                " runs.");
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!std::isfinite(y[i]) || !std::isfinite(weights[i]) || !(weights[i] > 0.0)) {
      throw std::invalid_argument("The weighted ANOVA needs a finite value and a positive finite weight in every run; run " +
                                  std::to_string(i + 1) + " has value " + std::to_string(y[i]) + " and weight " +
                                  std::to_string(weights[i]) + ".");
    }
  }
  if (n <= p) {
    throw std::invalid_argument("The weighted ANOVA has " + std::to_string(p) + " parameters for " + std::to_string(n) +
                                " runs: no error degrees of freedom.");
  }
  const Eigen::VectorXd root = weights.cwiseSqrt();
  const Eigen::MatrixXd xw = root.asDiagonal() * x;
  const Eigen::VectorXd yw = root.cwiseProduct(y);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(xw);
  const Eigen::MatrixXd r = qr.matrixQR().topRows(p).triangularView<Eigen::Upper>();
  const Eigen::VectorXd c = (qr.householderQ().transpose() * yw).head(p);  // Q' √W y = R b̂
  const Eigen::MatrixXd r_inv = r.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(p, p));
  WeightedAnova out;
  out.error_df = static_cast<double>(n - p);
  out.error_ss = std::max(0.0, yw.squaredNorm() - c.squaredNorm());
  const double ms_error = out.error_ss / out.error_df;
  for (std::size_t t = 0; t < design.term_start.size(); ++t) {
    const Eigen::Index start = design.term_start[t], df = design.term_columns[t];
    // b̂_t = G c with G = rows t of R⁻¹, Cov ∝ G G': SS_t = c' G'(G G')⁻¹ G c = ||Q_G' c||².
    const Eigen::MatrixXd g = r_inv.middleRows(start, df);
    const Eigen::HouseholderQR<Eigen::MatrixXd> gq(g.transpose());
    const Eigen::MatrixXd basis = gq.householderQ() * Eigen::MatrixXd::Identity(p, df);
    const double ss = (basis.transpose() * c).squaredNorm();
    out.ss.push_back(ss);
    out.f.push_back(ss / static_cast<double>(df) / ms_error);
    out.p.push_back(FUpperTail(out.f.back(), static_cast<double>(df), out.error_df));
  }
  return out;
}

}  // namespace vodoe::estimation
