#include "estimation/linear_model/censored_regression.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <boost/math/constants/constants.hpp>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/special_functions/erf.hpp>

namespace vodoe::estimation {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// log Φ(u) and the inverse Mills ratio λ(u) = φ(u)/Φ(u). Below u = −30, Φ(u) ≈ 5e-198 is close to
// underflow: the first terms of the asymptotic series Φ(u) ≈ φ(u)/(−u) (1 − 1/u² + 3/u⁴)
// (Abramowitz & Stegun 26.2.12) take over, whose error there is below 1e-8 relative.
struct LogPhi {
  double log_cdf = 0.0, mills = 0.0;
};
LogPhi NormalLogCdf(double u) {
  const double log_pdf = -0.5 * u * u - 0.5 * std::log(2.0 * boost::math::constants::pi<double>());
  if (u > -30.0) {
    const double cdf = 0.5 * boost::math::erfc(-u / boost::math::constants::root_two<double>());
    const double log_cdf = std::log(cdf);
    return {log_cdf, std::exp(log_pdf - log_cdf)};
  }
  const double u2 = u * u, series = 1.0 - 1.0 / u2 + 3.0 / (u2 * u2);
  const double log_cdf = log_pdf - std::log(-u) + std::log(series);
  return {log_cdf, -u / series};
}

struct Evaluation {
  double value = 0.0;
  Eigen::VectorXd gradient;
  Eigen::MatrixXd hessian;
};

// ℓ(δ, θ) (the header's form) with its gradient and Hessian when `derivatives`.
Evaluation Evaluate(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const std::vector<bool>& censored,
                    const Eigen::VectorXd& z, bool derivatives) {
  const Eigen::Index n = x.rows(), p = x.cols();
  const double theta = z[p];
  const Eigen::VectorXd eta = x * z.head(p);
  Evaluation e;
  if (derivatives) {
    e.gradient = Eigen::VectorXd::Zero(p + 1);
    e.hessian = Eigen::MatrixXd::Zero(p + 1, p + 1);
  }
  const double log_root_2pi = 0.5 * std::log(2.0 * boost::math::constants::pi<double>());
  Eigen::VectorXd row(p + 1);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!censored[static_cast<std::size_t>(i)]) {
      const double r = theta * y[i] - eta[i];
      e.value += std::log(theta) - 0.5 * r * r - log_root_2pi;
      if (!derivatives) continue;
      row.head(p) = x.row(i).transpose();
      row[p] = -y[i];
      e.gradient.head(p) += r * x.row(i).transpose();
      e.gradient[p] += 1.0 / theta - r * y[i];
      e.hessian.selfadjointView<Eigen::Lower>().rankUpdate(row, -1.0);
      e.hessian(p, p) -= 1.0 / (theta * theta);
    } else {
      const double u = theta * y[i] - eta[i];
      const LogPhi lp = NormalLogCdf(u);
      e.value += lp.log_cdf;
      if (!derivatives) continue;
      const double h = -lp.mills * (u + lp.mills);
      row.head(p) = x.row(i).transpose();
      row[p] = -y[i];
      e.gradient.head(p) -= lp.mills * x.row(i).transpose();
      e.gradient[p] += lp.mills * y[i];
      e.hessian.selfadjointView<Eigen::Lower>().rankUpdate(row, h);
    }
  }
  if (derivatives) e.hessian = e.hessian.selfadjointView<Eigen::Lower>();
  return e;
}

}  // namespace

