#include "estimation/linear_model/reduced_model_basis.h"

#include <Eigen/QR>

namespace vodoe::estimation {

std::vector<Eigen::MatrixXd> TypeIIIReducedBases(const DesignMatrix& design) {
  const Eigen::MatrixXd& x = design.matrix;
  const Eigen::Index n = x.rows(), p = x.cols();
  std::vector<Eigen::MatrixXd> bases;
  for (std::size_t t = 0; t < design.term_start.size(); ++t) {
    const Eigen::Index start = design.term_start[t], df = design.term_columns[t];
    Eigen::MatrixXd a(n, p - df);
    a.leftCols(start) = x.leftCols(start);
    a.rightCols(p - start - df) = x.rightCols(p - start - df);
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
    bases.push_back(qr.householderQ() * Eigen::MatrixXd::Identity(n, a.cols()));
  }
  return bases;
}

Eigen::VectorXd ResidualOn(const Eigen::MatrixXd& basis, const Eigen::Ref<const Eigen::VectorXd>& y) {
  Eigen::VectorXd e = y - basis * (basis.transpose() * y);
  e -= basis * (basis.transpose() * e);
  return e;
}

}  // namespace vodoe::estimation
