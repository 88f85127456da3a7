// The Type III reduced models of a factorial linear model as orthonormal bases — for each term t,
// the span of every other term and the intercept — and the residual of a response on one of them:
// the restricted fit that the Freedman–Lane permutation test (permutation_anova.h) permutes and the
// wild restricted bootstrap (wild_bootstrap_anova.h) resamples.
//
//   std::vector<Eigen::MatrixXd> q = TypeIIIReducedBases(model.Design());   // q[t]: runs × (p − df_t)
//   Eigen::VectorXd e = ResidualOn(q[t], y);                                 // (I − P_A) y
#pragma once

#include <vector>

#include <Eigen/Core>

#include "estimation/linear_model/design_matrix.h"

namespace vodoe::estimation {

// Per term (model order), an orthonormal basis of the model matrix without the term's columns (by
// Householder QR).
std::vector<Eigen::MatrixXd> TypeIIIReducedBases(const DesignMatrix& design);

// y − Q(Q'y), projected out twice: the second pass removes the round-off of the first (values of
// 1e-4 with a large intercept would otherwise keep a part in the span of Q).
Eigen::VectorXd ResidualOn(const Eigen::MatrixXd& basis, const Eigen::Ref<const Eigen::VectorXd>& y);

}  // namespace vodoe::estimation
