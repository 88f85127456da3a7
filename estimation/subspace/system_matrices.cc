#include "estimation/subspace/system_matrices.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>

namespace vodoe::estimation {

namespace {

// Produces the rows of the regressor of eq. 3.21, l per sample, sample after sample: the
// x0 columns C A^t, the B columns C xi(t) with xi(t) = sum_{r<t} u(r)^T kron A^{t-r-1}, and the
// D columns u(t)^T kron I_l. Keeps only the recursion state, so the N l x p regressor need not
// be stored.
// N is the state dimension when known at compile time (the fixed-size products are several times
// faster for the thesis' n = 3), or Eigen::Dynamic.
template <int N>
class RegressorRows {
 public:
  using StateMatrix = Eigen::Matrix<double, N, N>;
  using OutputMatrix = Eigen::Matrix<double, Eigen::Dynamic, N>;
  using StateRows = Eigen::Matrix<double, N, Eigen::Dynamic>;

  RegressorRows(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, const Eigen::MatrixXd& u, Eigen::Index nx,
                Eigen::Index nd)
      : A_(A), C_(C), u_(u), n_(A.rows()), l_(C.rows()), m_(u.cols()), nx_(nx), nb_(n_ * m_), nd_(nd),
        ca_(C), ca_next_(l_, n_), xi_(StateRows::Zero(n_, nb_)), xi_next_(n_, nb_) {}

  // Writes the rows of samples t .. t+count-1 into the first count*l rows of `out`.
  void Fill(Eigen::Index t, Eigen::Index count, Eigen::MatrixXd& out) {
    for (Eigen::Index k = 0; k < count; ++k, ++t) {
      auto rows = out.middleRows(k * l_, l_);
      if (nx_ > 0) rows.leftCols(nx_) = ca_;
      rows.middleCols(nx_, nb_).noalias() = C_ * xi_;  // eq. 3.21, the B part
      for (Eigen::Index j = 0; j < nd_ / l_; ++j) {    // u(t)^T kron I_l, the D part
        auto block = rows.middleCols(nx_ + nb_ + j * l_, l_);
        block.setZero();
        block.diagonal().setConstant(u_(t, j));
      }
      if (nx_ > 0) {  // C A^{t+1}
        ca_next_.noalias() = ca_ * A_;
        ca_.swap(ca_next_);
      }
      xi_next_.noalias() = A_ * xi_;  // xi(t+1) = A xi(t) + u(t)^T kron I_n
      xi_.swap(xi_next_);
      for (Eigen::Index j = 0; j < m_; ++j) xi_.middleCols(j * n_, n_).diagonal().array() += u_(t, j);
    }
  }

