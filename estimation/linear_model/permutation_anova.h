// A permutation test of every source of a Type III ANOVA: the p-value of each term's F statistic
// from its distribution under permutations of the reduced model's residuals (Freedman & Lane
// 1983), for responses whose errors are not normal — a fitted noise term piled up at its bound 0,
// skewed, with a few large values — where the F distribution's tail is not the statistic's.
//
// Method (Freedman & Lane, "A nonstochastic interpretation of reported significance levels",
// J. Bus. Econ. Stat. 1(4), 1983; Anderson & Legendre, J. Stat. Comput. Simul. 62, 1999, §2.3;
// Winkler et al., NeuroImage 92, 2014, Table 2). For term t with reduced model A_t = every other
// term and the intercept (the Type III reference):
//   1. fit A_t to y: ŷ_t = P_A y, residuals e_t = (I − P_A) y;
//   2. for permutation π_b: y*_b = ŷ_t + π_b e_t and F*_b = F_t(y*_b) on the full model;
//   3. p_t = (1 + #{b : F*_b ≥ F_t(y)}) / (1 + B)   (Phipson & Smyth 2010: never 0, exact size).
// Freedman–Lane rather than ter Braak (who permutes the full model's residuals): both are
// asymptotically exact, but in the comparisons above Freedman–Lane holds its size best in small
// designs with correlated nuisance terms, and under the null y*_b keeps the data's own nuisance
// effects, so the permuted statistics are draws of the null distribution of F_t itself.
// Because ŷ_t lies in the span of A_t, the Type III SS of t and the error SS of y*_b are those of
// π_b e_t alone, so each permutation costs one projection of a permuted residual vector.
// Restricted permutations: the caller gives permutations that only exchange runs within a
// stratum (a block, doe/permutation_draws.h) — exchangeability holds there, not across strata.
// Heteroscedastic cells break exchangeability too; the type-I error of this test on the thesis'
// cell-centred data is measured, not assumed (bench/RESULTS.md).
//
//   PermutationAnova test(model);                          // model: Type III
//   Eigen::MatrixXi perms = ...;                           // runs × B, each column a permutation
//   PermutationResult r = test.Test(y, perms);             // r.p[t], r.f[t]
//
// Immutable after construction: share one across threads.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "estimation/linear_model/anova.h"

namespace vodoe::estimation {

struct PermutationResult {
  std::vector<double> f;      // the observed Type III F of each term (model order)
  std::vector<double> p;      // (1 + #{F* ≥ F}) / (1 + B)
  int permutations = 0;       // B
};

class PermutationAnova {
 public:
  // Throws std::invalid_argument when the model's sums of squares are not Type III (the reduced
  // models of Types I and II are other models; this test is the Type III one).
  explicit PermutationAnova(const AnovaModel& model);

  // Throws std::invalid_argument when y or a permutation column does not have one entry per
  // run, a column is not a permutation of 0 … runs−1, or y is not finite (as AnovaModel).
  PermutationResult Test(const Eigen::Ref<const Eigen::VectorXd>& y, const Eigen::MatrixXi& permutations) const;

  const AnovaModel& Model() const { return model_; }

 private:
  AnovaModel model_;
  std::vector<Eigen::MatrixXd> reduced_basis_;  // per term: orthonormal basis of A_t (runs × (p − df_t))
};

}  // namespace vodoe::estimation
