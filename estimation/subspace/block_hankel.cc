#include "estimation/subspace/block_hankel.h"

#include <sstream>
#include <stdexcept>

namespace vodoe::estimation {

Eigen::MatrixXd TransposedBlockHankel(const Eigen::MatrixXd& signal, Eigen::Index first,
                                      Eigen::Index block_rows, Eigen::Index columns) {
  if (first < 0 || block_rows <= 0 || columns <= 0 || first + block_rows + columns - 1 > signal.rows()) {
    std::ostringstream msg;
    msg << "block-Hankel matrix (eq. 3.4): " << block_rows << " block rows and " << columns
        << " columns starting at sample " << first << " need " << first + block_rows + columns - 1
        << " samples, but the signal has " << signal.rows();
    throw std::invalid_argument(msg.str());
  }
  const Eigen::Index d = signal.cols();
  Eigen::MatrixXd h(columns, block_rows * d);
  for (Eigen::Index k = 0; k < block_rows; ++k) h.middleCols(k * d, d) = signal.middleRows(first + k, columns);
  return h;
}

Eigen::MatrixXd BlockHankelGram(const RowMajorMatrixXd& signal, Eigen::Index block_rows, Eigen::Index columns) {
  const Eigen::Index d = signal.cols();
  const Eigen::Index j = columns;
  if (block_rows <= 0 || columns <= 0 || block_rows + columns - 1 > signal.rows()) {
    std::ostringstream msg;
    msg << "block-Hankel Gram matrix: " << block_rows << " block rows and " << columns << " columns need "
        << block_rows + columns - 1 << " samples, but the signal has " << signal.rows();
    throw std::invalid_argument(msg.str());
  }
  Eigen::MatrixXd g(block_rows * d, block_rows * d);
  // First block row: T(0, q) for all q in one product. With the samples contiguous (row-major)
  // the block-Hankel matrix W is a column-major view with leading dimension d:
  // W(k d + c, t) = w_c(t + k) = data[t d + k d + c] (its columns overlap in memory; read-only).
  const Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>> hankel(signal.data(), block_rows * d, j,
                                                                         Eigen::OuterStride<>(d));
  g.topRows(d).noalias() = hankel.topRows(d) * hankel.transpose();
  // Shift recursion for p >= 1, q >= p; the lower part by symmetry.
  for (Eigen::Index p = 1; p < block_rows; ++p) {
    const auto wp_old = signal.row(p - 1).transpose();
    const auto wp_new = signal.row(p - 1 + j).transpose();
    for (Eigen::Index q = p; q < block_rows; ++q) {
      g.block(p * d, q * d, d, d) = g.block((p - 1) * d, (q - 1) * d, d, d) -
                                    wp_old * signal.row(q - 1) + wp_new * signal.row(q - 1 + j);
    }
  }
  for (Eigen::Index p = 0; p < block_rows; ++p) {
    for (Eigen::Index q = p + 1; q < block_rows; ++q) {
      g.block(q * d, p * d, d, d) = g.block(p * d, q * d, d, d).transpose();
    }
  }
  // The diagonal blocks are symmetric in exact arithmetic; symmetrise the recursion's rounding.
  for (Eigen::Index p = 0; p < block_rows; ++p) {
    Eigen::MatrixXd blk = g.block(p * d, p * d, d, d);
    g.block(p * d, p * d, d, d) = 0.5 * (blk + blk.transpose());
  }
  return g;
}

}  // namespace vodoe::estimation
