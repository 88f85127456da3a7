// N-way analysis of variance of factorial data with Type I, II or III sums of squares, built
// once per design and reused for any number of responses (a campaign's 16 responses, or
// millions of Monte Carlo replicates of one design).
//
// Model: y = X b + e with X the effect-coded model matrix (design_matrix.h). The sum of squares
// of a term t is the reduction in residual sum of squares when t's columns are added to a
// reference model A (thesis sections 2.2, 2.3: SS_t, df_t, MS_t = SS_t/df_t, F = MS_t/MS_E):
//   Type I   (sequential): A = intercept and the terms listed before t;
//   Type II  (hierarchical): A = intercept and every term that does not contain t;
//   Type III (marginal, "constrained" as MATLAB anovan and R car::Anova(type=3) with contr.sum
//            print it; the thesis' tables): A = intercept and every other term.
// One QR of X = Q R is done at construction, with a small matrix W_t per term such that
// SS_t = ||W_t Q' y||² (Type I: t's coordinates of Q'y; Type III: the Wald form b_t' V_tt^-1 b_t
// as a projection; Type II: the basis of (I - P_A) X_t in Q's coordinates). A response then
// costs three small matrix products.
// p = P(F(df_t, df_E) > F) from Boost.Math's fisher_f (the complement, so small p keep digits).
//
//   AnovaModel model(data, ModelTerms::TwoWay(4), {.type = SumOfSquares::kTypeIII});
//   AnovaTable table = model.Analyze(y);            // y: one value per run
//   AnovaBatch batch;  model.AnalyzeMany(Y, batch);  // Y: one column per response, no allocation
//                                                   // after the first call of the same size
//
// An AnovaModel is immutable after construction: share one across threads, give each thread its
// own AnovaBatch.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimation/linear_model/design_matrix.h"
#include "estimation/linear_model/factorial_data.h"
#include "estimation/linear_model/model_terms.h"

namespace vodoe::estimation {

enum class SumOfSquares { kTypeI = 1, kTypeII = 2, kTypeIII = 3 };

struct AnovaOptions {
  // Which sums of squares to report. Type III is the thesis' (and anovan's default); Type I
  // depends on the order of the terms; all three agree on balanced designs.
  SumOfSquares type = SumOfSquares::kTypeIII;
  // A term is inestimable when one of its columns, made orthogonal to the columns before it, keeps
  // less than rank_tolerance of its norm (|R_ii| of the QR). 1e-9 flags empty cells and exact
  // aliasing, not mere imbalance. Change only for covariates with a huge dynamic range.
  double rank_tolerance = 1e-9;
};

// One line of an ANOVA table.
struct AnovaRow {
  std::string name;
  double ss = 0.0;   // sum of squares
  double df = 0.0;   // degrees of freedom
  double ms = 0.0;   // mean square = ss / df
  double f = 0.0;    // F statistic = ms / ms_error (sources only)
  double p = 1.0;    // P(F > f) (sources only)
};

struct AnovaTable {
  std::vector<AnovaRow> sources;  // one row per term, in model order
  AnovaRow error;                 // residual: ss, df, ms
  AnovaRow total;                 // corrected total: ss, df
  Eigen::VectorXd residuals;      // y - fitted, one per run
  Eigen::VectorXd fitted;
  // Index of the source called `name` (e.g. "A*B"); throws naming the sources that exist.
  std::size_t IndexOf(const std::string& name) const;
};

// Results for many responses at once (columns = responses); rows of ss/f/p = terms.
struct AnovaBatch {
  Eigen::MatrixXd ss, f, p;
  Eigen::RowVectorXd error_ss, total_ss;
  // Workspace, reused between calls.
  Eigen::MatrixXd centred, projections, coefficients;
};

class AnovaModel {
 public:
  // Builds the model matrix and the projections of every term. Throws std::invalid_argument
  // naming the term when a term cannot be estimated (empty cells or aliasing), naming the factor
  // when it has a single level, and when the model leaves no error degrees of freedom.
  AnovaModel(const FactorialData& data, const ModelTerms& terms, AnovaOptions options = {});

  // The table for one response. Throws std::invalid_argument naming the run (1-based row) of a
  // NaN or infinite value, or when the length differs from the number of runs.
  AnovaTable Analyze(const Eigen::Ref<const Eigen::VectorXd>& y) const;
  // Sums of squares, F and p for every column of `y`; `p_values = false` skips the F
  // distribution (the costly part) and leaves `batch.p` untouched. Same errors as Analyze.
  void AnalyzeMany(const Eigen::Ref<const Eigen::MatrixXd>& y, AnovaBatch& batch, bool p_values = true) const;

  const std::vector<std::string>& TermNames() const { return names_; }
  const Eigen::VectorXd& TermDf() const { return term_df_; }
  double ErrorDf() const { return error_df_; }
  Eigen::Index Runs() const { return design_.matrix.rows(); }
  const DesignMatrix& Design() const { return design_; }
  const ModelTerms& Terms() const { return terms_; }
  SumOfSquares Type() const { return options_.type; }

 private:
  void CheckResponse(const Eigen::Ref<const Eigen::MatrixXd>& y) const;
  AnovaOptions options_;
  ModelTerms terms_;
  DesignMatrix design_;
  std::vector<std::string> names_;
  Eigen::VectorXd term_df_;
  Eigen::MatrixXd term_bases_;   // Σdf_t × p: the stacked W_t
  Eigen::MatrixXd model_basis_;  // n × p: orthonormal basis of the whole model
  double error_df_ = 0.0;
};

// P(F(df1, df2) > f), with f = +inf giving 0 and NaN giving NaN.
double FUpperTail(double f, double df1, double df2);

}  // namespace vodoe::estimation
