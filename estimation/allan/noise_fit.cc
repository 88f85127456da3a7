#include "estimation/allan/noise_fit.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/tools/minima.hpp>

#include "estimation/allan/allan_covariance.h"

namespace vodoe::estimation {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Brent refinement of log T_B: bits of precision asked of boost::math::tools::brent_find_minima.
constexpr int kBrentBits = 40;
// T_B within this relative distance of τ_min or τ_max counts as "at the edge of the τ range".
constexpr double kEdgeRelative = 1e-3;
// Smallest Cholesky pivot L_jj² of a subset's unit-diagonal normal matrix solved that way
// (SolveNonNegative); below it the pivoted QR is used.
constexpr double kCholeskyPivot = 1e-8;
// Relative step of the central difference ∂σ²/∂T_B (the closed form is smooth; error ~ step²).
constexpr double kTbStep = 1e-4;

// The linear terms, in column order N², K², Q_B, R².
enum Column { kColN = 0, kColK = 1, kColQ = 2, kColR = 3, kColumns = 4 };

struct Problem {
  Eigen::VectorXd tau, avar, edf;
  bool use[kColumns] = {true, true, false, false};
};

Eigen::MatrixXd Basis(const Problem& p, double t_b) {
  const Eigen::Index n = p.tau.size();
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(n, kColumns);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double tau = p.tau[i];
    g(i, kColN) = WhiteNoiseAvar(1.0, tau);                                 // eq. 2.7
    g(i, kColK) = RandomWalkAvar(1.0, tau);                                 // eq. 2.10
    g(i, kColQ) = p.use[kColQ] ? GaussMarkovAvar(t_b, 1.0, tau) : 0.0;      // eq. 2.17
    g(i, kColR) = RateRampAvar(1.0, tau);
  }
  return g;
}

struct LinearSolution {
  Eigen::Vector4d theta = Eigen::Vector4d::Zero();
  double cost = std::numeric_limits<double>::infinity();
};

// Non-negative weighted LS over the used columns by enumerating active sets (≤ 15 of ≤ 4 columns).
// One Householder QR of the whitened, column-scaled n × m basis, A = Q R, turns every subset S into
// a problem of m rows: ‖A_S x − b‖² = ‖R_S x − (Qᵀb)₁‖² + ‖(Qᵀb)₂‖², with R_S the columns S of R
// (same singular values as A_S, so the same rank decisions). The profile over T_B calls this
// ~100 times per reweighting pass, so each subset is a fixed-size ≤ 4 × 4 problem on the stack.
LinearSolution SolveNonNegative(const Problem& p, const Eigen::MatrixXd& g, const Eigen::VectorXd& sqrt_w) {
  using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kColumns, kColumns>;
  using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kColumns, 1>;
  const Eigen::VectorXd b = sqrt_w.cwiseProduct(p.avar);
  int used[kColumns];
  int m = 0;
  for (int j = 0; j < kColumns; ++j) {
    if (p.use[j]) used[m++] = j;
  }
  const Eigen::Index n = g.rows();
  Eigen::MatrixXd a(n, m);
  double scale[kColumns];
  for (int c = 0; c < m; ++c) {
    a.col(c) = sqrt_w.cwiseProduct(g.col(used[c]));
    const double norm = a.col(c).norm();
    scale[c] = norm > 0.0 ? norm : 1.0;
    a.col(c) /= scale[c];
  }
  const Eigen::HouseholderQR<Eigen::MatrixXd> full(a);
  const Eigen::VectorXd qtb = full.householderQ().transpose() * b;
  const Eigen::Index r_rows = std::min<Eigen::Index>(n, m);
  const Small r = full.matrixQR().topRows(r_rows).triangularView<Eigen::Upper>();
  const SmallVector c_head = qtb.head(r_rows);
  const double floor_cost = qtb.tail(n - r_rows).squaredNorm();
  const Small r_t_r = r.transpose() * r;
  const SmallVector r_t_c = r.transpose() * c_head;

  LinearSolution best;
  best.cost = b.squaredNorm();  // the empty set
  for (int mask = 1; mask < (1 << m); ++mask) {
    int cols[kColumns];
    int k = 0;
    for (int c = 0; c < m; ++c) {
      if (mask & (1 << c)) cols[k++] = c;
    }
    Small sub(r_rows, k);
    Small gram(k, k);
    SmallVector rhs(k);
    for (int c = 0; c < k; ++c) {
      sub.col(c) = r.col(cols[c]);
      rhs[c] = r_t_c[cols[c]];
      for (int e = 0; e < k; ++e) gram(c, e) = r_t_r(cols[c], cols[e]);
    }
    // The subset's normal equations R_Sᵀ R_S x = R_Sᵀ c by Cholesky (the columns have unit norm,
    // so the pivots L_jj² lie in (0, 1]); where a pivot falls below kCholeskyPivot the subset is
    // ill-conditioned and the column-pivoting QR of R_S decides its rank and solution, as for
    // every subset before (the Cholesky is ~10× cheaper, and its error ε·cond² stays below 1e-8
    // relative where it is used).
    SmallVector x;
    const Eigen::LLT<Small> llt(gram);
    if (llt.info() == Eigen::Success && llt.matrixLLT().diagonal().array().square().minCoeff() > kCholeskyPivot) {
      x = llt.solve(rhs);
    } else {
      const Eigen::ColPivHouseholderQR<Small> qr(sub);
      if (qr.rank() < k) continue;
      x = qr.solve(c_head);
    }
    if ((x.array() < 0.0).any()) continue;
    const double cost = floor_cost + (sub * x - c_head).squaredNorm();
    if (cost < best.cost) {
      best.cost = cost;
      best.theta.setZero();
      for (int c = 0; c < k; ++c) best.theta[used[cols[c]]] = x[c] / scale[cols[c]];
    }
  }
  return best;
}

