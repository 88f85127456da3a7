#include "estimation/linear_model/wild_bootstrap_anova.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "estimation/linear_model/reduced_model_basis.h"

namespace vodoe::estimation {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

WildBootstrapAnova::WildBootstrapAnova(const DesignMatrix& design, HcType type)
    : wald_(design, type), restricted_basis_(TypeIIIReducedBases(design)) {
  for (const Eigen::MatrixXd& q : restricted_basis_) restricted_leverage_.push_back(q.rowwise().squaredNorm());
}

Eigen::VectorXd WildBootstrapAnova::RestrictedResiduals(std::size_t term, const Eigen::Ref<const Eigen::VectorXd>& y) const {
  return ResidualOn(restricted_basis_.at(term), y);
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
