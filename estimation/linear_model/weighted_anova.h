// The Type III ANOVA of a weighted least-squares fit: every source's F test when each run's
// response has its own known relative precision — a fitted noise coefficient whose standard
// error the Allan fit gives (estimation/allan/noise_fit.h), so that a flight whose N is well
// determined counts more than one whose N is barely above the noise.
//
// Model: y = X b + e, Var(e_i) = σ² / w_i (w_i > 0 known up to the common σ²). With W = diag(w),
// the generalised least-squares estimate and its covariance (Draper & Smith, Applied Regression
// Analysis, 3rd ed., 1998, §9.2, eqs. 9.2.5–9.2.7):
//   b̂ = (X' W X)⁻¹ X' W y,   Cov(b̂) = σ² (X' W X)⁻¹,   σ̂² = Σ w_i (y_i − x_i' b̂)² / (n − p).
// The Type III (Wald) sum of squares of term t, SS_t = b̂_t' [(X'WX)⁻¹]_tt⁻¹ b̂_t, and
// F_t = SS_t / df_t / σ̂² against F(df_t, n − p): the OLS ANOVA of √w ∘ y on √w ∘ X, computed with
// one QR of √W X = Q R (SS_t = ||Q_G' (R b̂)||² with G = rows t of R⁻¹, as estimation/linear_model/
// anova.h does unweighted). With every w_i equal it is the ordinary Type III ANOVA.
//
//   WeightedAnova a = WeightedTypeIII(model.Design(), y, w);   // a.f[t], a.p[t], a.ss[t]
#pragma once

#include <vector>

#include <Eigen/Core>

#include "estimation/linear_model/design_matrix.h"

namespace vodoe::estimation {

struct WeightedAnova {
  std::vector<double> ss, f, p;   // per term, model order (weighted sums of squares)
  double error_ss = 0.0;          // Σ w_i e_i²
  double error_df = 0.0;          // n − p
};

// Throws std::invalid_argument when the sizes differ, a value or weight is not finite, a weight
// is not positive (naming the 1-based run), or no error degrees of freedom are left.
WeightedAnova WeightedTypeIII(const DesignMatrix& design, const Eigen::VectorXd& y, const Eigen::VectorXd& weights);

}  // namespace vodoe::estimation
