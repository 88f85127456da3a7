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
#include "estimation/subspace/state_space.h"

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

// The state estimate in the basis of `gamma` (s*l x n, the extended observability matrix
// [C; CA; ...; CA^{s-1}] of the identified model) as a linear map of the past data:
// x(s+c) = T z(c), z(c) = [u(c); ...; u(c+s-1); y(c); ...; y(c+s-1)], T = Gamma^+ R32 R22^+ (n x s(m+l)):
// Gamma^+ times the oblique projection of Y_f onto Z along U_f, R32 R22^+ Z (the non-steady Kalman
// state of a filter with s samples of memory, van Overschee & De Moor 1996, Theorem 2). R22 is
// lower triangular: a triangular solve when its pivots are sound, the pseudo-inverse when it is
// (nearly) singular, as on noise-free data. `cs` must come from PoMoespColumnSpace.
Eigen::MatrixXd PoMoespStateMap(const ColumnSpaceEstimate& cs, Eigen::Index inputs, const Eigen::MatrixXd& gamma);

// The state sequence x(s), ..., x(s+j-1) (n x j) of PoMoespStateMap, evaluated on the data.
Eigen::MatrixXd PoMoespStateSequence(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y,
                                     const ColumnSpaceEstimate& cs, const Eigen::MatrixXd& gamma);

// The residuals of `model` on the PO-MOESP data, w(t) = x(t+1) - A x(t) - B u(t) and
// v(t) = y(t) - C x(t) - D u(t) for t = s .. s+j-1 with x = PoMoespStateMap's estimate, without a
// pass over the data: every term is a fixed combination F of rows of the stacked matrix
// H = [U_f; U_p; Y_p; Y_f] = L Q (eq. 3.28; x(t+1) uses z shifted by one sample, which H holds), so
// [w; v] = (F L) Q with Q Q^T = I and their sample covariance is (F L)(F L)^T / j — the route of
// SLICOT IB01PD (JOBCK = 'K'), O(p^2 (n + l)) instead of O(N). Returns G = F L, (n + l) x p,
// rows w then v. `cs` must come from PoMoespColumnSpace, `model` of order gamma.cols().
Eigen::MatrixXd PoMoespResidualFactor(const StateSpaceModel& model, const ColumnSpaceEstimate& cs,
                                      const Eigen::MatrixXd& state_map);

// Sum over t = s .. s+j-1 of |y(t)|^2, from the RQ factor (the norms of the rows Y_f's first block).
double PoMoespOutputEnergy(const ColumnSpaceEstimate& cs, Eigen::Index inputs, Eigen::Index outputs);

}  // namespace vodoe::estimation
