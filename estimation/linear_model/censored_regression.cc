#include "estimation/linear_model/censored_regression.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <boost/math/constants/constants.hpp>
#include <boost/math/distributions/fisher_f.hpp>

#include "estimation/linear_model/heteroscedastic_censored_regression.h"
#include "estimation/linear_model/normal_log_cdf.h"

namespace vodoe::estimation {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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
      const NormalLogCdfMills lp = NormalLogCdf(u);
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

double CensoredStandardisingScale(const Eigen::VectorXd& y, const Eigen::VectorXd& limits) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, extent = 0.0;
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    const bool censored = y[i] <= limits[i];
    if (!censored) {
      lo = std::min(lo, y[i]);
      hi = std::max(hi, y[i]);
    }
    extent = std::max(extent, std::abs(censored ? limits[i] : y[i]));
  }
  return hi > lo ? hi - lo : (extent > 0.0 ? extent : 1.0);
}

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
  for (Eigen::Index i = 0; i < n; ++i) {
    censored[static_cast<std::size_t>(i)] = y[i] <= limits[i];
    if (censored[static_cast<std::size_t>(i)]) {
      v[i] = limits[i];
      ++fit.censored;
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
  const double s = CensoredStandardisingScale(y, limits);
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

namespace {

// The columns of `x` without those of one term.
Eigen::MatrixXd WithoutColumns(const Eigen::MatrixXd& x, Eigen::Index start, Eigen::Index count) {
  Eigen::MatrixXd reduced(x.rows(), x.cols() - count);
  reduced.leftCols(start) = x.leftCols(start);
  reduced.rightCols(x.cols() - start - count) = x.rightCols(x.cols() - start - count);
  return reduced;
}

// The LR on the F scale of the header: exactly the ANOVA F when nothing is censored.
double FScale(double lr, Eigen::Index n, double df_error, Eigen::Index df) {
  return std::expm1(lr / static_cast<double>(n)) * df_error / static_cast<double>(df);
}

}  // namespace

CensoredAnova CensoredTypeIII(const AnovaModel& model, const Eigen::VectorXd& y, const Eigen::VectorXd& limits,
                              const CensoredFitOptions& options, const CensoredTestOptions& test) {
  const DesignMatrix& dm = model.Design();
  const Eigen::Index n = dm.matrix.rows();
  const std::size_t terms = dm.term_start.size();
  CensoredAnova out;
  out.lr.assign(terms, kNaN);
  out.f.assign(terms, kNaN);
  out.p.assign(terms, kNaN);
  out.failed_draws.assign(terms, 0);
  out.df_error = model.ErrorDf();
  if (test.bootstrap < 0) throw std::invalid_argument("The censored test was asked for a negative number of bootstrap draws.");
  if (test.bootstrap > 0 && !test.normals) {
    throw std::invalid_argument("The censored test's bootstrap needs its standard normals (CensoredTestOptions::normals).");
  }
  if (test.scale_design.size() == 0 && test.bootstrap == 0) {
    // One σ and the F-scale reference: the common-σ fits of FitLeftCensored.
    out.full = FitLeftCensored(dm.matrix, y, limits, options);
    if (!out.full.converged) {
      out.error = "the censored (Tobit) model cannot be fitted: " + out.full.error;
      return out;
    }
    out.full_sigma_i = Eigen::VectorXd::Constant(n, out.full.sigma);
    for (std::size_t t = 0; t < terms; ++t) {
      const Eigen::Index df = dm.term_columns[t];
      const CensoredFit r = FitLeftCensored(WithoutColumns(dm.matrix, dm.term_start[t], df), y, limits, options);
      if (!r.converged) {
        out.error = "the censored (Tobit) model without " + model.TermNames()[t] + " cannot be fitted: " + r.error;
        return out;
      }
      // ℓ_full ≥ ℓ_reduced up to the tolerance of the two maximisations.
      out.lr[t] = std::max(0.0, 2.0 * (out.full.log_likelihood - r.log_likelihood));
      out.f[t] = FScale(out.lr[t], n, out.df_error, df);
      out.p[t] = FUpperTail(out.f[t], static_cast<double>(df), out.df_error);
    }
    out.ok = true;
    return out;
  }
  const Eigen::MatrixXd z = test.scale_design.size() == 0 ? Eigen::MatrixXd::Ones(n, 1) : test.scale_design;
  auto fit = [&](const Eigen::MatrixXd& x, const Eigen::VectorXd& values) {
    return FitLeftCensoredHeteroscedastic(x, z, values, limits, options);
  };
  const HeteroscedasticCensoredFit full = fit(dm.matrix, y);
  if (!full.converged) {
    out.error = "the censored (Tobit) model with its scale model cannot be fitted: " + full.error;
    return out;
  }
  out.full.converged = true;
  out.full.beta = full.beta;
  out.full.sigma = std::exp(full.sigma_i.array().log().mean());
  out.full.log_likelihood = full.log_likelihood;
  out.full.iterations = full.iterations;
  out.full.censored = full.censored;
  out.full_sigma_i = full.sigma_i;
  for (std::size_t t = 0; t < terms; ++t) {
    const Eigen::Index df = dm.term_columns[t];
    const Eigen::MatrixXd reduced = WithoutColumns(dm.matrix, dm.term_start[t], df);
    const HeteroscedasticCensoredFit r = fit(reduced, y);
    if (!r.converged) {
      out.error = "the censored (Tobit) model with its scale model, without " + model.TermNames()[t] +
                  ", cannot be fitted: " + r.error;
      return out;
    }
    out.lr[t] = std::max(0.0, 2.0 * (full.log_likelihood - r.log_likelihood));
    out.f[t] = FScale(out.lr[t], n, out.df_error, df);
    if (test.bootstrap == 0) {
      out.p[t] = FUpperTail(out.f[t], static_cast<double>(df), out.df_error);
      continue;
    }
    // The parametric bootstrap under the reduced fit (the header's recipe).
    const Eigen::MatrixXd eps = test.normals(t);
    if (eps.rows() != n || eps.cols() != test.bootstrap) {
      throw std::invalid_argument("The censored test's bootstrap normals for term " + model.TermNames()[t] + " are " +
                                  std::to_string(eps.rows()) + " × " + std::to_string(eps.cols()) + "; expected " +
                                  std::to_string(n) + " × " + std::to_string(test.bootstrap) + ".");
    }
    const Eigen::VectorXd mean = reduced * r.beta;
    int exceeding = 0;
    for (int b = 0; b < test.bootstrap; ++b) {
      Eigen::VectorXd draw = mean + r.sigma_i.cwiseProduct(eps.col(b));
      draw = draw.cwiseMax(limits);  // censored at the limit: y = c where y* ≤ c
      const HeteroscedasticCensoredFit f1 = fit(dm.matrix, draw);
      const HeteroscedasticCensoredFit f0 = f1.converged ? fit(reduced, draw) : f1;
      if (!f1.converged || !f0.converged) {
        ++out.failed_draws[t];
        continue;
      }
      if (2.0 * (f1.log_likelihood - f0.log_likelihood) >= out.lr[t]) ++exceeding;
    }
    out.p[t] = static_cast<double>(1 + exceeding + out.failed_draws[t]) / static_cast<double>(1 + test.bootstrap);
  }
  out.ok = true;
  return out;
}

}  // namespace vodoe::estimation
