#include "estimation/linear_model/wild_bootstrap_anova.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/QR>

namespace vodoe::estimation {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

WildBootstrapAnova::WildBootstrapAnova(const DesignMatrix& design, HcType type) : wald_(design, type) {
  const Eigen::MatrixXd& x = design.matrix;
  const Eigen::Index n = x.rows(), p = x.cols();
  for (std::size_t t = 0; t < design.term_start.size(); ++t) {
    const Eigen::Index start = design.term_start[t], df = design.term_columns[t];
    Eigen::MatrixXd a(n, p - df);
    a.leftCols(start) = x.leftCols(start);
    a.rightCols(p - start - df) = x.rightCols(p - start - df);
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
    restricted_basis_.push_back(qr.householderQ() * Eigen::MatrixXd::Identity(n, a.cols()));
    restricted_leverage_.push_back(restricted_basis_.back().rowwise().squaredNorm());
  }
}

Eigen::VectorXd WildBootstrapAnova::RestrictedResiduals(std::size_t term, const Eigen::Ref<const Eigen::VectorXd>& y) const {
  const Eigen::MatrixXd& q = restricted_basis_.at(term);
  // Projected out twice: the second pass removes the round-off of the first (values of 1e-4
  // with a large intercept would otherwise keep a part in the span of X̃_t).
  Eigen::VectorXd u = y - q * (q.transpose() * y);
  u -= q * (q.transpose() * u);
  return u;
}

WildBootstrapResult WildBootstrapAnova::Test(const Eigen::Ref<const Eigen::VectorXd>& y,
                                             const std::function<Eigen::MatrixXd(std::size_t term)>& multipliers) const {
  const std::vector<double> observed = wald_.Statistics(y);  // checks the length and finiteness
  const Eigen::Index n = y.size();
  WildBootstrapResult out;
  out.w = observed;
  out.p.assign(observed.size(), kNaN);
  out.undefined_draws.assign(observed.size(), 0);
  for (std::size_t t = 0; t < observed.size(); ++t) {
    if (!std::isfinite(observed[t])) continue;
    const Eigen::MatrixXd v = multipliers(t);
    if (v.rows() != n || v.cols() < 1) {
      throw std::invalid_argument("The wild bootstrap of term " + std::to_string(t + 1) + " was given multipliers of " +
                                  std::to_string(v.rows()) + " × " + std::to_string(v.cols()) + " for a design of " +
                                  std::to_string(n) + " runs.");
    }
    // Step 1: f(ũ_i) = ũ_i / √(1 − h̃_i), 0 at restricted leverage 1.
    const Eigen::VectorXd u = RestrictedResiduals(t, y);
    const Eigen::VectorXd& h = restricted_leverage_[t];
    Eigen::VectorXd f(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double rest = 1.0 - h[i];
      f[i] = rest < kLeverageOneTolerance ? 0.0 : u[i] / std::sqrt(rest);
    }
    // Steps 2–3: W*(X̃β̃ + f ∘ v*) = W*(f ∘ v*).
    const Eigen::VectorXd draws = wald_.TermStatistics(t, v.array().colwise() * f.array());
    int at_least = 0;
    for (Eigen::Index b = 0; b < draws.size(); ++b) {
      if (std::isnan(draws[b])) {
        ++out.undefined_draws[t];
        ++at_least;
      } else if (draws[b] >= observed[t]) {
        ++at_least;
      }
    }
    out.p[t] = (1.0 + at_least) / (1.0 + static_cast<double>(draws.size()));
  }
  return out;
}

}  // namespace vodoe::estimation
