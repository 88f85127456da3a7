// PO-MOESP (Verhaegen 1994), thesis eq. 3.25-3.30: MOESP with the past inputs and past outputs
// Z = [U_{0,s,j}; Y_{0,s,j}] as instrumental variables for the future data
// [U_{s,s,j}; Y_{s,s,j}], consistent under process and measurement noise for open-loop data.
//
// The stacked data [U_f; Z; Y_f] are factored as in eq. 3.28 and the column space of Gamma_s is
// read from the SVD of the weighted projection: R32 R22^T = Y_f Pi Z^T (eq. 3.29, the thesis'
// form) or R32 alone (Verhaegen 1994 and SLICOT IB01ND, the default of SubspaceOptions); the two
// share their range in the limit (eq. 3.30) but their singular values differ.
//
//   ColumnSpaceEstimate cs = PoMoespColumnSpace(u, y, 10, PoMoespWeighting::kInstrumentProduct, {});
#pragma once

#include <Eigen/Core>

#include "estimation/subspace/column_space.h"
#include "estimation/subspace/data_rq.h"

namespace vodoe::estimation {

enum class PoMoespWeighting {
  kInstrumentProduct,  // SVD of R32 R22^T, eq. 3.29 (thesis)
  kR32,                // SVD of R32 (Verhaegen 1994, SLICOT IB01AD/IB01ND with METH = 'M')
};

// u: N x m, y: N x l; s block rows for the past and s for the future, j = N - 2s + 1 columns.
// Throws std::invalid_argument when N < 2 s (m + l + 1) - 1 (SLICOT IB01AD's bound).
ColumnSpaceEstimate PoMoespColumnSpace(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y, Eigen::Index block_rows,
                                       PoMoespWeighting weighting, const DataRqOptions& rq_options);

// The fewest samples PO-MOESP accepts.
Eigen::Index PoMoespMinimumSamples(Eigen::Index block_rows, Eigen::Index m, Eigen::Index l);

// The state sequence x(s), ..., x(s+j-1) (n x j) in the basis of `gamma` (s*l x n, the extended
// observability matrix [C; CA; ...; CA^{s-1}] of the identified model): Gamma^+ times the oblique
// projection of Y_f onto Z along U_f, R32 R22^+ Z (the non-steady Kalman state of a filter with
// s samples of memory, van Overschee & De Moor 1996, Theorem 2). `cs` must come from
// PoMoespColumnSpace on the same data. Used for the stochastic part (innovation_model.h).
Eigen::MatrixXd PoMoespStateSequence(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y,
                                     const ColumnSpaceEstimate& cs, const Eigen::MatrixXd& gamma);

}  // namespace vodoe::estimation
