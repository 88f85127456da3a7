#include "estimation/subspace/prediction_error_noise_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "estimation/subspace/model_invariants.h"
#include "estimation/subspace/riccati.h"

namespace vodoe::estimation {

namespace {

// The residuals and their covariance at one parameter point; log_det = +inf when the
// covariance is not positive definite.
struct Evaluation {
  Eigen::MatrixXd e;      // T × l
  Eigen::MatrixXd sigma;  // l × l
  double log_det = std::numeric_limits<double>::infinity();
};

Evaluation Evaluate(const StateSpaceModel& model, const Eigen::MatrixXd& K, const Eigen::MatrixXd& u,
                    const Eigen::MatrixXd& y, const Eigen::VectorXd& x0) {
  Evaluation ev;
  ev.e = OneStepPredictionErrors(model, K, u, y, x0);
  ev.sigma = ev.e.transpose() * ev.e / static_cast<double>(ev.e.rows());
  // Singular (an output the model predicts exactly, or two outputs that are one): a pivot of the
  // Cholesky factor — the residual's standard deviation not explained by the outputs before it —
  // below 1e-6 of the largest. Real outputs in one unit are not a million times apart.
  Eigen::LLT<Eigen::MatrixXd> llt(ev.sigma);
  if (llt.info() == Eigen::Success) {
    const Eigen::VectorXd d = Eigen::MatrixXd(llt.matrixL()).diagonal();
    if ((d.array() > 1e-6 * d.maxCoeff()).all()) ev.log_det = 2.0 * d.array().log().sum();
  }
  return ev;
}

// Gauss–Newton normal equations of Σ_t e(t)ᵀ W e(t) at (K, x0): H = Σ Jᵀ W J, g = Σ Jᵀ W e with
// J(t) = ∂e(t)/∂θ, θ = [vec K (column-major); x̂(0)], from the sensitivity recursion
// ∂x̂(t+1) = (A − K C) ∂x̂(t) + ∂K e(t) (∂x̂(0) = [0 I] for the x̂(0) part), ∂e(t) = −C ∂x̂(t).
// With W = L Lᵀ, Jᵀ W J = (Lᵀ J)ᵀ (Lᵀ J) and Jᵀ W e = (Lᵀ J)ᵀ (Lᵀ e): the rows Lᵀ J(t) of a block
// of samples are gathered and added to H by one symmetric product a block. N, L: the order and
// the outputs at compile time (3 × 3, the thesis' models, runs on fixed-size matrices), or
// Eigen::Dynamic. H and g cover θ with x̂(0) always (p = n l + n); its last n rows are 0 when
// the initial state is not estimated.
template <int N, int L>
void NormalEquations(const StateSpaceModel& model, const Eigen::MatrixXd& K, const Eigen::MatrixXd& e,
                     const Eigen::MatrixXd& W, bool with_x0, Eigen::MatrixXd& H, Eigen::VectorXd& g) {
  constexpr int P = N == Eigen::Dynamic || L == Eigen::Dynamic ? Eigen::Dynamic : N * L + N;
  const Eigen::Index n = model.Order();
  const Eigen::Index l = model.Outputs();
  const Eigen::Index p = n * l + n;
  const Eigen::Matrix<double, N, N> a_bar = model.A - K * model.C;
  const Eigen::Matrix<double, L, L> lt = W.llt().matrixL().transpose();
  const Eigen::Matrix<double, L, N> minus_lt_c = -(lt * model.C);  // Lᵀ J(t) = −Lᵀ C ∂x̂(t)
  Eigen::Matrix<double, N, P> sens = Eigen::Matrix<double, N, P>::Zero(n, p);
  if (with_x0) sens.rightCols(n).setIdentity();
  Eigen::Matrix<double, N, P> next(n, p);
  constexpr Eigen::Index kBlock = 64;  // samples a block
  // Lᵀ J(t), l rows a sample, row-major so that a sample's rows are written contiguously.
  Eigen::Matrix<double, Eigen::Dynamic, P, Eigen::RowMajor> rows(kBlock * l, p);
  Eigen::VectorXd weighted(kBlock * l);  // Lᵀ e(t)
  H = Eigen::MatrixXd::Zero(p, p);
  g = Eigen::VectorXd::Zero(p);
  const Eigen::Index T = e.rows();
  for (Eigen::Index t0 = 0; t0 < T; t0 += kBlock) {
    const Eigen::Index count = std::min(kBlock, T - t0);
    for (Eigen::Index k = 0; k < count; ++k) {
      const Eigen::Index t = t0 + k;
      const Eigen::Matrix<double, L, 1> et = e.row(t).transpose();
      rows.middleRows(k * l, l).noalias() = minus_lt_c * sens;
      weighted.segment(k * l, l).noalias() = lt * et;
      next.noalias() = a_bar * sens;
      for (Eigen::Index j = 0; j < l; ++j) next.block(0, j * n, n, n).diagonal().array() += et[j];
      sens = next;
    }
    const auto block = rows.topRows(count * l);
    H.selfadjointView<Eigen::Lower>().rankUpdate(block.transpose(), 1.0);
    g.noalias() += block.transpose() * weighted.head(count * l);
  }
  H = H.selfadjointView<Eigen::Lower>();
  if (!with_x0) {
    H.conservativeResize(n * l, n * l);
    g.conservativeResize(n * l);
  }
}

template <int N, int L, int M = Eigen::Dynamic>
Eigen::MatrixXd PredictionErrors(const StateSpaceModel& model, const Eigen::MatrixXd& K, const Eigen::MatrixXd& u,
                                 const Eigen::MatrixXd& y, const Eigen::VectorXd& x0) {
  const Eigen::Matrix<double, N, N> a = model.A;
  const Eigen::Matrix<double, N, M> b = model.B;
  const Eigen::Matrix<double, L, N> c = model.C;
  const Eigen::Matrix<double, L, M> d = model.D;
  const Eigen::Matrix<double, N, L> k = K;
  const bool feedthrough = !model.D.isZero(0.0);
  Eigen::MatrixXd e(y.rows(), y.cols());
  Eigen::Matrix<double, N, 1> x = x0;
  Eigen::Matrix<double, L, 1> et(y.cols());
  for (Eigen::Index t = 0; t < y.rows(); ++t) {
    et.noalias() = y.row(t).transpose() - c * x;
    if (feedthrough) et.noalias() -= d * u.row(t).transpose();
    e.row(t) = et.transpose();
    x = a * x + b * u.row(t).transpose() + k * et;
  }
  return e;
}

bool ThesisSized(const StateSpaceModel& model) { return model.Order() == 3 && model.Outputs() == 3; }

void NormalEquationsOf(const StateSpaceModel& model, const Eigen::MatrixXd& K, const Eigen::MatrixXd& e,
                       const Eigen::MatrixXd& W, bool with_x0, Eigen::MatrixXd& H, Eigen::VectorXd& g) {
  if (ThesisSized(model)) {
    NormalEquations<3, 3>(model, K, e, W, with_x0, H, g);
  } else {
    NormalEquations<Eigen::Dynamic, Eigen::Dynamic>(model, K, e, W, with_x0, H, g);
  }
}

void Unpack(const Eigen::VectorXd& theta, Eigen::Index n, Eigen::Index l, bool with_x0, Eigen::MatrixXd& K,
            Eigen::VectorXd& x0) {
  K = Eigen::Map<const Eigen::MatrixXd>(theta.data(), n, l);
  if (with_x0) x0 = theta.tail(n);
}

}  // namespace

Eigen::MatrixXd OneStepPredictionErrors(const StateSpaceModel& model, const Eigen::MatrixXd& K,
                                        const Eigen::MatrixXd& u, const Eigen::MatrixXd& y, const Eigen::VectorXd& x0) {
  const Eigen::Index n = model.Order();
  const Eigen::Index l = model.Outputs();
  if (u.rows() != y.rows() || u.cols() != model.Inputs() || y.cols() != l || K.rows() != n || K.cols() != l ||
      x0.size() != n) {
    std::ostringstream msg;
    msg << "one-step prediction errors: u (" << u.rows() << " x " << u.cols() << "), y (" << y.rows() << " x "
        << y.cols() << "), K (" << K.rows() << " x " << K.cols() << ") and x0 (" << x0.size()
        << ") do not fit a model of order " << n << " with " << model.Inputs() << " inputs and " << l << " outputs";
    throw std::invalid_argument(msg.str());
  }
  if (ThesisSized(model)) {
    return model.Inputs() == 3 ? PredictionErrors<3, 3, 3>(model, K, u, y, x0) : PredictionErrors<3, 3>(model, K, u, y, x0);
  }
  return PredictionErrors<Eigen::Dynamic, Eigen::Dynamic>(model, K, u, y, x0);
}

PredictionErrorNoiseModel FitNoiseModelByPredictionError(const StateSpaceModel& model, const Eigen::MatrixXd& u,
                                                         const Eigen::MatrixXd& y,
                                                         const std::vector<Eigen::MatrixXd>& starting_gains,
                                                         const Eigen::VectorXd& x0,
                                                         const PredictionErrorOptions& options) {
  ValidateStateSpaceModel(model, "prediction-error noise model");
  const Eigen::Index n = model.Order();
  const Eigen::Index l = model.Outputs();
  const bool with_x0 = options.estimate_initial_state;
  const Eigen::Index p = n * l + (with_x0 ? n : 0);
  if (u.rows() != y.rows() || u.cols() != model.Inputs() || y.cols() != l || x0.size() != n) {
    throw std::invalid_argument("prediction-error noise model: the data or x0 do not fit the model's sizes");
  }
  if (y.rows() < 2 * p) {
    std::ostringstream msg;
    msg << "prediction-error noise model: " << y.rows() << " samples are too few for " << p
        << " parameters (K and x(0)); at least " << 2 * p << " are needed";
    throw std::invalid_argument(msg.str());
  }

  // The starting gains: the caller's, K = 0 (the output-error predictor) when A is stable, and
  // the Riccati gain with unit weights, which stabilises A − K C whenever (A, C) is detectable.
  std::vector<Eigen::MatrixXd> starts;
  for (const Eigen::MatrixXd& k : starting_gains) {
    if (k.rows() == n && k.cols() == l && k.allFinite()) starts.push_back(k);
  }
  starts.push_back(Eigen::MatrixXd::Zero(n, l));
  try {
    starts.push_back(SolveKalmanDare(model.A, model.C, Eigen::MatrixXd::Identity(n, n), Eigen::MatrixXd::Identity(l, l),
                                     Eigen::MatrixXd::Zero(n, l))
                         .K);
  } catch (const std::exception&) {
    // (A, C) not detectable: only the other starts remain.
  }
  PredictionErrorNoiseModel best;
  Evaluation current;
  bool stable_start = false;
  for (const Eigen::MatrixXd& k : starts) {
    if (!(SpectralRadius(model.A - k * model.C) < options.max_spectral_radius)) continue;
    stable_start = true;
    Evaluation ev = Evaluate(model, k, u, y, x0);
    if (ev.log_det < current.log_det) {
      current = std::move(ev);
      best.K = k;
    }
  }
  if (!stable_start) {
    throw std::runtime_error(
        "prediction-error noise model: no starting gain gives a stable predictor A - K C ((A, C) is not detectable), "
        "so no Kalman gain can be fitted");
  }
  if (best.K.size() == 0 || !std::isfinite(current.log_det)) {
    throw std::runtime_error(
        "prediction-error noise model: the one-step prediction errors have a singular covariance (the data are "
        "noise-free in some output direction), so there is no noise model to fit");
  }
  best.x0 = x0;

  Eigen::VectorXd theta(p);
  theta.head(n * l) = Eigen::Map<const Eigen::VectorXd>(best.K.data(), n * l);
  if (with_x0) theta.tail(n) = x0;
  double lambda = 1e-3;
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  bool refresh = true;
  for (int it = 0; it < options.max_iterations;) {
    if (refresh) {
      const Eigen::MatrixXd W = current.sigma.llt().solve(Eigen::MatrixXd::Identity(l, l));
      NormalEquationsOf(model, best.K, current.e, W, with_x0, H, g);
      refresh = false;
    }
    // Levenberg–Marquardt: (H + λ diag H) δ = −g, the diagonal floored so that a parameter the
    // data barely see (a state the outputs hardly observe) cannot make the system singular.
    Eigen::VectorXd diag = H.diagonal();
    const double floor = 1e-12 * std::max(diag.maxCoeff(), std::numeric_limits<double>::min());
    diag = diag.cwiseMax(floor);
    Eigen::MatrixXd damped = H;
    damped.diagonal() += lambda * diag;
    const Eigen::VectorXd delta = damped.ldlt().solve(-g);
    Eigen::MatrixXd k_try;
    Eigen::VectorXd x0_try = best.x0;
    const Eigen::VectorXd theta_try = theta + delta;
    Unpack(theta_try, n, l, with_x0, k_try, x0_try);
    bool accepted = false;
    if (delta.allFinite() && SpectralRadius(model.A - k_try * model.C) < options.max_spectral_radius) {
      Evaluation ev = Evaluate(model, k_try, u, y, x0_try);
      if (ev.log_det < current.log_det) {
        const double gain = current.log_det - ev.log_det;
        theta = theta_try;
        best.K = std::move(k_try);
        best.x0 = std::move(x0_try);
        current = std::move(ev);
        lambda = std::max(lambda / 10.0, 1e-12);
        accepted = true;
        refresh = true;
        ++it;
        best.iterations = it;
        if (gain < options.log_det_tolerance) {
          best.converged = true;
          break;
        }
      }
    }
    if (!accepted) {
      lambda *= 10.0;
      // No step of any length lowers the criterion: a stationary point to rounding.
      if (lambda > 1e12) {
        best.converged = true;
        break;
      }
    }
  }
  best.innovation_cov = 0.5 * (current.sigma + current.sigma.transpose());
  best.log_det = current.log_det;
  best.spectral_radius = SpectralRadius(model.A - best.K * model.C);
  return best;
}

}  // namespace vodoe::estimation