 private:
  const StateMatrix A_;
  const OutputMatrix C_;
  const Eigen::MatrixXd& u_;
  Eigen::Index n_, l_, m_, nx_, nb_, nd_;
  OutputMatrix ca_, ca_next_;
  StateRows xi_, xi_next_;
};

// Calls fill(RegressorRows<N>&) with N = n for n <= 4, else Dynamic.
template <typename F>
void WithRegressor(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, const Eigen::MatrixXd& u, Eigen::Index nx,
                   Eigen::Index nd, F&& fill) {
  switch (A.rows()) {
    case 1: { RegressorRows<1> r(A, C, u, nx, nd); fill(r); return; }
    case 2: { RegressorRows<2> r(A, C, u, nx, nd); fill(r); return; }
    case 3: { RegressorRows<3> r(A, C, u, nx, nd); fill(r); return; }
    case 4: { RegressorRows<4> r(A, C, u, nx, nd); fill(r); return; }
    default: { RegressorRows<Eigen::Dynamic> r(A, C, u, nx, nd); fill(r); return; }
  }
}

}  // namespace

AcEstimate EstimateAc(const Eigen::MatrixXd& gamma, Eigen::Index outputs, ShiftSolver solver) {
  const Eigen::Index l = outputs;
  const Eigen::Index n = gamma.cols();
  if (l <= 0 || gamma.rows() % l != 0 || gamma.rows() / l < 2 || gamma.rows() - l < n) {
    std::ostringstream msg;
    msg << "shift invariance (eq. 3.15): an observability estimate of " << gamma.rows() << " rows and " << n
        << " columns with " << l << " outputs cannot give A; it needs s >= 2 block rows and (s - 1) l >= n";
    throw std::invalid_argument(msg.str());
  }
  const Eigen::Index rows = gamma.rows() - l;
  const auto up = gamma.topRows(rows);
  const auto down = gamma.bottomRows(rows);
  AcEstimate est;
  est.C = gamma.topRows(l);
  if (solver == ShiftSolver::kLeastSquares) {
    est.A = up.colPivHouseholderQr().solve(down);
  } else {
    Eigen::MatrixXd stacked(rows, 2 * n);
    stacked << up, down;
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(stacked, Eigen::ComputeFullV);
    const Eigen::MatrixXd v = svd.matrixV();
    const Eigen::MatrixXd v12 = v.block(0, n, n, n);
    const Eigen::MatrixXd v22 = v.block(n, n, n, n);
    Eigen::FullPivLU<Eigen::MatrixXd> lu(v22);
    if (!lu.isInvertible()) {
      throw std::runtime_error("shift invariance (eq. 3.15): the total-least-squares problem has no solution "
                               "(the block V22 of the SVD is singular); use least squares");
    }
    est.A = -v12 * lu.inverse();
  }
  return est;
}

BdEstimate EstimateBdx0(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, const Eigen::MatrixXd& u,
                        const Eigen::MatrixXd& y, const BdOptions& options) {
  const Eigen::Index n = A.rows();
  const Eigen::Index l = C.rows();
  const Eigen::Index m = u.cols();
  const Eigen::Index samples = u.rows();
  if (y.rows() != samples || y.cols() != l || C.cols() != n || A.cols() != n) {
    throw std::invalid_argument("B, D regression (eq. 3.22): the sizes of A, C, u and y do not agree");
  }
  const Eigen::Index nx = options.initial_state ? n : 0;
  const Eigen::Index nb = n * m;
  const Eigen::Index nd = options.feedthrough ? l * m : 0;
  const Eigen::Index p = nx + nb + nd;
  if (samples * l < p) {
    std::ostringstream msg;
    msg << "B, D regression (eq. 3.22): " << samples << " samples of " << l << " outputs cannot determine " << p
        << " unknowns";
    throw std::invalid_argument(msg.str());
  }
  // Least squares by the normal equations, accumulated over chunks of samples so that the
  // regressor is never stored: one rank update per chunk. They are accepted when the Cholesky
  // factor of the column-equilibrated Gram matrix has every relative pivot above 1e-4 (squaring
  // then costs at most ~1e-8 relative); otherwise the full regressor is formed and solved by
  // Householder QR with column pivoting.
  constexpr Eigen::Index kChunk = 128;  // 128 l p doubles stay below the allocator's mmap threshold
  constexpr double kPivotTolerance = 1e-4;
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(p, p);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(p);
  WithRegressor(A, C, u, nx, nd, [&](auto& regressor) {
    Eigen::MatrixXd chunk(kChunk * l, p);
    Eigen::MatrixXd yt(l, kChunk);
    for (Eigen::Index t = 0; t < samples; t += kChunk) {
      const Eigen::Index count = std::min(kChunk, samples - t);
      regressor.Fill(t, count, chunk);
      const auto rows = chunk.topRows(count * l);
      gram.selfadjointView<Eigen::Lower>().rankUpdate(rows.transpose());
      yt.leftCols(count) = y.middleRows(t, count).transpose();  // l x count: vec stacks the samples
      rhs.noalias() += rows.transpose() * Eigen::Map<const Eigen::VectorXd>(yt.data(), count * l);
    }
  });
  Eigen::VectorXd theta;
  Eigen::VectorXd scale(p);
  for (Eigen::Index i = 0; i < p; ++i) scale[i] = gram(i, i) > 0.0 ? 1.0 / std::sqrt(gram(i, i)) : 0.0;
  bool solved = false;
  if ((scale.array() > 0.0).all()) {
    const Eigen::MatrixXd full = gram.selfadjointView<Eigen::Lower>();
    const Eigen::MatrixXd scaled = scale.asDiagonal() * full * scale.asDiagonal();
    Eigen::LLT<Eigen::MatrixXd> llt(scaled);
    if (llt.info() == Eigen::Success && llt.matrixLLT().diagonal().minCoeff() > kPivotTolerance) {
      theta = scale.asDiagonal() * llt.solve(scale.asDiagonal() * rhs);
      solved = true;
    }
  }
  if (!solved) {
    Eigen::MatrixXd phi(samples * l, p);
    WithRegressor(A, C, u, nx, nd, [&](auto& regressor) { regressor.Fill(0, samples, phi); });
    const Eigen::MatrixXd yt = y.transpose();
    theta = phi.colPivHouseholderQr().solve(Eigen::Map<const Eigen::VectorXd>(yt.data(), samples * l));
  }
  BdEstimate est;
  est.x0 = options.initial_state ? Eigen::VectorXd(theta.head(nx)) : Eigen::VectorXd::Zero(n);
  est.B = Eigen::Map<const Eigen::MatrixXd>(theta.data() + nx, n, m);  // vec(B), eq. 3.18
  est.D = options.feedthrough ? Eigen::MatrixXd(Eigen::Map<const Eigen::MatrixXd>(theta.data() + nx + nb, l, m))
                              : Eigen::MatrixXd::Zero(l, m);
  return est;
}

}  // namespace vodoe::estimation