struct ProfilePoint {
  double t_b = 0.0;
  LinearSolution solution;
};

ProfilePoint SolveAt(const Problem& p, const Eigen::VectorXd& sqrt_w, double t_b) {
  return {t_b, SolveNonNegative(p, Basis(p, t_b), sqrt_w)};
}

ProfilePoint Profile(const Problem& p, const Eigen::VectorXd& sqrt_w, int grid_points) {
  if (!p.use[kColQ]) return SolveAt(p, sqrt_w, 1.0);
  const double lo = std::log(p.tau.minCoeff());
  const double hi = std::log(p.tau.maxCoeff());
  const int points = std::max(3, grid_points);
  std::vector<ProfilePoint> grid;
  int best = 0;
  for (int i = 0; i < points; ++i) {
    grid.push_back(SolveAt(p, sqrt_w, std::exp(lo + (hi - lo) * i / (points - 1))));
    if (grid.back().solution.cost < grid[static_cast<std::size_t>(best)].solution.cost) best = i;
  }
  const double a = lo + (hi - lo) * std::max(0, best - 1) / (points - 1);
  const double b = lo + (hi - lo) * std::min(points - 1, best + 1) / (points - 1);
  const auto result = boost::math::tools::brent_find_minima(
      [&](double log_t) { return SolveAt(p, sqrt_w, std::exp(log_t)).solution.cost; }, a, b, kBrentBits);
  ProfilePoint refined = SolveAt(p, sqrt_w, std::exp(result.first));
  return refined.solution.cost <= grid[static_cast<std::size_t>(best)].solution.cost ? refined
                                                                                      : grid[static_cast<std::size_t>(best)];
}

int ParameterCount(NoiseModelKind m) {
  switch (m) {
    case NoiseModelKind::kNK: return 2;
    case NoiseModelKind::kNKGM: return 4;
    case NoiseModelKind::kNKGMR: return 5;
    case NoiseModelKind::kAuto: return 2;  // the smallest candidate
  }
  return 0;
}

}  // namespace

