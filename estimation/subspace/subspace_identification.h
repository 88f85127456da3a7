// Subspace identification of a MIMO discrete-time model in innovation form from input-output
// data (thesis section 3.1): MOESP or PO-MOESP for the column space of the observability
// matrix, the order from its singular values, A and C by shift invariance, B, D and x(0) by
// regression, then K and the innovation covariance (innovation_model.h) from the residual
// covariances of the PO-MOESP state estimate, read off the RQ factor (PoMoespResidualFactor) so
// that the noise model costs no further pass over the data.
//
//   x(t+1) = A x(t) + B u(t) + K e(t),   y(t) = C x(t) + D u(t) + e(t)
//
//   SubspaceOptions opt;            // PO-MOESP, 10 block rows, automatic order
//   opt.feedthrough = false;        // D = 0, as in the thesis
//   SubspaceResult r = IdentifySubspace(u, y, opt);   // u: N x m, y: N x l
//   r.model.A, r.K, r.singular_values ...
#pragma once

#include <string>

#include <Eigen/Core>

#include "estimation/subspace/data_rq.h"
#include "estimation/subspace/po_moesp.h"
#include "estimation/subspace/state_space.h"
#include "estimation/subspace/system_matrices.h"

namespace vodoe::estimation {

enum class SubspaceMethod {
  kMoesp,    // eq. 3.6-3.22: exact without noise, biased under coloured noise
  kPoMoesp,  // eq. 3.25-3.30: past inputs and outputs as instruments (the thesis' method)
};

struct SubspaceOptions {
  SubspaceMethod method = SubspaceMethod::kPoMoesp;
  // s, the block rows of the (past and of the future) Hankel matrices; must exceed the order.
  // More rows average more noise but cost O(s^2) per sample; 10 is the thesis-sized default.
  Eigen::Index block_rows = 10;
  // Model order n, 1 <= n < s; 0 = automatic (largest logarithmic singular-value gap).
  Eigen::Index order = 0;
  ShiftSolver shift_solver = ShiftSolver::kLeastSquares;
  // PO-MOESP only. kR32 (Verhaegen 1994, SLICOT) by default: its singular values separate the
  // order clearly; the thesis' R32 R22^T (eq. 3.29) has the same range in the limit but roughly
  // squares the spread of the singular values, which misleads the largest-gap order choice.
  PoMoespWeighting weighting = PoMoespWeighting::kR32;
  bool feedthrough = true;     // false: D = 0 (`--no-feedthrough`, the thesis' choice)
  bool initial_state = true;   // estimate x(0) with B and D
  bool noise_model = true;     // estimate K and the innovation covariance
  DataRqOptions rq;            // RQ route (Cholesky with QR fallback by default)
  // An input whose relative RQ pivot falls below this is not persistently exciting of order
  // 2s (PO-MOESP) or s (MOESP): the input block rows are linearly dependent (eq. 3.11, 3.13).
  double excitation_tolerance = 1e-9;
};

struct SubspaceResult {
  StateSpaceModel model;
  Eigen::VectorXd x0;               // estimated initial state (zero if not estimated)
  Eigen::MatrixXd K;                // n x l Kalman gain (zero if !noise_model or deterministic)
  Eigen::MatrixXd innovation_cov;   // l x l
  Eigen::VectorXd singular_values;  // of the weighted projection, s*l values, decreasing
  Eigen::Index order = 0;
  bool order_automatic = false;
  bool deterministic = false;       // noise negligible: K = 0
  RqRoute rq_route = RqRoute::kQr;  // the route the RQ factorisation took
};

// Throws std::invalid_argument with a whole sentence for: different sample counts, a NaN or
// infinite sample (naming the signal, channel and sample), too few samples for the block rows,
// an order not in 1..s-1, an input that is not persistently exciting.
SubspaceResult IdentifySubspace(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y, const SubspaceOptions& options);

// "moesp" / "po-moesp" and back; ParseSubspaceMethod throws std::invalid_argument on others.
std::string ToString(SubspaceMethod method);
SubspaceMethod ParseSubspaceMethod(const std::string& text);

// The extended observability matrix [C; CA; ...; CA^{s-1}] (eq. 3.2).
Eigen::MatrixXd ExtendedObservability(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, Eigen::Index block_rows);

}  // namespace vodoe::estimation
