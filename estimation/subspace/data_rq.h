// The RQ (lower-triangular times orthogonal) factorisation of stacked block-Hankel data
// matrices, thesis eq. 3.8 (MOESP: [U; Y]) and eq. 3.28 (PO-MOESP: [U_f; Z; Y_f]).
//
// Only the lower-triangular factor L is formed (H = L Q with Q Q^T = I); the subspace methods
// need L and never Q. Two routes, as SLICOT IB01AD offers (ALG = 'C' / 'Q'):
//  - Cholesky: L = chol(H H^T), where the Gram matrix H H^T is built from lagged products with
//    the shift recursion of BlockHankelGram, O(rows * N) work; H is never formed. Squaring H
//    squares its condition number, so the factor is accepted only when every relative pivot
//    L(i,i) / sqrt((H H^T)(i,i)) is above `cholesky_tolerance` (the share of row i that is not
//    explained by the rows above it); otherwise the QR route is taken.
//  - QR: Householder QR of H^T (much taller than wide, via Eigen's HouseholderQR); L = R^T.
//    Backward stable at any rank, so noise-free (exactly rank-deficient) data take this route.
// kAuto (the default) tries Cholesky and falls back to QR: the speed of the first on noisy data,
// which is all real data, and the accuracy of the second when the data are (nearly) singular.
//
//   DataRq rq = StackedDataRq(u, y, {{RowBlock::kInput, 0, s}, {RowBlock::kOutput, 0, s}}, s,
//                             u.rows() - s + 1, {});
//   Eigen::MatrixXd R22 = rq.L.block(s * m, s * m, s * l, s * l);   // eq. 3.10
#pragma once

#include <vector>

#include <Eigen/Core>

namespace vodoe::estimation {

enum class RqRoute { kAuto, kCholesky, kQr };

struct DataRqOptions {
  // Which factorisation to use; kAuto = Cholesky with the QR fallback described above.
  RqRoute route = RqRoute::kAuto;
  // Smallest accepted relative Cholesky pivot. 1e-5 keeps the error that squaring adds
  // (about eps / pivot^2) below 1e-6 relative; lower it to favour speed, raise it for accuracy.
  double cholesky_tolerance = 1e-5;
};

// One group of block rows in the stacked data matrix: `blocks` block rows of the inputs or the
// outputs, the first shifted by `first_shift` samples (U_f of PO-MOESP: {kInput, s, s}).
struct RowBlock {
  enum Signal { kInput, kOutput };
  Signal signal;
  Eigen::Index first_shift;
  Eigen::Index blocks;
};

struct DataRq {
  Eigen::MatrixXd L;             // lower-triangular factor, rows in the order of the RowBlocks
  Eigen::VectorXd relative_pivot;  // L(i,i) / norm of row i of H: 0 = row i depends on those above
  RqRoute route_used = RqRoute::kQr;  // kCholesky or kQr
};

// Factors the data matrix whose rows are the given groups of block-Hankel rows of u (N x m) and
// y (N x l), each with `columns` columns. `total_block_rows` bounds the shifts: every group must
// satisfy first_shift + blocks <= total_block_rows, and total_block_rows + columns - 1 <= N.
DataRq StackedDataRq(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y, const std::vector<RowBlock>& groups,
                     Eigen::Index total_block_rows, Eigen::Index columns, const DataRqOptions& options);

}  // namespace vodoe::estimation