namespace {

Problem MakeProblem(const std::vector<double>& tau, const std::vector<double>& avar, const std::vector<double>& edf) {
  if (tau.size() != avar.size() || tau.size() != edf.size()) {
    std::ostringstream msg;
    msg << "The noise fit got " << tau.size() << " averaging times, " << avar.size() << " variances and "
        << edf.size() << " EDFs; the three lists must have the same length.";
    throw std::invalid_argument(msg.str());
  }
  Problem p;
  const Eigen::Index n = static_cast<Eigen::Index>(tau.size());
  p.tau.resize(n);
  p.avar.resize(n);
  p.edf.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::size_t u = static_cast<std::size_t>(i);
    if (!(tau[u] > 0.0) || !(avar[u] > 0.0) || !(edf[u] > 0.0) || !std::isfinite(tau[u]) ||
        !std::isfinite(avar[u]) || !std::isfinite(edf[u])) {
      std::ostringstream msg;
      msg << "Point " << i << " of the noise fit (tau = " << tau[u] << " s, avar = " << avar[u] << ", edf = " << edf[u]
          << ") is not usable; every tau, Allan variance and EDF must be a positive finite number.";
      throw std::invalid_argument(msg.str());
    }
    p.tau[i] = tau[u];
    p.avar[i] = avar[u];
    p.edf[i] = edf[u];
  }
  return p;
}

void RequireEnoughPoints(NoiseModelKind model, std::size_t points) {
  const int parameters = ParameterCount(model);
  if (static_cast<int>(points) < parameters) {
    std::ostringstream msg;
    msg << "The " << NoiseModelName(model) << " noise model has " << parameters << " parameters but only " << points
        << " averaging times were given; use a longer series or a finer tau grid.";
    throw std::invalid_argument(msg.str());
  }
}

// The Satterthwaite point of the header: g · χ²_h quantile with the first two moments of the
// weighted residual sum of squares under covariance sigma (whitened), P the residual projection.
double MisfitPoint(const Eigen::MatrixXd& projection, const Eigen::MatrixXd& sigma, double probability) {
  const Eigen::MatrixXd ps = projection * sigma;
  const double mean = ps.trace();
  const double var = 2.0 * (ps * ps).trace();
  if (!(mean > 0.0) || !(var > 0.0) || !std::isfinite(mean) || !std::isfinite(var)) return kNaN;
  const double g = var / (2.0 * mean);
  const double h = 2.0 * mean * mean / var;
  const boost::math::chi_squared_distribution<double> chi2(h);
  return g * boost::math::quantile(boost::math::complement(chi2, probability));
}

// QAICc = χ²/ĉ + 2k + 2k(k+1)/(n − k − 1) (Burnham & Anderson 2002, eq. 6.3 with the small-sample
// term of AICc); +∞ when n − k − 1 ≤ 0.
double QuasiAicc(double chi2, double c_hat, int k, double n) {
  const double denom = n - k - 1.0;
  if (!(denom > 0.0)) return std::numeric_limits<double>::infinity();
  return chi2 / c_hat + 2.0 * k + 2.0 * k * (k + 1.0) / denom;
}

Problem ProblemFor(const Problem& base, NoiseModelKind model) {
  Problem p = base;
  p.use[kColQ] = model != NoiseModelKind::kNK;
  p.use[kColR] = model == NoiseModelKind::kNKGMR;
  return p;
}

// The model one term smaller: nkgmr → nkgm → nk (nk has none).
NoiseModelKind NestedModel(NoiseModelKind model) {
  return model == NoiseModelKind::kNKGMR ? NoiseModelKind::kNKGM : NoiseModelKind::kNK;
}

// A reweighted fit: the solution at the last pass and the weights it was fitted with.
struct WeightedFit {
  ProfilePoint point;
  Eigen::VectorXd sqrt_w;
  double chi2 = std::numeric_limits<double>::infinity();  // Σ w_i (σ̂²_i − σ²(τ_i))², the reported χ²
};

