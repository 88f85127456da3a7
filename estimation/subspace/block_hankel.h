// Block-Hankel data matrices of a sampled signal (thesis eq. 3.4), in the transposed layout
// that the RQ factorisation of the stacked data works on.
//
// For a signal w(0..N-1) of d channels (the rows of `signal`), the block-Hankel matrix
// W_{t,i,j} of eq. 3.4 has i block rows and j columns; block row k holds w(t+k) ... w(t+k+j-1).
// TransposedBlockHankel returns W_{t,i,j}^T (j x i*d): column k*d + c is channel c shifted by k.
//
//   Eigen::MatrixXd Ut = TransposedBlockHankel(u, /*first=*/0, /*block_rows=*/10, u.rows() - 19);
#pragma once

#include <Eigen/Core>

namespace vodoe::estimation {

// W_{first, block_rows, columns}^T of eq. 3.4; throws std::invalid_argument when the window
// first + block_rows + columns - 1 runs past the end of `signal`.
Eigen::MatrixXd TransposedBlockHankel(const Eigen::MatrixXd& signal, Eigen::Index first,
                                      Eigen::Index block_rows, Eigen::Index columns);

// The lagged products T(p, q) = sum_{t=0}^{columns-1} w(t+p) w(t+q)^T for p, q < block_rows,
// returned as the (block_rows*d) x (block_rows*d) Gram matrix W W^T of the block-Hankel matrix
// W = W_{0, block_rows, columns}. Only the first block row is summed over the data; the others
// follow from the shift structure T(p+1, q+1) = T(p, q) - w(p) w(q)^T + w(p+j) w(q+j)^T, the
// device of SLICOT IB01MD (ALG = 'C'), so the cost is O(block_rows * d^2 * columns).
// `signal` is row-major (the samples contiguous), the layout the product below reads directly;
// a column-major matrix converts implicitly at the cost of one copy.
using RowMajorMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
Eigen::MatrixXd BlockHankelGram(const RowMajorMatrixXd& signal, Eigen::Index block_rows, Eigen::Index columns);

}  // namespace vodoe::estimation
