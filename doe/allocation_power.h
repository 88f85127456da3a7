// Analytic power of the campaign F tests of a two-level factorial with any per-cell replicate
// counts (unequal allocation, fractions as cells with no runs), unequal cell variances and cell
// means the ANOVA model does not fit (lack of fit in the error term) — the screening step of the
// design search (doe/design_search.h).
//
//   AllocationInput in{.levels = cells, .counts = {2, 2, 7, 7, …}, .terms = ModelTerms::TwoWay(4),
//                      .means = m, .variances = s2, .pilot_counts = n0, .alpha = 0.05};
//   std::vector<TermPowerApprox> p = AllocationPower(in);   // one per term
//
// Model. Runs y = μ + e, e ~ N(0, Σ), Σ = diag(σ²_c(i)) (the cell of run i); the OLS ANOVA with
// ±1 (contr.sum) columns of the terms, Type III: for a one-df term t the sum of squares is the
// quadratic form Q_t = y' A_t y with A_t = w w', w_i = (C G)_{c(i),t} / √G_tt (C the cells' coded
// rows, G = (C' N C)⁻¹, N = diag(n_c)), and SS_E = y'(I − H)y, H = X G X'. A_t and H depend on
// the runs only through their cells, so every moment below is a sum over cells.
//
// Approximation (state it, the Monte Carlo checks it: tests/doe/allocation_power_test.cc).
// Numerator: Q_t = g₁ χ'²(1, λ₁) exactly for a one-df term, g₁ = w'Σw = Σ_c n_c a_c² σ²_c,
// λ₁ = (w'μ)²/g₁. Denominator (Satterthwaite 1946; Box 1954, Theorem 3.1): SS_E ≈ g₂ χ'²(ν₂, λ₂)
// with the two first central moments matched, g₂ = tr((A_EΣ)²)/tr(A_EΣ), ν₂ = tr(A_EΣ)²/tr((A_EΣ)²),
// and the lack of fit λ₂ = μ'A_Eμ / g₂ (the doubly noncentral F; on equal variances ν₂ = df_E,
// g₂ = σ², λ₂ = SS_E(μ)/σ²). Numerator and denominator are taken independent (exact when Σ is
// constant). The test rejects when Q_t/(SS_E/df_E) > F_{1−α}(1, df_E), so
//   power = Σ_j Pois(j; λ₂/2) · P(F'(1, ν₂ + 2j, λ₁) > c (ν₂ + 2j)/ν₂),   c = F_{1−α} tr(A_EΣ) / (df_E g₁)
// (the Poisson mixture of the doubly noncentral F; Johnson, Kotz & Balakrishnan, Continuous
// Univariate Distributions vol. 2, §30.7). With equal variances and no lack of fit this is the
// noncentral-F power of doe/power_study.h exactly.
//
// Pilot means. The means and variances are estimates from `pilot_counts` flights per cell; the
// bias of a quadratic form of estimated means, Σ_c (σ²_c / n⁰_c) · (the form's weight on cell c),
// is removed from w'μ squared and from μ'A_Eμ (floored at 0), as the power study does.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimation/linear_model/model_terms.h"

namespace vodoe::doe {

struct AllocationInput {
  std::vector<std::vector<int>> levels;  // per cell: the level (0 or 1) of every factor
  std::vector<int> counts;               // runs per cell; 0: the cell is not in the design
  estimation::ModelTerms terms;          // the ANOVA model (every term one df: two-level factors)
  std::vector<double> means;             // per cell: mean of the response
  std::vector<double> variances;         // per cell: within-cell variance (> 0)
  std::vector<int> pilot_counts;         // per cell: flights the means and variances come from; 0: exact values
  double alpha = 0.05;
};

struct TermPowerApprox {
  double power = 0.0;            // NaN when the term cannot be tested (see `note`)
  double lambda = 0.0;           // λ₁, numerator noncentrality
  double lambda_error = 0.0;     // λ₂, the lack of fit in the error term
  double error_df = 0.0;         // df_E = N − p of the OLS fit
  double effective_error_df = 0.0;  // ν₂ (Satterthwaite)
  std::string note;
};

// The cells' rows of the ±1 (contr.sum) model matrix: intercept, then one column per term (the
// product of its factors' signs, level 0 → −1, level 1 → +1).
Eigen::MatrixXd CodedCellRows(const std::vector<std::vector<int>>& levels, const estimation::ModelTerms& terms);

// Whether the model's columns are estimable on the cells with runs and leave ≥ 1 error df.
bool AllocationEstimable(const std::vector<std::vector<int>>& levels, const std::vector<int>& counts,
                         const estimation::ModelTerms& terms);

// One result per term of `in.terms`. Throws std::invalid_argument when the sizes disagree, a
// factor has other than two levels, or a term has a factor index beyond the cells' levels.
std::vector<TermPowerApprox> AllocationPower(const AllocationInput& in);

// P(F''(df1, df2, λ1, λ2) > critical) of the doubly noncentral F (real df), as the Poisson
// mixture over the denominator's noncentrality; λ2 = 0 gives the noncentral F.
double DoublyNoncentralFUpperTail(double critical, double df1, double df2, double lambda1, double lambda2);

}  // namespace vodoe::doe