// Iteratively reweighted: w = edf / (2 v²), v = `start` first (the measured values, or a smaller
// model's), then the model's of the previous pass.
WeightedFit Reweighted(const Problem& p, Eigen::VectorXd v, const NoiseFitOptions& options) {
  WeightedFit f;
  for (int pass = 0; pass < std::max(1, options.reweight_passes); ++pass) {
    f.sqrt_w = (p.edf.array() / 2.0).sqrt() / v.array();
    f.point = Profile(p, f.sqrt_w, options.t_b_grid_points);
    const Eigen::VectorXd model_values = Basis(p, f.point.t_b) * f.point.solution.theta;
    v = model_values.cwiseMax(1e-3 * p.avar);  // guard: never a zero weight denominator
  }
  f.chi2 = f.sqrt_w.cwiseProduct(p.avar - Basis(p, f.point.t_b) * f.point.solution.theta).squaredNorm();
  return f;
}

// The fit of `model` that never fits worse than the model it contains: the reweighted fit from
// the data; where its χ² is above the nested model's (`nested`, fitted the same way), the fit
// started from the nested model's solution, and else the nested model's own fit (its extra term at
// zero, so exactly its χ²). The reweighting makes each model's χ² a sum with its own weights, so a
// larger model fitted from the data alone can end above the smaller one (T_B stuck at the edge of
// the τ range, as on real VIO errors, issue 21). nk has no nested model (`nested` null).
WeightedFit NestedFit(const Problem& base, NoiseModelKind model, const WeightedFit* nested,
                      const NoiseFitOptions& options) {
  const Problem p = ProblemFor(base, model);
  WeightedFit best = Reweighted(p, p.avar, options);
  if (nested == nullptr || !(best.chi2 > nested->chi2)) return best;
  const Problem q = ProblemFor(base, NestedModel(model));
  const Eigen::VectorXd nested_values = Basis(q, nested->point.t_b) * nested->point.solution.theta;
  WeightedFit from_nested = Reweighted(p, nested_values.cwiseMax(1e-3 * p.avar), options);
  if (from_nested.chi2 < best.chi2) best = std::move(from_nested);
  if (nested->chi2 < best.chi2) {
    best = *nested;
    // nk inside nkgm: Q_B = 0, and T_B, which then has no meaning, at the edge of the τ range.
    if (!q.use[kColQ]) best.point.t_b = p.tau.maxCoeff();
  }
  return best;
}

// The chain nk, nkgm, nkgmr up to `model`, each nested in the next.
WeightedFit ChainedFit(const Problem& base, NoiseModelKind model, const NoiseFitOptions& options) {
  WeightedFit fit = NestedFit(base, NoiseModelKind::kNK, nullptr, options);
  for (NoiseModelKind m : {NoiseModelKind::kNKGM, NoiseModelKind::kNKGMR}) {
    if (ParameterCount(m) > ParameterCount(model)) break;
    fit = NestedFit(base, m, &fit, options);
  }
  return fit;
}

