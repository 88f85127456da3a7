#include "estimation/subspace/po_moesp.h"

#include <sstream>
#include <stdexcept>

#include <Eigen/QR>
#include <Eigen/SVD>

#include "estimation/subspace/block_hankel.h"

namespace vodoe::estimation {

Eigen::Index PoMoespMinimumSamples(Eigen::Index block_rows, Eigen::Index m, Eigen::Index l) {
  return 2 * block_rows * (m + l + 1) - 1;
}

ColumnSpaceEstimate PoMoespColumnSpace(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y, Eigen::Index block_rows,
                                       PoMoespWeighting weighting, const DataRqOptions& rq_options) {
  const Eigen::Index s = block_rows;
  const Eigen::Index m = u.cols();
  const Eigen::Index l = y.cols();
  const Eigen::Index n_min = PoMoespMinimumSamples(s, m, l);
  if (s < 2 || u.rows() < n_min) {
    std::ostringstream msg;
    msg << "PO-MOESP: " << u.rows() << " samples are too few for " << s << " block rows with " << m
        << " inputs and " << l << " outputs; at least " << n_min
        << " samples (2 s (m + l + 1) - 1) and s >= 2 are needed";
    throw std::invalid_argument(msg.str());
  }
  ColumnSpaceEstimate cs;
  cs.block_rows = s;
  cs.columns = u.rows() - 2 * s + 1;
  // eq. 3.28: [U_f; Z; Y_f] with Z = [U_p; Y_p] (eq. 3.25-3.26: past data as instruments).
  cs.rq = StackedDataRq(u, y,
                        {{RowBlock::kInput, s, s},
                         {RowBlock::kInput, 0, s},
                         {RowBlock::kOutput, 0, s},
                         {RowBlock::kOutput, s, s}},
                        2 * s, cs.columns, rq_options);
  const Eigen::Index z_rows = s * (m + l);
  const auto r32 = cs.rq.L.block(s * m + z_rows, s * m, s * l, z_rows);
  Eigen::MatrixXd projected;
  if (weighting == PoMoespWeighting::kInstrumentProduct) {
    const auto r22 = cs.rq.L.block(s * m, s * m, z_rows, z_rows);
    projected = r32 * r22.transpose();  // eq. 3.29: Y_f Pi Z^T = R32 R22^T
  } else {
    projected = r32;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(projected, Eigen::ComputeFullU);  // eq. 3.30
  cs.left_vectors = svd.matrixU();
  cs.singular_values = Eigen::VectorXd::Zero(s * l);
  cs.singular_values.head(svd.singularValues().size()) = svd.singularValues();
  return cs;
}

Eigen::MatrixXd PoMoespStateSequence(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y,
                                     const ColumnSpaceEstimate& cs, const Eigen::MatrixXd& gamma) {
  const Eigen::Index s = cs.block_rows;
  const Eigen::Index m = u.cols();
  const Eigen::Index l = y.cols();
  const Eigen::Index j = cs.columns;
  const Eigen::Index z_rows = s * (m + l);
  const Eigen::MatrixXd r22 = cs.rq.L.block(s * m, s * m, z_rows, z_rows);
  const Eigen::MatrixXd r32 = cs.rq.L.block(s * m + z_rows, s * m, s * l, z_rows);
  // Oblique projection of Y_f onto Z = [U_p; Y_p] along U_f: R32 R22^+ Z (rows of Z: U_p, then Y_p). R22 may be singular (noise-free
  // data), hence the pseudo-inverse.
  const Eigen::MatrixXd r22_pinv = Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(r22).pseudoInverse();
  const Eigen::MatrixXd weights = (r32 * r22_pinv).transpose();  // z_rows x s*l
  const Eigen::MatrixXd gamma_pinv = Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(gamma).pseudoInverse();
  const Eigen::MatrixXd to_state = weights * gamma_pinv.transpose();  // z_rows x n
  // X = to_state^T Z without forming Z: block row k of Z holds u(k..k+j-1) and y(k..k+j-1).
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(gamma.cols(), j);
  for (Eigen::Index k = 0; k < s; ++k) {
    x.noalias() += to_state.middleRows(k * m, m).transpose() * u.middleRows(k, j).transpose();
    x.noalias() += to_state.middleRows(s * m + k * l, l).transpose() * y.middleRows(k, j).transpose();
  }
  return x;
}

}  // namespace vodoe::estimation
