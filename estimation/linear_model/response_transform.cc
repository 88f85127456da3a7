#include "estimation/linear_model/response_transform.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/QR>
#include <boost/math/tools/minima.hpp>

namespace vodoe::estimation {
namespace {

// Residual projector of X applied by a QR of X, once per estimate.
class Residualizer {
 public:
  explicit Residualizer(const Eigen::MatrixXd& x) : qr_(x) {
    if (qr_.rank() >= x.rows()) {
      throw std::invalid_argument("The Box–Cox profile likelihood needs residual degrees of freedom: the model has rank " +
                                  std::to_string(qr_.rank()) + " for " + std::to_string(x.rows()) + " values.");
    }
  }
  double Rss(const Eigen::VectorXd& z) const {
    // ‖(I − Q1 Q1ᵀ) z‖² = ‖Q2ᵀ z‖²: the trailing coordinates of Qᵀ z.
    const Eigen::VectorXd qz = qr_.householderQ().transpose() * z;
    return qz.tail(qz.size() - qr_.rank()).squaredNorm();
  }

 private:
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr_;
};

double LogLikelihood(const Residualizer& r, const Eigen::VectorXd& y, double sum_log, double lambda) {
  const double n = static_cast<double>(y.size());
  const double rss = r.Rss(ApplyTransform(ResponseTransform::kBoxCox, y, lambda));
  if (!(rss > 0.0)) return std::numeric_limits<double>::infinity();  // a perfect fit
  return -0.5 * n * std::log(rss / n) + (lambda - 1.0) * sum_log;
}

void CheckSizes(const Eigen::MatrixXd& x, const Eigen::VectorXd& y) {
  if (x.rows() != y.size()) {
    throw std::invalid_argument("The Box–Cox model matrix has " + std::to_string(x.rows()) + " rows for " +
                                std::to_string(y.size()) + " responses.");
  }
  if (const Eigen::Index i = FirstNonPositive(y); i >= 0) {
    throw std::invalid_argument("The Box–Cox transform needs positive responses; value " + std::to_string(i + 1) +
                                " is " + std::to_string(y[i]) + ".");
  }
}

}  // namespace

std::string ResponseTransformName(ResponseTransform t) {
  switch (t) {
    case ResponseTransform::kNone: return "none";
    case ResponseTransform::kLog: return "log";
    case ResponseTransform::kBoxCox: return "boxcox";
  }
  return "none";
}

ResponseTransform ParseResponseTransform(const std::string& name) {
  if (name == "none") return ResponseTransform::kNone;
  if (name == "log") return ResponseTransform::kLog;
  if (name == "boxcox") return ResponseTransform::kBoxCox;
  throw std::invalid_argument("The response transform '" + name + "' is not one of none, log, boxcox.");
}

Eigen::Index FirstNonPositive(const Eigen::Ref<const Eigen::VectorXd>& y) {
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    if (!(y[i] > 0.0) || !std::isfinite(y[i])) return i;
  }
  return -1;
}

Eigen::VectorXd ApplyTransform(ResponseTransform t, const Eigen::Ref<const Eigen::VectorXd>& y, double lambda) {
  if (t == ResponseTransform::kNone) return y;
  if (const Eigen::Index i = FirstNonPositive(y); i >= 0) {
    throw std::invalid_argument("The " + ResponseTransformName(t) + " transform needs positive values; value " +
                                std::to_string(i + 1) + " is " + std::to_string(y[i]) + ".");
  }
  if (t == ResponseTransform::kLog || lambda == 0.0) return y.array().log().matrix();
  // (y^λ − 1)/λ = expm1(λ log y)/λ keeps digits for λ near 0.
  return ((lambda * y.array().log()).unaryExpr([](double v) { return std::expm1(v); }) / lambda).matrix();
}

double BoxCoxProfileLogLikelihood(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, double lambda) {
  CheckSizes(X, y);
  const Residualizer r(X);
  return LogLikelihood(r, y, y.array().log().sum(), lambda);
}

BoxCoxEstimate EstimateBoxCoxLambda(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const BoxCoxOptions& options) {
  CheckSizes(X, y);
  if (!(options.lambda_min < options.lambda_max) || options.grid_points < 3) {
    throw std::invalid_argument("The Box–Cox search needs lambda_min < lambda_max and at least 3 grid points.");
  }
  const Residualizer r(X);
  const double sum_log = y.array().log().sum();
  const double step = (options.lambda_max - options.lambda_min) / (options.grid_points - 1);
  int best = 0;
  double best_value = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < options.grid_points; ++i) {
    const double value = LogLikelihood(r, y, sum_log, options.lambda_min + i * step);
    if (value > best_value) {
      best_value = value;
      best = i;
    }
  }
  const double lo = options.lambda_min + std::max(0, best - 1) * step;
  const double hi = options.lambda_min + std::min(options.grid_points - 1, best + 1) * step;
  const auto result = boost::math::tools::brent_find_minima(
      [&](double lambda) { return -LogLikelihood(r, y, sum_log, lambda); }, lo, hi, 40);
  BoxCoxEstimate e;
  if (-result.second >= best_value) {
    e.lambda = result.first;
    e.log_likelihood = -result.second;
  } else {
    e.lambda = options.lambda_min + best * step;
    e.log_likelihood = best_value;
  }
  return e;
}

}  // namespace vodoe::estimation
