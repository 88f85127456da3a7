#include "doe/allocation_power.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Dense>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/non_central_f.hpp>

namespace vodoe::doe {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Rank threshold of the weighted cell matrix: flags aliasing (a fraction) and empty margins, not imbalance.
constexpr double kRankTolerance = 1e-9;

void CheckInput(const std::vector<std::vector<int>>& levels, const std::vector<int>& counts,
                const estimation::ModelTerms& terms) {
  if (levels.empty() || levels.size() != counts.size()) {
    throw std::invalid_argument("AllocationPower: " + std::to_string(levels.size()) + " cells and " +
                                std::to_string(counts.size()) + " counts; give one count per cell.");
  }
  for (const auto& cell : levels) {
    if (cell.size() != levels.front().size()) throw std::invalid_argument("AllocationPower: the cells have different factor counts.");
    for (int l : cell) {
      if (l != 0 && l != 1) throw std::invalid_argument("AllocationPower: two-level factors only (levels 0 and 1).");
    }
  }
  if (terms.FactorsUsed() > levels.front().size()) {
    throw std::invalid_argument("AllocationPower: a model term names a factor beyond the cells' " +
                                std::to_string(levels.front().size()) + " factors.");
  }
}

// P(F'(df1, df2, λ) > x); the central F at λ = 0 (Boost 1.74's noncentral complement is wrong there).
double NoncentralTail(double x, double df1, double df2, double lambda) {
  if (!(x > 0.0)) return 1.0;
  if (lambda <= 0.0) return boost::math::cdf(boost::math::complement(boost::math::fisher_f_distribution<double>(df1, df2), x));
  return boost::math::cdf(boost::math::complement(boost::math::non_central_f_distribution<double>(df1, df2, lambda), x));
}

}  // namespace

Eigen::MatrixXd CodedCellRows(const std::vector<std::vector<int>>& levels, const estimation::ModelTerms& terms) {
  Eigen::MatrixXd c(static_cast<Eigen::Index>(levels.size()), static_cast<Eigen::Index>(terms.Size() + 1));
  for (std::size_t i = 0; i < levels.size(); ++i) {
    c(static_cast<Eigen::Index>(i), 0) = 1.0;
    for (std::size_t t = 0; t < terms.Size(); ++t) {
      double sign = 1.0;
      for (std::size_t f : terms[t]) sign *= levels[i][f] == 1 ? 1.0 : -1.0;
      c(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(t + 1)) = sign;
    }
  }
  return c;
}

double DoublyNoncentralFUpperTail(double critical, double df1, double df2, double lambda1, double lambda2) {
  if (!(df1 > 0.0) || !(df2 > 0.0) || !std::isfinite(critical) || !std::isfinite(lambda1) || !std::isfinite(lambda2)) {
    return kNaN;
  }
  if (lambda2 <= 0.0) return NoncentralTail(critical, df1, df2, lambda1);
  // The denominator χ'²(df2, λ2) is a Poisson(λ2/2) mixture of central χ²(df2 + 2j); summed over j
  // up to 12 standard deviations past the mean (the weights left are below 1e-30).
  const double mu = 0.5 * lambda2;
  const int last = static_cast<int>(std::ceil(mu + 12.0 * std::sqrt(mu) + 30.0));
  double sum = 0.0, weight_total = 0.0;
  for (int j = 0; j <= last; ++j) {
    const double log_w = -mu + j * std::log(mu) - std::lgamma(j + 1.0);
    const double w = std::exp(log_w);
    if (w < 1e-16) {
      if (j > mu) break;
      continue;
    }
    const double d2 = df2 + 2.0 * j;
    sum += w * NoncentralTail(critical * d2 / df2, df1, d2, lambda1);
    weight_total += w;
  }
  return weight_total > 0.0 ? sum / weight_total : kNaN;
}

bool AllocationEstimable(const std::vector<std::vector<int>>& levels, const std::vector<int>& counts,
                         const estimation::ModelTerms& terms) {
  CheckInput(levels, counts, terms);
  const Eigen::MatrixXd c = CodedCellRows(levels, terms);
  int n = 0, active = 0;
  for (int k : counts) {
    n += std::max(0, k);
    active += k > 0 ? 1 : 0;
  }
  const Eigen::Index p = c.cols();
  if (n - p < 1 || active < p) return false;
  Eigen::MatrixXd weighted(active, p);
  Eigen::Index row = 0;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    if (counts[i] > 0) weighted.row(row++) = std::sqrt(static_cast<double>(counts[i])) * c.row(static_cast<Eigen::Index>(i));
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(weighted);
  qr.setThreshold(kRankTolerance);
  return qr.rank() == p;
}