// The NoiseFit of `model` from its weighted fit: terms, bounds, standard errors, χ², misfit, AICc.
NoiseFit Describe(const Problem& base, NoiseModelKind model, const WeightedFit& weighted, const NoiseFitOptions& options,
                  const AllanResult* allan) {
  const Problem p = ProblemFor(base, model);
  const Eigen::Index n = p.tau.size();
  const ProfilePoint& fit = weighted.point;
  const Eigen::VectorXd& sqrt_w = weighted.sqrt_w;

  NoiseFit out;
  out.model = model;
  const Eigen::Vector4d& th = fit.solution.theta;
  out.terms.n = std::sqrt(th[kColN]);
  out.terms.k = std::sqrt(th[kColK]);
  out.terms.q_b = p.use[kColQ] ? th[kColQ] : 0.0;
  out.terms.t_b = p.use[kColQ] ? fit.t_b : 0.0;
  out.terms.r = p.use[kColR] ? std::sqrt(th[kColR]) : 0.0;
  out.model_avar.resize(static_cast<std::size_t>(n));
  const Eigen::VectorXd model_values = Basis(p, fit.t_b) * th;
  for (Eigen::Index i = 0; i < n; ++i) out.model_avar[static_cast<std::size_t>(i)] = model_values[i];

  // Free parameters and the Jacobian of the model with respect to (N, K, T_B, Q_B, R).
  std::vector<std::string> names;
  std::vector<Eigen::VectorXd> derivative;
  auto add = [&](const std::string& name, bool free, const Eigen::VectorXd& d) {
    if (free) {
      names.push_back(name);
      derivative.push_back(d);
    } else {
      out.at_bound.push_back(name);
    }
  };
  add("N", th[kColN] > 0.0, 2.0 * out.terms.n * p.tau.cwiseInverse());
  add("K", th[kColK] > 0.0, 2.0 * out.terms.k * p.tau / 3.0);
  if (p.use[kColQ]) {
    const double lo = p.tau.minCoeff(), hi = p.tau.maxCoeff();
    const bool q_free = th[kColQ] > 0.0;
    const bool t_free = q_free && fit.t_b > lo * (1.0 + kEdgeRelative) && fit.t_b < hi * (1.0 - kEdgeRelative);
    Eigen::VectorXd d_t(n), d_q(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double h = kTbStep * fit.t_b;
      d_t[i] = th[kColQ] * (GaussMarkovAvar(fit.t_b + h, 1.0, p.tau[i]) - GaussMarkovAvar(fit.t_b - h, 1.0, p.tau[i])) / (2.0 * h);
      d_q[i] = GaussMarkovAvar(fit.t_b, 1.0, p.tau[i]);
    }
    add("T_B", t_free, d_t);
    add("Q_B", q_free, d_q);
  }
  if (p.use[kColR]) add("R", th[kColR] > 0.0, out.terms.r * p.tau.array().square().matrix());

  // The covariance of the estimates under the fitted model, whitened: Σ̃ = W^{1/2} C W^{1/2}.
  Eigen::MatrixXd sigma = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd covariance;
  if (allan != nullptr && options.correlated_errors && AllanCovarianceAvailable(allan->estimator, allan->length) &&
      ModelAvar(out.terms, p.tau[0]) > 0.0) {
    // The rate ramp: its f^-3 spectrum has no finite Allan covariance (eq. 2.18 diverges) and a
    // deterministic ramp makes C nearly rank one, so R's share of each estimate enters as an
    // independent chi-squared fluctuation at the estimate's EDF: 2(σ²(τ)² − σ²_{N,K,GM}(τ)²)/edf
    // is added to the diagonal (without it the ramp-dominated smooth errors of issue 13 got a
    // misfit point near 0 and n_eff ≈ 1).
    NoiseTerms stochastic = out.terms;
    stochastic.r = 0.0;
    covariance = ModelAvar(stochastic, p.tau[0]) > 0.0 ? AllanCovariance(stochastic, *allan)
                                                       : Eigen::MatrixXd::Zero(n, n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double total = model_values[i], rest = ModelAvar(stochastic, p.tau[i]);
      covariance(i, i) += 2.0 * (total * total - rest * rest) / p.edf[i];
    }
    sigma = sqrt_w.asDiagonal() * covariance * sqrt_w.asDiagonal();
    out.se_method = "correlated";
  }

  out.se = {kNaN, kNaN, kNaN, kNaN, kNaN};
  Eigen::MatrixXd projection = Eigen::MatrixXd::Identity(n, n);
  if (!names.empty()) {
    Eigen::MatrixXd j(n, static_cast<Eigen::Index>(names.size()));
    for (std::size_t c = 0; c < names.size(); ++c) j.col(static_cast<Eigen::Index>(c)) = sqrt_w.cwiseProduct(derivative[c]);
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(j);
    const Eigen::Index rank = qr.rank();
    const Eigen::MatrixXd q1 = qr.householderQ() * Eigen::MatrixXd::Identity(n, rank);
    projection -= q1 * q1.transpose();
    if (rank == j.cols()) {
      // (JᵀWJ)⁻¹ through the QR of W^{1/2}J (better conditioned than forming JᵀWJ), then the sandwich.
      const Eigen::MatrixXd r = qr.matrixR().topLeftCorner(j.cols(), j.cols()).triangularView<Eigen::Upper>();
      const Eigen::MatrixXd r_inv = r.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(j.cols(), j.cols()));
      const Eigen::MatrixXd bread = qr.colsPermutation() * (r_inv * r_inv.transpose()) * qr.colsPermutation().transpose();
      const Eigen::MatrixXd cov = out.se_method == "correlated" ? Eigen::MatrixXd(bread * j.transpose() * sigma * j * bread) : bread;
      for (std::size_t c = 0; c < names.size(); ++c) {
        const double se = std::sqrt(cov(static_cast<Eigen::Index>(c), static_cast<Eigen::Index>(c)));
        if (names[c] == "N") out.se.n = se;
        if (names[c] == "K") out.se.k = se;
        if (names[c] == "T_B") out.se.t_b = se;
        if (names[c] == "Q_B") out.se.q_b = se;
        if (names[c] == "R") out.se.r = se;
      }
    }
  }
  out.chi2 = (sqrt_w.cwiseProduct(p.avar - model_values)).squaredNorm();
  out.dof = static_cast<int>(n) - static_cast<int>(names.size());
  out.reduced_chi2 = out.dof > 0 ? out.chi2 / out.dof : kNaN;
  double point = MisfitPoint(projection, sigma, options.misfit_probability);
  if (!std::isfinite(point) && out.se_method == "correlated") {
    point = MisfitPoint(projection, Eigen::MatrixXd::Identity(n, n), options.misfit_probability);
  }
  out.misfit_threshold = out.dof > 0 ? point / out.dof : kNaN;
  out.misfit = out.dof > 0 && std::isfinite(point) && out.chi2 > point;
  // The pointwise envelope: at each τ, ν σ̂²/σ²(τ) ~ χ²_ν under the fitted curve (ν the estimate's
  // own EDF); the curve is a misfit where some τ lies outside the two-sided 1 − α/n interval
  // (Bonferroni over the n points). It reads the data's EDF only, so an extra term cannot loosen
  // it — the χ² test above weighs with the fitted model's covariance, which a rate ramp inflates
  // (reduced χ² of 30 passed for an nkgmr curve 8× off the data at long τ, issue 21).
  double worst_p = 1.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double ratio = model_values[i] > 0.0 ? p.avar[i] / model_values[i] : kNaN;
    double pv = 0.0;
    if (std::isfinite(ratio)) {
      const boost::math::chi_squared_distribution<double> law(p.edf[i]);
      const double x = p.edf[i] * ratio;
      pv = 2.0 * std::min(boost::math::cdf(law, x), boost::math::cdf(boost::math::complement(law, x)));
    }
    if (pv < worst_p) {
      worst_p = pv;
      out.worst_point_tau = p.tau[i];
      out.worst_point_ratio = std::isfinite(ratio) && ratio > 0.0 ? std::sqrt(1.0 / ratio) : kNaN;
    }
  }
  out.point_misfit = worst_p < options.misfit_probability / static_cast<double>(n);
  out.misfit = out.misfit || out.point_misfit;
  out.effective_points = covariance.size() > 0 ? EffectiveCount(covariance) : static_cast<double>(n);
  out.aicc = QuasiAicc(out.chi2, std::max(1.0, static_cast<double>(n) / out.effective_points), ParameterCount(model),
                       static_cast<double>(n));
  return out;
}

