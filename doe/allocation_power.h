// Analytic power of the campaign F tests of a general factorial (factors of two or more levels)
// with any per-cell replicate counts (unequal allocation, fractions as cells with no runs),
// unequal cell variances and cell means the ANOVA model does not fit (lack of fit in the error
// term) — the screening step of the design search (doe/design_search.h).
//
//   AllocationInput in{.levels = cells, .counts = {2, 2, 7, 7, …}, .terms = ModelTerms::TwoWay(4),
//                      .means = m, .variances = s2, .pilot_counts = n0, .alpha = 0.05};
//   std::vector<TermPowerApprox> p = AllocationPower(in);   // one per term
//
// Model. Runs y = μ + e, e ~ N(0, Σ), Σ = diag(σ²_c(i)) (the cell of run i); the OLS ANOVA with
// contr.sum columns (a k-level factor has k − 1: column j is +1 at level j, −1 at level 0; a term's
// columns are the products of its factors', df_t = Π(k_f − 1); two levels: the ±1 sign), Type III:
// the sum of squares of term t is the Wald form Q_t = b_t' G_tt⁻¹ b_t = y' A_t y, A_t = W W' of
// rank df_t, W = X G_{·t} L⁻ᵀ with G_tt = L L' (C the cells' coded rows, G = (C' N C)⁻¹,
// N = diag(n_c), so W'W = I), and SS_E = y'(I − H)y, H = X G X'. A_t and H depend on the runs only
// through their cells, so every moment below is a sum over cells.
//
// Approximation (state it, the Monte Carlo checks it: tests/doe/allocation_power_test.cc).
// Numerator: Q_t = ||z||², z = W'y ~ N(m, M), m = W'μ, M = W'ΣW (df_t × df_t), so
// E Q_t = tr M + m'm = tr(A_tΣ) + μ'A_tμ and Var Q_t = 2 tr M² + 4 m'Mm (the moments of a
// quadratic form in normal variables; Imhof 1961).
// One df: Q_t = g₁ χ'²(1, λ₁) exactly, g₁ = M, λ₁ = m²/g₁. More: Q_t ≈ g₁ χ'²(ν₁, λ₁) with both
// moments matched (Patnaik 1949) and the mean split into its central and noncentral parts,
// g₁ν₁ = tr M, g₁λ₁ = m'm, g₁ = (tr M² + 2 m'Mm)/(tr M + 2 m'm); on equal variances M = σ²I and this
// is g₁ = σ², ν₁ = df_t, λ₁ = m'm/σ² exactly. Denominator (Satterthwaite 1946; Box 1954, Theorem
// 3.1): SS_E ≈ g₂ χ'²(ν₂, λ₂) with the two first central moments matched, g₂ = tr((A_EΣ)²)/tr(A_EΣ),
// ν₂ = tr(A_EΣ)²/tr((A_EΣ)²), and the lack of fit λ₂ = μ'A_Eμ / g₂ (the doubly noncentral F; on
// equal variances ν₂ = df_E, g₂ = σ², λ₂ = SS_E(μ)/σ²). Numerator and denominator are taken
// independent (exact when Σ is constant). The test rejects when (Q_t/df_t)/(SS_E/df_E) >
// F_{1−α}(df_t, df_E), so
//   power = Σ_j Pois(j; λ₂/2) · P(F'(ν₁, ν₂ + 2j, λ₁) > c (ν₂ + 2j)/ν₂),   c = F_{1−α} df_t tr(A_EΣ) / (df_E tr M)
// (the Poisson mixture of the doubly noncentral F; Johnson, Kotz & Balakrishnan, Continuous
// Univariate Distributions vol. 2, §30.7). With equal variances and no lack of fit this is the
// noncentral-F power of doe/power_study.h exactly.
//
// Pilot means. The means and variances are estimates from `pilot_counts` flights per cell; the
// bias of a quadratic form m̂'B m̂ of the estimated means, tr(B Cov(m̂)) with
// Cov(m̂) = Σ_c n_c² (σ²_c / n⁰_c) w_c w_c', is removed from m'm (B = I), m'Mm (B = M) and μ'A_Eμ
// (each floored at 0), as the power study does.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimation/linear_model/model_terms.h"

namespace vodoe::doe {

struct AllocationInput {
  std::vector<std::vector<int>> levels;  // per cell: the level index (0, 1, …) of every factor
  std::vector<int> counts;               // runs per cell; 0: the cell is not in the design
  estimation::ModelTerms terms;          // the ANOVA model
  std::vector<double> means;             // per cell: mean of the response
  std::vector<double> variances;         // per cell: within-cell variance (> 0)
  std::vector<int> pilot_counts;         // per cell: flights the means and variances come from; 0: exact values
  double alpha = 0.05;
};

struct TermPowerApprox {
  double power = 0.0;            // NaN when the term cannot be tested (see `note`)
  double lambda = 0.0;           // λ₁, numerator noncentrality
  double df = 1.0;               // df_t of the term (Π of its factors' levels − 1)
  double effective_df = 1.0;     // ν₁ of the numerator's moment match (df_t on equal variances)
  double lambda_error = 0.0;     // λ₂, the lack of fit in the error term
  double error_df = 0.0;         // df_E = N − p of the OLS fit
  double effective_error_df = 0.0;  // ν₂ (Satterthwaite)
  std::string note;
};

// Per factor, its number of levels in `levels` (the largest index + 1, at least 2).
std::vector<int> FactorLevelCounts(const std::vector<std::vector<int>>& levels);

// Where a term's columns are in CodedCellRows: `df` columns from `first` (the intercept is column 0).
struct TermColumns {
  Eigen::Index first = 1;
  Eigen::Index df = 1;
};
std::vector<TermColumns> CodedTermColumns(const std::vector<std::vector<int>>& levels, const estimation::ModelTerms& terms);

// The cells' rows of the contr.sum model matrix: intercept, then each term's columns (the
// products of its factors' columns; two-level factors: one column per term, the product of its
// factors' signs, level 0 → −1, level 1 → +1).
Eigen::MatrixXd CodedCellRows(const std::vector<std::vector<int>>& levels, const estimation::ModelTerms& terms);

// Whether the model's columns are estimable on the cells with runs and leave ≥ 1 error df.
bool AllocationEstimable(const std::vector<std::vector<int>>& levels, const std::vector<int>& counts,
                         const estimation::ModelTerms& terms);

// One result per term of `in.terms`. Throws std::invalid_argument when the sizes disagree, a
// level index is negative, or a term has a factor index beyond the cells' levels.
std::vector<TermPowerApprox> AllocationPower(const AllocationInput& in);

// P(F''(df1, df2, λ1, λ2) > critical) of the doubly noncentral F (real df), as the Poisson
// mixture over the denominator's noncentrality; λ2 = 0 gives the noncentral F.
double DoublyNoncentralFUpperTail(double critical, double df1, double df2, double lambda1, double lambda2);

}  // namespace vodoe::doe