CensoredFit FitLeftCensored(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const Eigen::VectorXd& limits,
                            const CensoredFitOptions& options) {
  const Eigen::Index n = x.rows(), p = x.cols();
  if (y.size() != n || limits.size() != n) {
    throw std::invalid_argument("The censored regression was given " + std::to_string(y.size()) + " values and " +
                                std::to_string(limits.size()) + " limits for " + std::to_string(n) + " rows of X.");
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!std::isfinite(y[i]) || !std::isfinite(limits[i])) {
      throw std::invalid_argument("The censored regression needs finite values and limits; row " + std::to_string(i + 1) +
                                  " has value " + std::to_string(y[i]) + " and limit " + std::to_string(limits[i]) + ".");
    }
  }
  CensoredFit fit;
  fit.beta = Eigen::VectorXd::Constant(p, kNaN);
  fit.sigma = fit.log_likelihood = kNaN;
  std::vector<bool> censored(static_cast<std::size_t>(n));
  Eigen::VectorXd v = y;  // censored values taken at their limit
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (Eigen::Index i = 0; i < n; ++i) {
    censored[static_cast<std::size_t>(i)] = y[i] <= limits[i];
    if (censored[static_cast<std::size_t>(i)]) {
      v[i] = limits[i];
      ++fit.censored;
    } else {
      lo = std::min(lo, y[i]);
      hi = std::max(hi, y[i]);
    }
  }
  if (n - fit.censored <= p) {
    fit.error = std::to_string(n - fit.censored) + " of the " + std::to_string(n) + " runs are above their bound, not more than the " +
                std::to_string(p) + " coefficients: the likelihood grows without bound as σ → 0";
    return fit;
  }
  // Standardise: Newton runs on v / s with s the values' spread, then β, σ and ℓ are mapped back
  // (β = s β̃, σ = s σ̃, ℓ = ℓ̃ − n_uncensored log s: each uncensored density carries 1/σ). Without
  // it a response of scale 1e-4 (a fitted N) puts θ = 1/σ near 1e4 beside δ = β/σ near 1, and the
  // Hessian's θ row is ~1e-8 of the others: Newton stalled in step halving and did not converge
  // in 200 iterations on 300 thesis values of N_y that it fits in a few at scale 1.
  const double extent = v.cwiseAbs().maxCoeff();
  const double s = hi > lo ? hi - lo : (extent > 0.0 ? extent : 1.0);
  v /= s;  // the censored entries are their limits, so these are scaled too
  // Start: least squares on every run with the censored ones at their limit.
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(x);
  const Eigen::VectorXd beta0 = qr.solve(v);
  const double rss = (v - x * beta0).squaredNorm();
  const double sigma0 = std::sqrt(std::max(rss / static_cast<double>(n - p), 1e-300));
  Eigen::VectorXd z(p + 1);
  z.head(p) = beta0 / sigma0;
  z[p] = 1.0 / sigma0;
  const double spread = 1.0;  // of the uncensored v / s (or their largest magnitude when they are one value)
  Evaluation e = Evaluate(x, v, censored, z, true);
  for (fit.iterations = 0; fit.iterations < options.max_iterations; ++fit.iterations) {
    // Newton: −H is positive definite (Olsen).
    const Eigen::MatrixXd neg = -e.hessian;
    Eigen::LDLT<Eigen::MatrixXd> ldlt(neg);
    Eigen::VectorXd step = ldlt.solve(e.gradient);
    if (ldlt.info() != Eigen::Success || !step.allFinite()) {
      fit.error = "the Newton step could not be solved (a singular Hessian: the columns of X are not independent)";
      return fit;
    }
    // The Newton decrement g'(−H)⁻¹g / 2 is the quadratic model's gain in ℓ: scale-free, unlike |g|.
    if (0.5 * e.gradient.dot(step) <= options.decrement_tolerance) {
      fit.converged = true;
      break;
    }
    double scale = 1.0;
    Evaluation next;
    bool improved = false;
    for (int halving = 0; halving < 60; ++halving, scale *= 0.5) {
      const Eigen::VectorXd trial = z + scale * step;
      if (!(trial[p] > 0.0)) continue;
      next = Evaluate(x, v, censored, trial, false);
      if (std::isfinite(next.value) && next.value >= e.value) {
        z = trial;
        improved = true;
        break;
      }
    }
    if (!improved) {
      // No ascent along the Newton direction within round-off: at the maximum.
      fit.converged = true;
      break;
    }
    e = Evaluate(x, v, censored, z, true);
    if (1.0 / z[p] < options.min_scale_ratio * spread) {
      fit.error = "σ collapses towards 0 (the uncensored runs are fitted exactly while the censored ones are "
                  "pushed below their bound): the likelihood has no maximum";
      return fit;
    }
  }
  if (!fit.converged) {
    fit.error = "Newton's method did not converge in " + std::to_string(options.max_iterations) + " iterations";
    return fit;
  }
  fit.sigma = s / z[p];
  fit.beta = z.head(p) * fit.sigma;  // β = s δ / θ
  fit.log_likelihood = e.value - static_cast<double>(n - fit.censored) * std::log(s);
  return fit;
}

CensoredAnova CensoredTypeIII(const AnovaModel& model, const Eigen::VectorXd& y, const Eigen::VectorXd& limits,
                              const CensoredFitOptions& options) {
  const DesignMatrix& dm = model.Design();
  const Eigen::Index n = dm.matrix.rows(), p = dm.matrix.cols();
  const std::size_t terms = dm.term_start.size();
  CensoredAnova out;
  out.lr.assign(terms, kNaN);
  out.f.assign(terms, kNaN);
  out.p.assign(terms, kNaN);
  out.df_error = model.ErrorDf();
  out.full = FitLeftCensored(dm.matrix, y, limits, options);
  if (!out.full.converged) {
    out.error = "the censored (Tobit) model cannot be fitted: " + out.full.error;
    return out;
  }
  for (std::size_t t = 0; t < terms; ++t) {
    const Eigen::Index start = dm.term_start[t], df = dm.term_columns[t];
    Eigen::MatrixXd reduced(n, p - df);
    reduced.leftCols(start) = dm.matrix.leftCols(start);
    reduced.rightCols(p - start - df) = dm.matrix.rightCols(p - start - df);
    const CensoredFit r = FitLeftCensored(reduced, y, limits, options);
    if (!r.converged) {
      out.error = "the censored (Tobit) model without " + model.TermNames()[t] + " cannot be fitted: " + r.error;
      return out;
    }
    // ℓ_full ≥ ℓ_reduced up to the tolerance of the two maximisations.
    const double lr = std::max(0.0, 2.0 * (out.full.log_likelihood - r.log_likelihood));
    out.lr[t] = lr;
    out.f[t] = std::expm1(lr / static_cast<double>(n)) * out.df_error / static_cast<double>(df);
    out.p[t] = FUpperTail(out.f[t], static_cast<double>(df), out.df_error);
  }
  out.ok = true;
  return out;
}

}  // namespace vodoe::estimation
