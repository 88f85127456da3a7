// Ordinary least-squares regression of a response on numeric regressors in natural units (the
// thesis' Table 4.1 models y = a + b·x1 + c·x2 + d·x3), with the inference a user reads off
// it: standard errors, t and p, R² and adjusted R², the residual standard error, confidence
// intervals of the coefficients and confidence/prediction intervals of new responses.
//
//   RegressionFit fit = FitRegression(x, y, {"height", "tav"});     // x: one column per regressor
//   fit.coefficients[1].estimate;  fit.r_squared;
//   Prediction p = PredictResponse(fit, Eigen::Vector2d(1.5, 0.3));   // p.prediction_low …
//
// Numerics: the columns are scaled to unit norm and the scaled matrix is factored by Householder
// QR with column pivoting in long double, followed by iterative refinement; that is what the
// ill-conditioned NIST problems (Filip, Wampler4/5, Longley) need. A fit of a few hundred rows
// costs microseconds; this is not the hot path of the studies (AnovaModel is).
// tests/estimation/regression_nist_test.cc states the digits obtained per data set.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace vodoe::estimation {

struct RegressionOptions {
  // Fit an intercept (a column of ones, listed first and named "(Intercept)"). Without it R² is
  // the uncentred one, as R's lm reports.
  bool intercept = true;
  // Level of the coefficient and prediction intervals (two-sided).
  double confidence = 0.95;
  // Iterative-refinement sweeps after the QR solution; 0 gives the plain QR solution. Each costs
  // one matrix-vector product and one QR solve.
  int refinement_steps = 3;
  // A regressor whose scaled column has a pivot below rank_tolerance × the largest is reported as
  // collinear with the others (the fit is refused).
  double rank_tolerance = 1e-14;
};

struct Coefficient {
  std::string name;
  double estimate = 0.0;
  double std_error = 0.0;
  double t = 0.0;
  double p = 1.0;  // two-sided, Student t with df_residual d.f.
  double ci_low = 0.0, ci_high = 0.0;
};

struct RegressionFit {
  std::vector<Coefficient> coefficients;  // "(Intercept)" first when fitted
  bool intercept = true;
  double confidence = 0.95;
  double df_residual = 0.0;
  double ss_residual = 0.0;
  double ss_regression = 0.0;  // explained SS (about the mean when there is an intercept)
  double residual_sd = 0.0;    // sqrt(ss_residual / df_residual)
  double r_squared = 0.0;
  double adj_r_squared = 0.0;
  double f = 0.0;  // overall F of the regressors
  double p_f = 1.0;
  Eigen::VectorXd fitted, residuals;
  // (X'X)^{-1} in natural units (multiply by residual_sd² for the covariance of the estimates).
  Eigen::MatrixXd unscaled_covariance;
};

// Fits y on the columns of `x` (rows = observations). `names` names the columns (empty: x1, x2…).
// Throws std::invalid_argument on a size mismatch, a non-finite value (naming row and column),
// no residual degrees of freedom, or a column that is collinear with the others (naming it).
RegressionFit FitRegression(const Eigen::Ref<const Eigen::MatrixXd>& x, const Eigen::Ref<const Eigen::VectorXd>& y,
                            const std::vector<std::string>& names = {}, const RegressionOptions& options = {});

struct Prediction {
  double fit = 0.0;
  double se_fit = 0.0;                            // standard error of the mean response
  double confidence_low = 0.0, confidence_high = 0.0;  // interval of the mean response
  double prediction_low = 0.0, prediction_high = 0.0;  // interval of a new observation
};

// The fitted response at the regressor values `x0` (one per regressor, no intercept entry), with
// intervals at the fit's confidence level.
Prediction PredictResponse(const RegressionFit& fit, const Eigen::Ref<const Eigen::VectorXd>& x0);

}  // namespace vodoe::estimation
