#include "estimation/linear_model/hc_wald.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>

namespace vodoe::estimation {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// R V_HC Rᵀ counts as singular below this share of its largest eigenvalue (see the header).
constexpr double kSingularShare = 1e-12;

// b' V⁻¹ b for a symmetric positive semi-definite V, NaN when V is singular.
double WaldForm(const Eigen::Ref<const Eigen::VectorXd>& b, const Eigen::MatrixXd& v) {
  if (v.rows() == 1) {
    return v(0, 0) > 0.0 ? b[0] * b[0] / v(0, 0) : kNaN;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(v);
  const double largest = eig.eigenvalues().maxCoeff();
  if (!(largest > 0.0) || eig.eigenvalues().minCoeff() <= kSingularShare * largest) return kNaN;
  const Eigen::VectorXd c = eig.eigenvectors().transpose() * b;
  return (c.array().square() / eig.eigenvalues().array()).sum();
}

}  // namespace

std::string HcTypeName(HcType type) { return type == HcType::kHC2 ? "hc2" : "hc3"; }

HcWald::HcWald(const DesignMatrix& design, HcType type) : design_(design), type_(type) {
  const Eigen::MatrixXd& x = design_.matrix;
  const Eigen::Index n = x.rows(), p = x.cols();
  if (n <= p) {
    throw std::invalid_argument("The heteroscedasticity-consistent Wald test needs error degrees of freedom; the model has " +
                                std::to_string(p) + " coefficients for " + std::to_string(n) + " runs.");
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(x);
  if (qr.rank() < p) {
    throw std::invalid_argument("The heteroscedasticity-consistent Wald test needs a model matrix of full rank; its " +
                                std::to_string(p) + " columns have rank " + std::to_string(qr.rank()) + ".");
  }
  // (X'X)⁻¹X' from the QR (not the normal equations: the effect columns of unbalanced designs are
  // far from orthogonal). Solving X B = I in the least-squares sense gives B = X⁺.
  coefficient_map_ = qr.solve(Eigen::MatrixXd::Identity(n, n));
  // The residuals as e − Q(Q'e) with Q an orthonormal basis of X: 2np per vector, not n².
  basis_ = qr.householderQ() * Eigen::MatrixXd::Identity(n, p);
  leverage_ = basis_.rowwise().squaredNorm();
  meat_scale_.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double rest = 1.0 - leverage_[i];
    meat_scale_[i] = rest < kLeverageOneTolerance ? 0.0 : (type_ == HcType::kHC2 ? 1.0 / rest : 1.0 / (rest * rest));
  }
}

std::vector<double> HcWald::Statistics(const Eigen::Ref<const Eigen::VectorXd>& y) const {
  const Eigen::Index n = design_.matrix.rows();
  if (y.size() != n) {
    throw std::invalid_argument("The Wald test was given " + std::to_string(y.size()) + " values for a design of " +
                                std::to_string(n) + " runs.");
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!std::isfinite(y[i])) {
      throw std::invalid_argument("The Wald test was given a value that is not finite at run " + std::to_string(i + 1) + ".");
    }
  }
  std::vector<double> out;
  for (std::size_t t = 0; t < design_.term_start.size(); ++t) out.push_back(TermStatistics(t, y)[0]);
  return out;
}

Eigen::VectorXd HcWald::TermStatistics(std::size_t term, const Eigen::Ref<const Eigen::MatrixXd>& e) const {
  const Eigen::Index start = design_.term_start.at(term), df = design_.term_columns.at(term);
  const Eigen::MatrixXd a = coefficient_map_.middleRows(start, df);  // R_t (X'X)⁻¹X'
  const Eigen::MatrixXd b = a * e;                                   // R_t β̂ per column
  const Eigen::MatrixXd residuals = e - basis_ * (basis_.transpose() * e);
  const Eigen::MatrixXd omega = (residuals.array().square().colwise() * meat_scale_.array()).matrix();  // ω_i per column
  // R V_HC Rᵀ = A diag(ω) Aᵀ: entry (j, k) is (a_j ∘ a_k)'ω, so every draw's matrix is one row of
  // products times its ω — a single matrix product for all draws, no per-draw allocation.
  Eigen::MatrixXd products(df * (df + 1) / 2, a.cols());
  for (Eigen::Index j = 0, row = 0; j < df; ++j) {
    for (Eigen::Index k = j; k < df; ++k, ++row) products.row(row) = a.row(j).cwiseProduct(a.row(k));
  }
  const Eigen::MatrixXd entries = products * omega;
  Eigen::VectorXd w(e.cols());
  Eigen::MatrixXd v(df, df);
  for (Eigen::Index c = 0; c < e.cols(); ++c) {
    for (Eigen::Index j = 0, row = 0; j < df; ++j) {
      for (Eigen::Index k = j; k < df; ++k, ++row) v(j, k) = v(k, j) = entries(row, c);
    }
    w[c] = WaldForm(b.col(c), v);
  }
  return w;
}

}  // namespace vodoe::estimation
