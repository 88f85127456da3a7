// The wild restricted bootstrap (WRE) of the heteroscedasticity-consistent Wald test of every
// Type III source: a small-sample test of each ANOVA term that neither pools one error variance
// (the F test) nor exchanges residuals between cells of different spread (the permutation test).
//
// Method (Davidson & Flachaire, "The wild bootstrap, tamed at last", J. Econometrics 146:162, 2008;
// Davidson & MacKinnon, "Wild bootstrap tests for IV regression", J. Bus. Econ. Stat. 28:128, 2010).
// For term t, with W_t the HC2 or HC3 Wald statistic (hc_wald.h) and X̃_t the model without t
// (intercept and every other term, the Type III reference):
//   1. restricted fit: β̃ from y on X̃_t, ũ = y − X̃_tβ̃, h̃_i the leverages of X̃_t;
//   2. for draw b: y*_b = X̃_tβ̃ + f(ũ_i) v*_ib with f(ũ_i) = ũ_i / √(1 − h̃_i) (the leverage-rescaled
//      restricted residual: E f(ũ_i)² = σ_i² when the errors are homoscedastic) and v* i.i.d.
//      with mean 0 and variance 1 — Rademacher ±1 (Davidson & Flachaire's recommendation) or Webb's
//      six-point distribution (Webb, Queen's Economics Department WP 1315, 2013: ±√(1/2), ±1, ±√(3/2),
//      more distinct draws for tiny n) — given by the caller;
//   3. W*_tb = W_t(y*_b) with the same HC form, and p_t = (1 + #{b : W*_tb ≥ W_t}) / (1 + B).
// Why restricted residuals: the bootstrap data then satisfy the null, so W* has the null
// distribution's shape even when the term has an effect (Davidson & MacKinnon, Econometric Theory 15:361, 1999); Davidson &
// Flachaire find WRE with Rademacher the most accurate of the wild variants in designs with
// high-leverage points. Because X̃_tβ̃ lies in the span of the other terms, W_t(y*_b) = W_t(f ∘ v*_b):
// a draw costs the residual projection of one vector (HcWald::TermStatistics).
// A restricted run with h̃_i = 1 (to 1e-10) has ũ_i = 0 and f = 0: it is never perturbed.
// A draw whose W* is not defined (all of its HC weights 0) counts as W* ≥ W: p stays valid.
//
//   WildBootstrapAnova test(model.Design(), HcType::kHC3);
//   WildBootstrapResult r = test.Test(y, [&](std::size_t t) { return multipliers_of_term(t); });
//   r.w[t], r.p[t]
//
// Immutable after construction: share one across threads.
#pragma once

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "estimation/linear_model/design_matrix.h"
#include "estimation/linear_model/hc_wald.h"

namespace vodoe::estimation {

struct WildBootstrapResult {
  std::vector<double> w;      // the observed Wald statistic of each term (model order), NaN if singular
  std::vector<double> p;      // (1 + #{W* ≥ W}) / (1 + B), NaN where W is NaN
  std::vector<int> undefined_draws;  // per term: draws whose W* was not defined (counted as ≥ W)
};

class WildBootstrapAnova {
 public:
  // Throws std::invalid_argument as HcWald.
  WildBootstrapAnova(const DesignMatrix& design, HcType type);

  // multipliers(t): runs × B matrix of the v* of term t's draws (the same B for every term).
  // Throws std::invalid_argument when y or a multiplier matrix does not have one row per run, or y
  // is not finite.
  WildBootstrapResult Test(const Eigen::Ref<const Eigen::VectorXd>& y,
                           const std::function<Eigen::MatrixXd(std::size_t term)>& multipliers) const;

  // The restricted fit of term t: ũ and h̃ (step 1), for the peer check against numpy.
  Eigen::VectorXd RestrictedResiduals(std::size_t term, const Eigen::Ref<const Eigen::VectorXd>& y) const;
  const Eigen::VectorXd& RestrictedLeverages(std::size_t term) const { return restricted_leverage_.at(term); }

  const HcWald& Wald() const { return wald_; }

 private:
  HcWald wald_;
  std::vector<Eigen::MatrixXd> restricted_basis_;     // per term: orthonormal basis of X̃_t
  std::vector<Eigen::VectorXd> restricted_leverage_;  // per term: h̃_i
};

}  // namespace vodoe::estimation
