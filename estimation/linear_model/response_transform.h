// Transforms of a positive response before an ANOVA, for responses whose within-cell variance
// grows with the mean (the fitted noise terms of a campaign): the logarithm and the Box–Cox power
// family (Box & Cox 1964, "An analysis of transformations", JRSS B 26(2), 211–252, eq. 1)
//   y^(λ) = (y^λ − 1) / λ  (λ ≠ 0),   log y  (λ = 0),
// with λ estimated by maximising the profile log-likelihood of a linear model y^(λ) = X b + e,
// e ~ N(0, σ² I) (eq. 8 there, the Jacobian term included):
//   L(λ) = −(n/2) log(RSS(λ) / n) + (λ − 1) Σ log y_i,   RSS(λ) = ‖(I − P_X) y^(λ)‖².
//
//   Eigen::VectorXd z = ApplyTransform(ResponseTransform::kLog, y, 0.0);
//   BoxCoxEstimate e = EstimateBoxCoxLambda(X, y);          // e.lambda on [−2, 2]
#pragma once

#include <string>

#include <Eigen/Core>

namespace vodoe::estimation {

enum class ResponseTransform { kNone, kLog, kBoxCox };
std::string ResponseTransformName(ResponseTransform t);         // "none" | "log" | "boxcox"
ResponseTransform ParseResponseTransform(const std::string& name);  // throws std::invalid_argument naming it

// The first index of a value that is not positive and finite, or −1: log and Box–Cox need y > 0.
Eigen::Index FirstNonPositive(const Eigen::Ref<const Eigen::VectorXd>& y);

// y unchanged, log y, or y^(λ). Throws std::invalid_argument naming the (1-based) value that is
// not positive for log and Box–Cox.
Eigen::VectorXd ApplyTransform(ResponseTransform t, const Eigen::Ref<const Eigen::VectorXd>& y, double lambda);

struct BoxCoxEstimate {
  double lambda = 1.0;
  double log_likelihood = 0.0;   // L(λ) at the maximum
};

struct BoxCoxOptions {
  // The search interval of λ; [−2, 2] holds the transforms one would use (1/y² … y²).
  double lambda_min = -2.0, lambda_max = 2.0;
  // Grid points before Brent's refinement (Boost.Math) around the best: guards against a local
  // maximum (L is usually unimodal).
  int grid_points = 81;
};

// The λ of largest L(λ) for the model matrix X (n × p, full column rank, e.g. cell indicators or
// an ANOVA model matrix) and the positive responses y (n). Throws std::invalid_argument for a
// non-positive y, mismatched sizes or no residual degrees of freedom.
BoxCoxEstimate EstimateBoxCoxLambda(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const BoxCoxOptions& options = {});

// L(λ) itself, for tests and plots.
double BoxCoxProfileLogLikelihood(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, double lambda);

}  // namespace vodoe::estimation