NoiseFit FitFixed(const Problem& base, NoiseModelKind model, const NoiseFitOptions& options, const AllanResult* allan) {
  RequireEnoughPoints(model, static_cast<std::size_t>(base.tau.size()));
  return Describe(base, model, ChainedFit(base, model, options), options, allan);
}

NoiseFit Fit(const Problem& p, const NoiseFitOptions& options, const AllanResult* allan) {
  if (options.model != NoiseModelKind::kAuto) return FitFixed(p, options.model, options, allan);
  RequireEnoughPoints(NoiseModelKind::kNK, static_cast<std::size_t>(p.tau.size()));
  std::vector<NoiseFit> fits;
  std::vector<NoiseModelScore> scores;
  std::size_t best = 0;
  WeightedFit chain;  // the candidates fitted in order, each nested in the next
  bool have_chain = false;
  for (NoiseModelKind m : {NoiseModelKind::kNK, NoiseModelKind::kNKGM, NoiseModelKind::kNKGMR}) {
    NoiseModelScore score;
    score.model = m;
    if (p.tau.size() < ParameterCount(m)) {
      score.aicc = std::numeric_limits<double>::infinity();
      score.chi2 = score.reduced_chi2 = score.effective_points = kNaN;
      scores.push_back(score);
      continue;
    }
    chain = NestedFit(p, m, have_chain ? &chain : nullptr, options);
    have_chain = true;
    NoiseFit f = Describe(p, m, chain, options, allan);
    score.chi2 = f.chi2;
    score.dof = f.dof;
    score.reduced_chi2 = f.reduced_chi2;
    score.effective_points = f.effective_points;
    score.aicc = f.aicc;
    score.misfit = f.misfit;
    if (fits.empty() || f.aicc < fits[best].aicc) best = fits.size();
    fits.push_back(std::move(f));
    scores.push_back(score);
  }
  // QAICc: one variance-inflation factor ĉ = n / n_eff for every candidate, from the most general
  // model fitted (Burnham & Anderson 2002, §6.2: ĉ from the global model).
  const double c_hat = std::max(1.0, static_cast<double>(p.tau.size()) / fits.back().effective_points);
  best = 0;
  for (std::size_t i = 0, f = 0; i < scores.size(); ++i) {
    if (!std::isfinite(scores[i].chi2)) continue;
    const int k = ParameterCount(scores[i].model);
    scores[i].aicc = QuasiAicc(scores[i].chi2, c_hat, k, static_cast<double>(p.tau.size()));
    fits[f].aicc = scores[i].aicc;
    ++f;
  }
  // The smallest AICc among the candidates that describe the data; among all only when none does
  // (the chosen fit is then a misfit and says so). A misfit never wins on AICc alone: AICc ranks
  // models by their evidence, the misfit test says whether a model can be the data's at all.
  bool any_fits = false;
  for (const NoiseFit& f : fits) any_fits = any_fits || !f.misfit;
  best = fits.size();
  for (std::size_t f = 0; f < fits.size(); ++f) {
    if (any_fits && fits[f].misfit) continue;
    if (best == fits.size() || fits[f].aicc < fits[best].aicc) best = f;
  }
  NoiseFit chosen = std::move(fits[best]);
  chosen.automatic = true;
  chosen.candidates = std::move(scores);
  return chosen;
}

}  // namespace

