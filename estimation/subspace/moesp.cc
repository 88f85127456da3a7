#include "estimation/subspace/moesp.h"

#include <sstream>
#include <stdexcept>

#include <Eigen/SVD>

namespace vodoe::estimation {

Eigen::Index MoespMinimumSamples(Eigen::Index block_rows, Eigen::Index m, Eigen::Index l) {
  return block_rows * (m + l + 1) - 1;
}

ColumnSpaceEstimate MoespColumnSpace(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y, Eigen::Index block_rows,
                                     const DataRqOptions& rq_options) {
  const Eigen::Index s = block_rows;
  const Eigen::Index m = u.cols();
  const Eigen::Index l = y.cols();
  const Eigen::Index n_min = MoespMinimumSamples(s, m, l);
  if (s < 2 || u.rows() < n_min) {
    std::ostringstream msg;
    msg << "MOESP: " << u.rows() << " samples are too few for " << s << " block rows with " << m << " inputs and "
        << l << " outputs; at least " << n_min << " samples (s (m + l + 1) - 1) and s >= 2 are needed";
    throw std::invalid_argument(msg.str());
  }
  ColumnSpaceEstimate cs;
  cs.block_rows = s;
  cs.columns = u.rows() - s + 1;
  // eq. 3.8: [U; Y] = [R11 0; R21 R22] [Q1; Q2].
  cs.rq = StackedDataRq(u, y, {{RowBlock::kInput, 0, s}, {RowBlock::kOutput, 0, s}}, s, cs.columns, rq_options);
  const Eigen::MatrixXd r22 = cs.rq.L.block(s * m, s * m, s * l, s * l);  // eq. 3.10
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(r22, Eigen::ComputeFullU);        // eq. 3.14
  cs.left_vectors = svd.matrixU();
  cs.singular_values = svd.singularValues();
  return cs;
}

}  // namespace vodoe::estimation
