#include "estimation/linear_model/heteroscedastic_censored_regression.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <boost/math/constants/constants.hpp>

#include "estimation/linear_model/normal_log_cdf.h"

namespace vodoe::estimation {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// log σ_i beyond this many units of log from the values' spread is a scale running off (a stratum
// whose σ the runs above the bound do not bound): e^±40 ≈ 1e±17.
constexpr double kLogScaleRunOff = 40.0;
}  // namespace

HeteroscedasticCensoredEvaluation EvaluateHeteroscedasticCensored(const Eigen::MatrixXd& x, const Eigen::MatrixXd& z,
                                                                  const Eigen::VectorXd& y,
                                                                  const Eigen::VectorXd& limits,
                                                                  const Eigen::VectorXd& beta,
                                                                  const Eigen::VectorXd& gamma, bool derivatives) {
  const Eigen::Index n = x.rows(), p = x.cols(), q = z.cols();
  HeteroscedasticCensoredEvaluation e;
  if (derivatives) {
    e.gradient = Eigen::VectorXd::Zero(p + q);
    e.hessian = Eigen::MatrixXd::Zero(p + q, p + q);
  }
  const double log_root_2pi = 0.5 * std::log(2.0 * boost::math::constants::pi<double>());
  const Eigen::VectorXd eta = x * beta, log_sigma = z * gamma;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double sigma = std::exp(log_sigma[i]);
    const bool censored = y[i] <= limits[i];
    // The scalar factors of (2) and (3): g_β x, g_γ z, h_bb x x', h_bg x z', h_gg z z'.
    double g_beta = 0.0, g_gamma = 0.0, h_bb = 0.0, h_bg = 0.0, h_gg = 0.0;
    if (!censored) {
      const double r = (y[i] - eta[i]) / sigma;
      e.value += -log_sigma[i] - 0.5 * r * r - log_root_2pi;
      g_beta = r / sigma;
      g_gamma = r * r - 1.0;
      h_bb = -1.0 / (sigma * sigma);
      h_bg = -2.0 * r / sigma;
      h_gg = -2.0 * r * r;
    } else {
      const double u = (limits[i] - eta[i]) / sigma;
      const NormalLogCdfMills lp = NormalLogCdf(u);
      e.value += lp.log_cdf;
      const double h = -lp.mills * (u + lp.mills);
      g_beta = -lp.mills / sigma;
      g_gamma = -lp.mills * u;
      h_bb = h / (sigma * sigma);
      h_bg = (h * u + lp.mills) / sigma;
      h_gg = h * u * u + lp.mills * u;
    }
    if (!derivatives) continue;
    const auto xi = x.row(i).transpose();
    const auto zi = z.row(i).transpose();
    e.gradient.head(p) += g_beta * xi;
    e.gradient.tail(q) += g_gamma * zi;
    e.hessian.topLeftCorner(p, p) += h_bb * xi * xi.transpose();
    e.hessian.topRightCorner(p, q) += h_bg * xi * zi.transpose();
    e.hessian.bottomRightCorner(q, q) += h_gg * zi * zi.transpose();
  }
  if (derivatives) e.hessian.bottomLeftCorner(q, p) = e.hessian.topRightCorner(p, q).transpose();
  return e;
}

