// A discrete-time linear state-space model x(t+1) = A x(t) + B u(t), y(t) = C x(t) + D u(t)
// (thesis eq. 3.1), the plain value that identification returns and the invariants compare.
//
//   StateSpaceModel m{.A = A, .B = B, .C = C, .D = Eigen::MatrixXd::Zero(3, 3)};
//   ValidateStateSpaceModel(m, "identified model");   // throws on mismatched sizes
#pragma once

#include <string>

#include <Eigen/Core>

namespace vodoe::estimation {

struct StateSpaceModel {
  Eigen::MatrixXd A;  // n x n state matrix
  Eigen::MatrixXd B;  // n x m input matrix
  Eigen::MatrixXd C;  // l x n output matrix
  Eigen::MatrixXd D;  // l x m feedthrough (the thesis forces it to zero, section 3.2.2)

  Eigen::Index Order() const { return A.rows(); }
  Eigen::Index Inputs() const { return B.cols(); }
  Eigen::Index Outputs() const { return C.rows(); }
};

// Throws std::invalid_argument naming `what` and the offending matrix when the sizes of A, B,
// C, D do not fit together or an entry is not finite.
void ValidateStateSpaceModel(const StateSpaceModel& model, const std::string& what);

// Simulates the model from state x0 over the inputs `u` (T x m, one row per sample) and
// returns the outputs (T x l). eq. 3.16 evaluated recursively.
Eigen::MatrixXd SimulateStateSpace(const StateSpaceModel& model, const Eigen::MatrixXd& u,
                                   const Eigen::VectorXd& x0);

}  // namespace vodoe::estimation
