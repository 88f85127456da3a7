// The model matrix of a factorial linear model: an intercept column, then for every term the
// columns of its coding, built once per design and shared by every response analysed on it.
//
// Qualitative factors use effect (sum-to-zero, "sigma-restricted") coding, as R's contr.sum and
// MATLAB's anovan do: a factor of L levels gives L-1 columns, column j is +1 at level j, -1 at
// the last level, 0 elsewhere. Covariates enter as one column of their values (natural units,
// not centred, as R's lm does). An interaction's columns are the row-wise products of the
// columns of its factors (first factor varying slowest).
//
//   DesignMatrix dm = BuildDesignMatrix(data, ModelTerms::TwoWay(data.Factors()));
//   dm.matrix.middleCols(dm.term_start[2], dm.term_columns[2]);   // the columns of term 2
#pragma once

#include <vector>

#include <Eigen/Core>

#include "estimation/linear_model/factorial_data.h"
#include "estimation/linear_model/model_terms.h"

namespace vodoe::estimation {

struct DesignMatrix {
  Eigen::MatrixXd matrix;                  // rows = runs; column 0 = intercept (when asked)
  bool intercept = true;
  std::vector<Eigen::Index> term_start;    // first column of each term
  std::vector<Eigen::Index> term_columns;  // number of columns (= degrees of freedom) of each term
};

// The coded columns of one factor (L-1 effect columns, or the covariate's values).
// Throws std::invalid_argument when a categorical factor has fewer than two levels.
Eigen::MatrixXd CodeFactor(const FactorColumn& factor);

// Builds the model matrix. Throws std::invalid_argument when a term uses a factor that is not in
// the table, or a factor of the model has only one level (naming it).
DesignMatrix BuildDesignMatrix(const FactorialData& data, const ModelTerms& terms, bool intercept = true);

}  // namespace vodoe::estimation
