#include "estimation/subspace/state_space.h"

#include <sstream>
#include <stdexcept>

namespace vodoe::estimation {

namespace {

void CheckFinite(const Eigen::MatrixXd& m, const char* name, const std::string& what) {
  if (!m.allFinite()) {
    throw std::invalid_argument(what + ": matrix " + name + " has a non-finite entry; every entry must be finite");
  }
}

}  // namespace

void ValidateStateSpaceModel(const StateSpaceModel& model, const std::string& what) {
  const Eigen::Index n = model.A.rows();
  std::ostringstream msg;
  if (model.A.cols() != n || n == 0) {
    msg << what << ": A is " << model.A.rows() << " x " << model.A.cols() << "; it must be square and non-empty";
  } else if (model.B.rows() != n) {
    msg << what << ": B has " << model.B.rows() << " rows; it must have " << n << " (the order of A)";
  } else if (model.C.cols() != n) {
    msg << what << ": C has " << model.C.cols() << " columns; it must have " << n << " (the order of A)";
  } else if (model.D.rows() != model.C.rows() || model.D.cols() != model.B.cols()) {
    msg << what << ": D is " << model.D.rows() << " x " << model.D.cols() << "; it must be " << model.C.rows()
        << " x " << model.B.cols() << " (outputs x inputs)";
  }
  if (!msg.str().empty()) throw std::invalid_argument(msg.str());
  CheckFinite(model.A, "A", what);
  CheckFinite(model.B, "B", what);
  CheckFinite(model.C, "C", what);
  CheckFinite(model.D, "D", what);
}

Eigen::MatrixXd SimulateStateSpace(const StateSpaceModel& model, const Eigen::MatrixXd& u,
                                   const Eigen::VectorXd& x0) {
  Eigen::MatrixXd y(u.rows(), model.Outputs());
  Eigen::VectorXd x = x0;
  for (Eigen::Index t = 0; t < u.rows(); ++t) {
    const Eigen::VectorXd ut = u.row(t).transpose();
    y.row(t) = (model.C * x + model.D * ut).transpose();
    x = model.A * x + model.B * ut;
  }
  return y;
}

}  // namespace vodoe::estimation
