// MOESP (Verhaegen & Dewilde 1992), the deterministic subspace step of thesis eq. 3.6-3.14:
// the RQ factorisation of [U_{0,s,j}; Y_{0,s,j}] (eq. 3.8) and the SVD of R22 = Gamma_s X Q2^T
// (eq. 3.10, 3.14), whose leading left singular vectors span range(Gamma_s) (eq. 3.12).
//
// Exact on noise-free data; under coloured (or any non-white) noise its estimate is biased,
// which PO-MOESP (po_moesp.h) removes with instrumental variables.
//
//   ColumnSpaceEstimate cs = MoespColumnSpace(u, y, /*block_rows=*/10, {});
//   Eigen::MatrixXd gamma = cs.Observability(3);
#pragma once

#include <Eigen/Core>

#include "estimation/subspace/column_space.h"
#include "estimation/subspace/data_rq.h"

namespace vodoe::estimation {

// u: N x m inputs, y: N x l outputs, one row per sample; s block rows (s > the order).
// Uses j = N - s + 1 columns. Throws std::invalid_argument when N < s (m + l + 1) - 1 (the
// data matrix would have fewer columns than rows).
ColumnSpaceEstimate MoespColumnSpace(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y, Eigen::Index block_rows,
                                     const DataRqOptions& rq_options);

// The fewest samples MOESP accepts with s block rows, m inputs and l outputs.
Eigen::Index MoespMinimumSamples(Eigen::Index block_rows, Eigen::Index m, Eigen::Index l);

}  // namespace vodoe::estimation