int NoiseFit::BoundMask() const {
  int mask = 0;
  for (const std::string& name : at_bound) {
    if (name == "N") mask |= kBoundN;
    if (name == "K") mask |= kBoundK;
    if (name == "T_B") mask |= kBoundTB;
    if (name == "Q_B") mask |= kBoundQB;
    if (name == "R") mask |= kBoundR;
  }
  return mask;
}

std::string NoiseFitWarning(NoiseModelKind model, double reduced_chi2, double threshold) {
  if (!(reduced_chi2 > threshold)) return "";
  char text[160];
  std::snprintf(text, sizeof text, "%s does not describe the data: reduced chi2 %.3g > %.3g (99.9 %% point)",
                NoiseModelName(model).c_str(), reduced_chi2, threshold);
  return text;
}

std::string NoiseFitWarning(NoiseModelKind model, double reduced_chi2, double threshold, bool point_misfit,
                            double worst_ratio, double worst_tau) {
  std::string chi2 = NoiseFitWarning(model, reduced_chi2, threshold);
  if (!point_misfit) return chi2;
  char text[200];
  std::snprintf(text, sizeof text, "%s: the fitted curve is %.3g× the data at tau %.3g s, outside its 99.9 %% interval",
                chi2.empty() ? (NoiseModelName(model) + " does not describe the data").c_str() : chi2.c_str(),
                worst_ratio, worst_tau);
  return text;
}