HeteroscedasticCensoredFit FitLeftCensoredHeteroscedastic(const Eigen::MatrixXd& x, const Eigen::MatrixXd& z,
                                                          const Eigen::VectorXd& y, const Eigen::VectorXd& limits,
                                                          const CensoredFitOptions& options) {
  const Eigen::Index n = x.rows(), p = x.cols(), q = z.cols();
  if (z.rows() != n || q < 1) {
    throw std::invalid_argument("The heteroscedastic censored regression was given a scale design of " +
                                std::to_string(z.rows()) + " × " + std::to_string(q) + " for " + std::to_string(n) +
                                " rows of X; it needs one row per run and at least the intercept column.");
  }
  if (!z.allFinite()) throw std::invalid_argument("The scale design of the censored regression has a non-finite entry.");
  // Z must span the constant: the standardisation's scale shift log s is then the change of γ
  // that solves Z Δγ = log s · 1.
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> zqr(z);
  const Eigen::VectorXd constant_in_z = zqr.solve(Eigen::VectorXd::Ones(n));
  if ((z * constant_in_z - Eigen::VectorXd::Ones(n)).cwiseAbs().maxCoeff() > 1e-9) {
    throw std::invalid_argument("The scale design of the censored regression must contain the intercept (its columns "
                                "must span the constant): log σ_i = z_i'γ would otherwise not be scale-equivariant.");
  }
  HeteroscedasticCensoredFit fit;
  fit.beta = Eigen::VectorXd::Constant(p, kNaN);
  fit.gamma = Eigen::VectorXd::Constant(q, kNaN);
  fit.sigma_i = Eigen::VectorXd::Constant(n, kNaN);
  fit.log_likelihood = kNaN;
  // The common-σ fit: the answer when Z is the constant alone, and the start otherwise. It checks
  // sizes and finiteness and reports a non-existent common-σ MLE (n − censored ≤ p, σ → 0).
  const CensoredFit common = FitLeftCensored(x, y, limits, options);
  fit.censored = common.censored;
  if (!common.converged) {
    fit.error = common.error;
    return fit;
  }
  if (zqr.rank() == 1) {
    fit.converged = true;
    fit.beta = common.beta;
    fit.gamma = constant_in_z * std::log(common.sigma);
    fit.sigma_i = Eigen::VectorXd::Constant(n, common.sigma);
    fit.log_likelihood = common.log_likelihood;
    fit.iterations = common.iterations;
    return fit;
  }
  const Eigen::Index uncensored = n - common.censored;
  if (uncensored <= p + q - 1) {
    fit.error = std::to_string(uncensored) + " of the " + std::to_string(n) + " runs are above their bound, fewer than the " +
                std::to_string(p + q) + " coefficients of the mean (" + std::to_string(p) + ") and the scale (" +
                std::to_string(q) + ") models: the likelihood grows without bound as a σ → 0";
    return fit;
  }
  // The scale model must be determined by the runs above the bound: a stratum with none of them
  // has a σ that only censored runs see, and ℓ rises as it runs off.
  Eigen::MatrixXd z_above(uncensored, q);
  for (Eigen::Index i = 0, k = 0; i < n; ++i) {
    if (y[i] > limits[i]) z_above.row(k++) = z.row(i);
  }
  const Eigen::Index rank_above = Eigen::ColPivHouseholderQR<Eigen::MatrixXd>(z_above).rank();
  if (rank_above < zqr.rank()) {
    fit.error = "the runs above their bound do not determine the scale model (rank " + std::to_string(rank_above) +
                " of " + std::to_string(zqr.rank()) + "): a stratum of the scale has no run above the bound";
    return fit;
  }
  if (zqr.rank() < q) {
    throw std::invalid_argument("The scale design of the censored regression has dependent columns (rank " +
                                std::to_string(zqr.rank()) + " of " + std::to_string(q) + ").");
  }
  // Standardise as FitLeftCensored does: v = y / s, c = limits / s with s the uncensored spread;
  // β̃ = β/s, σ̃_i = σ_i/s, γ̃ = γ − log s · constant_in_z, ℓ = ℓ̃ − n_uncensored log s.
  Eigen::VectorXd v = y, c = limits;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (y[i] <= limits[i]) v[i] = limits[i];
  }
  const double s = CensoredStandardisingScale(y, limits);
  v /= s;
  c /= s;
  Eigen::VectorXd theta(p + q);
  theta.head(p) = common.beta / s;
  theta.tail(q) = constant_in_z * std::log(common.sigma / s);
  auto evaluate = [&](const Eigen::VectorXd& t, bool derivatives) {
    return EvaluateHeteroscedasticCensored(x, z, v, c, t.head(p), t.tail(q), derivatives);
  };
  HeteroscedasticCensoredEvaluation e = evaluate(theta, true);
  double mu = 0.0;  // Levenberg–Marquardt damping, relative to diag(−H)
  for (fit.iterations = 0; fit.iterations < options.max_iterations; ++fit.iterations) {
    const Eigen::MatrixXd neg = -e.hessian;
    const Eigen::VectorXd diag = neg.diagonal().cwiseAbs().cwiseMax(1e-12 * neg.diagonal().cwiseAbs().maxCoeff());
    // The undamped Newton step when −H is positive definite: its decrement decides convergence.
    const Eigen::LLT<Eigen::MatrixXd> newton(neg);
    if (newton.info() == Eigen::Success) {
      const Eigen::VectorXd step = newton.solve(e.gradient);
      if (step.allFinite() && 0.5 * e.gradient.dot(step) <= options.decrement_tolerance) {
        fit.converged = true;
        break;
      }
    }
    bool improved = false;
    for (int attempt = 0; attempt < 40 && !improved; ++attempt) {
      Eigen::MatrixXd damped = neg;
      damped.diagonal() += mu * diag;
      const Eigen::LLT<Eigen::MatrixXd> llt(damped);
      if (llt.info() != Eigen::Success) {
        mu = std::max(1e-8, 10.0 * mu);
        continue;
      }
      const Eigen::VectorXd step = llt.solve(e.gradient);
      double scale = 1.0;
      for (int halving = 0; halving < 30; ++halving, scale *= 0.5) {
        const Eigen::VectorXd trial = theta + scale * step;
        const HeteroscedasticCensoredEvaluation next = evaluate(trial, false);
        if (std::isfinite(next.value) && next.value > e.value) {
          theta = trial;
          improved = true;
          break;
        }
      }
      if (!improved) mu = std::max(1e-8, 10.0 * mu);
    }
    if (!improved) {
      // No ascent in any damped direction: at the maximum within round-off when −H is positive
      // definite there, else stuck on a saddle or a ridge.
      if (newton.info() == Eigen::Success) {
        fit.converged = true;
        break;
      }
      fit.error = "the likelihood has no ascent direction at a point where it is not concave (a saddle or a ridge)";
      return fit;
    }
    mu *= 0.1;
    if (mu < 1e-10) mu = 0.0;
    e = evaluate(theta, true);
    const Eigen::VectorXd log_sigma = z * theta.tail(q);
    if (log_sigma.minCoeff() < std::log(options.min_scale_ratio)) {
      fit.error = "a σ_i collapses towards 0 (the uncensored runs of its stratum are fitted exactly while the censored "
                  "ones are pushed below their bound): the likelihood has no maximum";
      return fit;
    }
    if (log_sigma.maxCoeff() > kLogScaleRunOff) {
      fit.error = "a σ_i runs off to infinity (a stratum of the scale that the runs above the bound do not bound): the "
                  "likelihood has no maximum";
      return fit;
    }
  }
  if (!fit.converged) {
    fit.error = "Newton's method did not converge in " + std::to_string(options.max_iterations) + " iterations";
    return fit;
  }
  fit.beta = theta.head(p) * s;
  fit.gamma = theta.tail(q) + constant_in_z * std::log(s);
  fit.sigma_i = (z * fit.gamma).array().exp();
  fit.log_likelihood = e.value - static_cast<double>(uncensored) * std::log(s);
  return fit;
}

}  // namespace vodoe::estimation
