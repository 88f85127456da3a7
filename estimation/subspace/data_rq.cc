#include "estimation/subspace/data_rq.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/QR>

#include "estimation/subspace/block_hankel.h"

namespace vodoe::estimation {

namespace {

// Row indices of the stacked matrix inside the block-Hankel matrix of w = [u y], whose row
// k*d + c is channel c shifted by k.
std::vector<Eigen::Index> StackedRows(Eigen::Index m, Eigen::Index l, const std::vector<RowBlock>& groups,
                                      Eigen::Index total_block_rows) {
  const Eigen::Index d = m + l;
  std::vector<Eigen::Index> rows;
  for (const RowBlock& g : groups) {
    if (g.first_shift < 0 || g.blocks <= 0 || g.first_shift + g.blocks > total_block_rows) {
      std::ostringstream msg;
      msg << "stacked data RQ: a row group with shift " << g.first_shift << " and " << g.blocks
          << " block rows does not fit in " << total_block_rows << " block rows";
      throw std::invalid_argument(msg.str());
    }
    const Eigen::Index offset = g.signal == RowBlock::kInput ? 0 : m;
    const Eigen::Index channels = g.signal == RowBlock::kInput ? m : l;
    for (Eigen::Index k = g.first_shift; k < g.first_shift + g.blocks; ++k) {
      for (Eigen::Index c = 0; c < channels; ++c) rows.push_back(k * d + offset + c);
    }
  }
  return rows;
}

}  // namespace

DataRq StackedDataRq(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y, const std::vector<RowBlock>& groups,
                     Eigen::Index total_block_rows, Eigen::Index columns, const DataRqOptions& options) {
  if (u.rows() != y.rows()) {
    std::ostringstream msg;
    msg << "stacked data RQ: the inputs have " << u.rows() << " samples and the outputs " << y.rows()
        << "; they must have the same number";
    throw std::invalid_argument(msg.str());
  }
  const Eigen::Index m = u.cols();
  const Eigen::Index l = y.cols();
  RowMajorMatrixXd w(u.rows(), m + l);  // [u y], one sample per row
  w << u, y;
  const std::vector<Eigen::Index> rows = StackedRows(m, l, groups, total_block_rows);
  const Eigen::Index p = static_cast<Eigen::Index>(rows.size());

  DataRq result;
  if (options.route != RqRoute::kQr) {
    Eigen::MatrixXd gram = BlockHankelGram(w, total_block_rows, columns)(rows, rows);
    const Eigen::VectorXd diagonal = gram.diagonal();
    // In place: the factor overwrites the lower triangle of `gram`, saving a copy.
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(gram);
    if (llt.info() == Eigen::Success) {
      Eigen::VectorXd pivots(p);
      for (Eigen::Index i = 0; i < p; ++i) {
        const double norm = std::sqrt(diagonal[i]);
        pivots[i] = norm > 0.0 ? gram(i, i) / norm : 0.0;
      }
      if (options.route == RqRoute::kCholesky || pivots.minCoeff() >= options.cholesky_tolerance) {
        gram.triangularView<Eigen::StrictlyUpper>().setZero();
        result.L = std::move(gram);
        result.relative_pivot = std::move(pivots);
        result.route_used = RqRoute::kCholesky;
        return result;
      }
    } else if (options.route == RqRoute::kCholesky) {
      throw std::runtime_error(
          "stacked data RQ: the Cholesky route was requested but the data correlation matrix is not positive "
          "definite (the data are rank-deficient); use the QR or automatic route");
    }
  }
  // QR route: Householder QR of H^T (columns x p).
  const Eigen::MatrixXd ht_full = TransposedBlockHankel(Eigen::MatrixXd(w), 0, total_block_rows, columns);
  const Eigen::MatrixXd ht = ht_full(Eigen::all, rows);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(ht);
  const Eigen::Index k = std::min(p, columns);
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(p, p);
  r.topRows(k) = qr.matrixQR().topRows(k).triangularView<Eigen::Upper>();
  for (Eigen::Index i = 0; i < k; ++i) {
    if (r(i, i) < 0.0) r.row(i) *= -1.0;  // positive diagonal, like the Cholesky factor
  }
  result.L = r.transpose();
  result.relative_pivot.resize(p);
  for (Eigen::Index i = 0; i < p; ++i) {
    const double norm = ht.col(i).norm();
    result.relative_pivot[i] = norm > 0.0 ? result.L(i, i) / norm : 0.0;
  }
  result.route_used = RqRoute::kQr;
  return result;
}

}  // namespace vodoe::estimation
