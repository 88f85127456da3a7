// The estimate of the extended observability matrix's column space that MOESP and PO-MOESP
// produce (thesis eq. 3.12-3.14 and 3.30): the left singular vectors and singular values of the
// projected data. Shared by moesp.h and po_moesp.h; the order is chosen from the singular values.
#pragma once

#include <Eigen/Core>

#include "estimation/subspace/data_rq.h"

namespace vodoe::estimation {

struct ColumnSpaceEstimate {
  Eigen::MatrixXd left_vectors;     // (s*l) x (s*l): U of the SVD, columns by decreasing singular value
  Eigen::VectorXd singular_values;  // s*l values, decreasing
  DataRq rq;                        // the factor they came from (PO-MOESP reuses it for the states)
  Eigen::Index block_rows = 0;      // s
  Eigen::Index columns = 0;         // j, the number of columns of the block-Hankel matrices

  // Gamma_s estimate of order n: the first n left singular vectors (eq. 3.14).
  Eigen::MatrixXd Observability(Eigen::Index n) const { return left_vectors.leftCols(n); }
};

}  // namespace vodoe::estimation