std::string NoiseFitWarning(const NoiseFit& fit) {
  return fit.misfit ? NoiseFitWarning(fit.model, fit.reduced_chi2, fit.misfit_threshold, fit.point_misfit,
                                      fit.worst_point_ratio, fit.worst_point_tau)
                    : "";
}

NoiseFit FitNoiseModel(const std::vector<double>& tau, const std::vector<double>& avar,
                       const std::vector<double>& edf, const NoiseFitOptions& options) {
  return Fit(MakeProblem(tau, avar, edf), options, nullptr);
}

NoiseFit FitNoiseModel(const AllanResult& result, const AllanIntervals& intervals, const NoiseFitOptions& options) {
  return Fit(MakeProblem(result.tau, result.avar, intervals.edf), options, &result);
}

SlopeReadouts ReadSlopes(const AllanResult& result, double slope_tolerance) {
  SlopeReadouts out;
  const std::size_t count = result.tau.size();
  double best_n = slope_tolerance, best_k = slope_tolerance;
  for (std::size_t i = 0; i + 1 < count; ++i) {
    if (!(result.adev[i] > 0.0) || !(result.adev[i + 1] > 0.0)) continue;
    const double lt0 = std::log(result.tau[i]), lt1 = std::log(result.tau[i + 1]);
    const double ls0 = std::log(result.adev[i]), ls1 = std::log(result.adev[i + 1]);
    const double slope = (ls1 - ls0) / (lt1 - lt0);
    const double tau_mid = std::exp(0.5 * (lt0 + lt1));
    const double sigma_mid = std::exp(0.5 * (ls0 + ls1));
    if (std::abs(slope + 0.5) <= best_n) {
      best_n = std::abs(slope + 0.5);
      out.n = {sigma_mid * std::sqrt(tau_mid), tau_mid, true};  // σ(1 s) on the −1/2 line, eq. 2.7
    }
    if (std::abs(slope - 0.5) <= best_k) {
      best_k = std::abs(slope - 0.5);
      out.k = {sigma_mid * std::sqrt(3.0 / tau_mid), tau_mid, true};  // σ(3 s) on the +1/2 line, eq. 2.10
    }
  }
  if (count >= 3) {
    const auto it = std::min_element(result.adev.begin(), result.adev.end());
    const std::size_t i = static_cast<std::size_t>(it - result.adev.begin());
    if (i > 0 && i + 1 < count) {
      out.b = {*it / std::sqrt(2.0 * std::log(2.0) / M_PI), result.tau[i], true};  // floor of eq. 2.13
    }
  }
  return out;
}

std::string NoiseModelName(NoiseModelKind model) {
  switch (model) {
    case NoiseModelKind::kNK: return "nk";
    case NoiseModelKind::kNKGM: return "nkgm";
    case NoiseModelKind::kNKGMR: return "nkgmr";
    case NoiseModelKind::kAuto: return "auto";
  }
  return "?";
}

NoiseModelKind ParseNoiseModel(const std::string& name) {
  if (name == "nk") return NoiseModelKind::kNK;
  if (name == "nkgm") return NoiseModelKind::kNKGM;
  if (name == "nkgmr") return NoiseModelKind::kNKGMR;
  if (name == "auto") return NoiseModelKind::kAuto;
  throw std::invalid_argument("The noise model '" + name + "' is not one of nk, nkgm, nkgmr, auto.");
}

}  // namespace vodoe::estimation