std::vector<TermPowerApprox> AllocationPower(const AllocationInput& in) {
  CheckInput(in.levels, in.counts, in.terms);
  const std::size_t cells = in.levels.size();
  if (in.means.size() != cells || in.variances.size() != cells || (!in.pilot_counts.empty() && in.pilot_counts.size() != cells)) {
    throw std::invalid_argument("AllocationPower: give one mean, variance (and pilot count) per cell.");
  }
  std::vector<TermPowerApprox> out(in.terms.Size());
  for (TermPowerApprox& t : out) t.power = t.lambda = t.lambda_error = t.effective_error_df = kNaN;
  if (!AllocationEstimable(in.levels, in.counts, in.terms)) {
    for (TermPowerApprox& t : out) t.note = "the model is not estimable on these cells with an error df left";
    return out;
  }
  const Eigen::MatrixXd c = CodedCellRows(in.levels, in.terms);
  const Eigen::Index p = c.cols();
  std::vector<std::size_t> active;
  double runs = 0.0;
  for (std::size_t i = 0; i < cells; ++i) {
    if (in.counts[i] > 0) {
      active.push_back(i);
      runs += in.counts[i];
    }
    if (in.counts[i] > 0 && !(in.variances[i] > 0.0)) {
      throw std::invalid_argument("AllocationPower: cell " + std::to_string(i) + " has no positive variance.");
    }
  }
  Eigen::MatrixXd xtx = Eigen::MatrixXd::Zero(p, p);
  Eigen::VectorXd xty = Eigen::VectorXd::Zero(p);
  for (std::size_t i : active) {
    const auto row = c.row(static_cast<Eigen::Index>(i));
    xtx += in.counts[i] * row.transpose() * row;
    xty += in.counts[i] * in.means[i] * row.transpose();
  }
  const Eigen::MatrixXd g = xtx.ldlt().solve(Eigen::MatrixXd::Identity(p, p));
  const double df_e = runs - static_cast<double>(p);
  const auto var = [&](std::size_t i) { return in.variances[i]; };
  const auto mean_var = [&](std::size_t i) {  // variance of the pilot's cell mean (0: exact)
    return in.pilot_counts.empty() || in.pilot_counts[i] <= 0 ? 0.0 : in.variances[i] / in.pilot_counts[i];
  };

  // Error term: tr(A_EΣ), tr((A_EΣ)²) over cells (A_E = I − H; H_ij = h_{c(i)c(j)}).
  const Eigen::MatrixXd cg = c * g;                  // cells × p
  const Eigen::MatrixXd h = cg * c.transpose();      // cells × cells
  double tr = 0.0, tr2 = 0.0, lack_bias = 0.0;
  for (std::size_t i : active) {
    const double n = in.counts[i], hi = h(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i));
    tr += n * var(i) * (1.0 - hi);
    tr2 += var(i) * var(i) * (n * (1.0 - hi) * (1.0 - hi) + n * (n - 1.0) * hi * hi);
    for (std::size_t j : active) {
      if (j == i) continue;
      const double hij = h(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
      tr2 += n * in.counts[j] * var(i) * var(j) * hij * hij;
    }
    lack_bias += mean_var(i) * n * (1.0 - n * hi);
  }
  const double g2 = tr2 / tr, nu2 = tr * tr / tr2;
  const Eigen::VectorXd b = g * xty;
  double sse = 0.0;
  for (std::size_t i : active) {
    const double r = in.means[i] - c.row(static_cast<Eigen::Index>(i)).dot(b);
    sse += in.counts[i] * r * r;
  }
  const double lambda2 = std::max(0.0, sse - lack_bias) / g2;
  const double critical =
      boost::math::quantile(boost::math::complement(boost::math::fisher_f_distribution<double>(1.0, df_e), in.alpha));

  for (std::size_t t = 0; t < in.terms.Size(); ++t) {
    TermPowerApprox& o = out[t];
    o.error_df = df_e;
    o.effective_error_df = nu2;
    o.lambda_error = lambda2;
    if (in.terms[t].size() == 0) continue;
    const Eigen::Index j = static_cast<Eigen::Index>(t + 1);
    const double gjj = g(j, j);
    double g1 = 0.0, wmu = 0.0, bias = 0.0;
    for (std::size_t i : active) {
      const double a = cg(static_cast<Eigen::Index>(i), j) / std::sqrt(gjj), n = in.counts[i];
      g1 += n * a * a * var(i);
      wmu += n * a * in.means[i];
      bias += mean_var(i) * n * n * a * a;
    }
    o.lambda = std::max(0.0, wmu * wmu - bias) / g1;
    o.power = DoublyNoncentralFUpperTail(critical * tr / (df_e * g1), 1.0, nu2, o.lambda, lambda2);
  }
  return out;
}

}  // namespace vodoe::doe
