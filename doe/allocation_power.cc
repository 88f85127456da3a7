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
      if (l < 0) throw std::invalid_argument("AllocationPower: a cell has a negative level index; levels are 0, 1, ….");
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

std::vector<int> FactorLevelCounts(const std::vector<std::vector<int>>& levels) {
  // At least two: a factor seen at one level keeps a column (collinear with the intercept), so the
  // model is reported inestimable instead of silently losing the term.
  std::vector<int> count(levels.empty() ? 0 : levels.front().size(), 2);
  for (const auto& cell : levels) {
    for (std::size_t f = 0; f < cell.size() && f < count.size(); ++f) count[f] = std::max(count[f], cell[f] + 1);
  }
  return count;
}

std::vector<TermColumns> CodedTermColumns(const std::vector<std::vector<int>>& levels, const estimation::ModelTerms& terms) {
  const std::vector<int> count = FactorLevelCounts(levels);
  std::vector<TermColumns> out(terms.Size());
  Eigen::Index next = 1;  // column 0 is the intercept
  for (std::size_t t = 0; t < terms.Size(); ++t) {
    Eigen::Index df = 1;
    for (std::size_t f : terms[t]) df *= count[f] - 1;
    out[t] = {next, df};
    next += df;
  }
  return out;
}

Eigen::MatrixXd CodedCellRows(const std::vector<std::vector<int>>& levels, const estimation::ModelTerms& terms) {
  const std::vector<int> count = FactorLevelCounts(levels);
  const std::vector<TermColumns> columns = CodedTermColumns(levels, terms);
  const Eigen::Index p = columns.empty() ? 1 : columns.back().first + columns.back().df;
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(levels.size()), p);
  for (std::size_t i = 0; i < levels.size(); ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    c(row, 0) = 1.0;
    for (std::size_t t = 0; t < terms.Size(); ++t) {
      // The term's columns are the Kronecker product of its factors' contr.sum columns, the first
      // factor varying slowest; factor column j (1 … L−1) is +1 at level j, −1 at level 0, 0 else
      // (two levels: the ±1 sign, level 0 → −1).
      Eigen::VectorXd product = Eigen::VectorXd::Ones(1);
      for (std::size_t f : terms[t]) {
        Eigen::VectorXd factor = Eigen::VectorXd::Zero(count[f] - 1);
        const int l = levels[i][f];
        if (l == 0) {
          factor.setConstant(-1.0);
        } else {
          factor(l - 1) = 1.0;
        }
        Eigen::VectorXd next(product.size() * factor.size());
        for (Eigen::Index a = 0; a < product.size(); ++a) next.segment(a * factor.size(), factor.size()) = product(a) * factor;
        product = next;
      }
      c.block(row, columns[t].first, 1, columns[t].df) = product.transpose();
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
  const std::vector<TermColumns> columns = CodedTermColumns(in.levels, in.terms);
  std::vector<double> critical_of_df;  // F_{1−α}(df_t, df_E), by df_t
  const auto critical = [&](Eigen::Index df) {
    if (critical_of_df.size() <= static_cast<std::size_t>(df)) critical_of_df.resize(static_cast<std::size_t>(df) + 1, kNaN);
    double& q = critical_of_df[static_cast<std::size_t>(df)];
    if (std::isnan(q)) {
      q = boost::math::quantile(
          boost::math::complement(boost::math::fisher_f_distribution<double>(static_cast<double>(df), df_e), in.alpha));
    }
    return q;
  };

  for (std::size_t t = 0; t < in.terms.Size(); ++t) {
    TermPowerApprox& o = out[t];
    o.error_df = df_e;
    o.effective_error_df = nu2;
    o.lambda_error = lambda2;
    if (in.terms[t].size() == 0) continue;
    const Eigen::Index j = columns[t].first, d = columns[t].df;
    o.df = static_cast<double>(d);
    if (d == 1) {
      // Exact: Q_t = g₁ χ'²(1, λ₁), w_i = a_c(i) = (CG)_{c,t}/√G_tt.
      const double gjj = g(j, j);
      double g1 = 0.0, wmu = 0.0, bias = 0.0;
      for (std::size_t i : active) {
        const double a = cg(static_cast<Eigen::Index>(i), j) / std::sqrt(gjj), n = in.counts[i];
        g1 += n * a * a * var(i);
        wmu += n * a * in.means[i];
        bias += mean_var(i) * n * n * a * a;
      }
      o.lambda = std::max(0.0, wmu * wmu - bias) / g1;
      o.effective_df = 1.0;
      o.power = DoublyNoncentralFUpperTail(critical(1) * tr / (df_e * g1), 1.0, nu2, o.lambda, lambda2);
      continue;
    }
    // W's rows for cell c: w_c = L⁻¹ (C G)_{c,t}', G_tt = L L' (so W'W = I and Q_t = ||W'y||²).
    const Eigen::LLT<Eigen::MatrixXd> chol(g.block(j, j, d, d));
    const Eigen::MatrixXd w = chol.matrixL().solve(cg.block(0, j, static_cast<Eigen::Index>(cells), d).transpose());  // d × cells
    Eigen::MatrixXd m_cov = Eigen::MatrixXd::Zero(d, d), bias = Eigen::MatrixXd::Zero(d, d);  // M = W'ΣW, Cov(m̂)
    Eigen::VectorXd m = Eigen::VectorXd::Zero(d);                                            // m = W'μ
    for (std::size_t i : active) {
      const auto col = w.col(static_cast<Eigen::Index>(i));
      const double n = in.counts[i];
      m_cov += (n * var(i)) * col * col.transpose();
      m += (n * in.means[i]) * col;
      bias += (mean_var(i) * n * n) * col * col.transpose();
    }
    const double mm = std::max(0.0, m.squaredNorm() - bias.trace());  // debiased μ'A_tμ
    // Two-moment match of Q_t = ||z||², z ~ N(m, M), to g₁ χ'²(ν₁, λ₁) (Patnaik 1949), the mean split
    // as g₁ν₁ = tr M, g₁λ₁ = m'm, and g₁ fixed by Var Q = 2 tr(M²) + 4 m'Mm:
    //   g₁ = (tr M² + 2 m'Mm) / (tr M + 2 m'm).
    // Equal variances: M = σ²I, so g₁ = σ², ν₁ = df_t, λ₁ = m'm/σ² (the noncentral F exactly).
    const double tr_m = m_cov.trace(), tr_m2 = (m_cov * m_cov).trace();
    const double mmm = std::max(0.0, m.dot(m_cov * m) - (m_cov * bias).trace());  // debiased m'Mm
    const double g1 = (tr_m2 + 2.0 * mmm) / (tr_m + 2.0 * mm);
    o.effective_df = tr_m / g1;
    o.lambda = mm / g1;
    // Reject when (Q_t/df_t)/(SS_E/df_E) > F_{1−α}(df_t, df_E): with g₁ν₁ = tr M and g₂ν₂ = tr(A_EΣ),
    // P(F''(ν₁, ν₂, λ₁, λ₂) > F_{1−α} df_t tr(A_EΣ) / (df_E tr M)).
    o.power = DoublyNoncentralFUpperTail(critical(d) * static_cast<double>(d) * tr / (df_e * tr_m), o.effective_df, nu2, o.lambda,
                                         lambda2);
  }
  return out;
}

}  // namespace vodoe::doe
