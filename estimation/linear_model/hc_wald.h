// The heteroscedasticity-consistent Wald statistic of every Type III term of a factorial linear
// model: the test of "the term's coefficients are 0" that does not assume one error variance in
// every cell — a fitted noise term whose flight-to-flight spread follows the flight duration
// (20× between the thesis' cells) breaks the pooled MS_E of the F test.
//
// Model: y = X β + e, E e = 0, Var(e_i) = σ_i² unknown, X the effect-coded model matrix
// (design_matrix.h, contr.sum: the Type III hypothesis of term t is β_t = 0, as in anova.h).
// With β̂ = (X'X)⁻¹X'y, û = y − Xβ̂ and h_i the leverages (diagonal of X(X'X)⁻¹X'), the sandwich
//   V_HC = (X'X)⁻¹ X' diag(ω_i) X (X'X)⁻¹,
//   HC2: ω_i = û_i² / (1 − h_i)      (Bell & McCaffrey 2002, Survey Methodology 28(2):169,
//                                      unbiased under homoscedasticity),
//   HC3: ω_i = û_i² / (1 − h_i)²     (MacKinnon & White 1985, J. Econometrics 29:305, the
//                                      jackknife form; Long & Ervin 2000 recommend it for n < 250),
// and for term t with R_t selecting its df_t coefficients
//   W_t = (R_t β̂)' (R_t V_HC R_tᵀ)⁻¹ (R_t β̂)                       (the Wald form of the Type III test).
// W_t is referred to χ²(df_t) asymptotically; with few error df that reference is liberal, so
// estimation/linear_model/wild_bootstrap_anova.h refers it to a wild bootstrap instead.
//
// Leverage 1: a run with h_i = 1 (to 1e-10; the only run of a cell a saturated model fits) has
// û_i = 0 whatever y_i, so its variance cannot be estimated from it and HC2/HC3 would divide 0 by 0.
// Such a run contributes ω_i = 0 (its coefficient contrasts then have no estimated variance from
// it); a term whose R V_HC Rᵀ is then singular (an eigenvalue below 1e-12 of its largest, or all 0)
// has W = NaN: it cannot be tested this way. statsmodels gives inf/NaN there, sandwich::vcovHC NaN.
//
//   HcWald wald(model.Design(), HcType::kHC3);
//   std::vector<double> w = wald.Statistics(y);        // W_t per term, model order
//
// Immutable after construction: share one across threads.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimation/linear_model/design_matrix.h"

namespace vodoe::estimation {

// The ω_i of the sandwich's middle ("meat").
enum class HcType { kHC2 = 2, kHC3 = 3 };
std::string HcTypeName(HcType type);   // "hc2" | "hc3"

// A run with leverage above 1 − this is treated as leverage 1 (see the header comment).
inline constexpr double kLeverageOneTolerance = 1e-10;

class HcWald {
 public:
  // Throws std::invalid_argument when the design leaves no error degrees of freedom or its columns
  // are not of full rank.
  HcWald(const DesignMatrix& design, HcType type);

  // W_t of every term for y (one finite value per run; throws std::invalid_argument otherwise).
  std::vector<double> Statistics(const Eigen::Ref<const Eigen::VectorXd>& y) const;

  // W_t of term t for every column of e (runs × B), NaN where R V_HC Rᵀ is singular. The batch
  // form of the wild bootstrap: when y* = X̃β̃ + e* with X̃β̃ in the span of the other terms, W_t(y*)
  // = W_t(e*), so a draw costs the residuals M e* and one df_t × df_t solve.
  Eigen::VectorXd TermStatistics(std::size_t term, const Eigen::Ref<const Eigen::MatrixXd>& e) const;

  const Eigen::VectorXd& Leverages() const { return leverage_; }
  // (X'X)⁻¹X': row j gives coefficient j of y.
  const Eigen::MatrixXd& CoefficientMap() const { return coefficient_map_; }
  const DesignMatrix& Design() const { return design_; }
  HcType Type() const { return type_; }

 private:
  DesignMatrix design_;
  HcType type_;
  Eigen::MatrixXd coefficient_map_;   // p × n
  Eigen::MatrixXd basis_;             // n × p: orthonormal basis of X's columns
  Eigen::VectorXd leverage_;          // h_i
  Eigen::VectorXd meat_scale_;        // 1/(1 − h_i) (HC2) or its square (HC3); 0 at leverage 1
};

}  // namespace vodoe::estimation
