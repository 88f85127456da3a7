#include "estimation/subspace/model_characteristics.h"

#include <algorithm>
#include <complex>
#include <numbers>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <boost/math/tools/minima.hpp>

#include "estimation/subspace/model_invariants.h"

namespace vodoe::estimation {

Eigen::VectorXd FrequencyResponseSingularValues(const StateSpaceModel& model, double omega) {
  return Eigen::JacobiSVD<Eigen::MatrixXcd>(FrequencyResponse(model, omega)).singularValues();
}

namespace {

// σ(G(e^{jω})) for the grid and the peak refinement. The sweep evaluates G about 1 150 times
// per model; for the 3-state, 3-input, 3-output models of every VO flight it uses fixed-size
// Eigen types without heap allocations (the cofactor inverse of e^{jω}I − A and the Hermitian
// eigenvalues of GᴴG, which agree with FrequencyResponseSingularValues' LU and Jacobi SVD to
// rounding; subspace_characteristics_test), and the general path otherwise.
class SingularValueSweep {
 public:
  explicit SingularValueSweep(const StateSpaceModel& model) : model_(model) {
    fixed_ = model.Order() == 3 && model.Inputs() == 3 && model.Outputs() == 3;
    if (fixed_) {
      a_ = model.A.cast<std::complex<double>>();
      b_ = model.B.cast<std::complex<double>>();
      c_ = model.C.cast<std::complex<double>>();
      d_ = model.D.cast<std::complex<double>>();
    }
  }

  // The singular values at ω, in decreasing order (as FrequencyResponseSingularValues).
  Eigen::VectorXd operator()(double omega) const {
    if (!fixed_) return FrequencyResponseSingularValues(model_, omega);
    const std::complex<double> z = std::polar(1.0, omega);
    const Eigen::Matrix3cd zi_a = z * Eigen::Matrix3cd::Identity() - a_;
    // (e^{jω}I − A)⁻¹ by cofactors: Eigen's generic triangular solves cost more than the whole
    // 3 × 3 inverse. e^{jω}I − A is near singular only where a pole of the model sits on the unit
    // circle, where G itself is unbounded and every method's σ(G) is as large.
    const Eigen::Matrix3cd g = c_ * (zi_a.inverse() * b_) + d_;
    // σᵢ(G) = √λᵢ(GᴴG): the Hermitian eigenproblem of 3 × 3 is a third of the Jacobi SVD's
    // work; squaring costs σ₃ a relative accuracy of ε·(σ₁/σ₃)², far below what the
    // characteristics are compared at.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3cd> eig(g.adjoint() * g, Eigen::EigenvaluesOnly);
    const Eigen::Vector3d lambda = eig.eigenvalues().cwiseMax(0.0);  // increasing
    return Eigen::VectorXd(Eigen::Vector3d(std::sqrt(lambda[2]), std::sqrt(lambda[1]), std::sqrt(lambda[0])));
  }

 private:
  const StateSpaceModel& model_;
  bool fixed_ = false;
  Eigen::Matrix3cd a_, b_, c_, d_;
};

}  // namespace

ModelCharacteristics ComputeModelCharacteristics(const StateSpaceModel& model, const Eigen::MatrixXd& outputs,
                                                 const CharacteristicsOptions& options) {
  ValidateStateSpaceModel(model, "model characteristics");
  if (options.grid_points < 2) {
    throw std::invalid_argument("model characteristics: grid_points must be at least 2");
  }
  ModelCharacteristics mc;
  const Eigen::VectorXd sv_b = Eigen::JacobiSVD<Eigen::MatrixXd>(model.B).singularValues();
  mc.dsigma_B = sv_b.size() > 0 ? sv_b.maxCoeff() - sv_b.minCoeff() : 0.0;

  const int points = options.grid_points;
  const double step = std::numbers::pi / (points - 1);
  const Eigen::Index count = std::min(model.Inputs(), model.Outputs());
  Eigen::MatrixXd grid(count, points);
  const SingularValueSweep sweep(model);
  for (int k = 0; k < points; ++k) grid.col(k) = sweep(k * step).head(count);
  mc.sigma_G_max.resize(count);
  mc.omega_at_max.resize(count);
  for (Eigen::Index i = 0; i < count; ++i) {
    Eigen::Index best = 0;
    double best_value = grid.row(i).maxCoeff(&best);
    double best_omega = best * step;
    // Refine in the bracket of the neighbouring grid points (clamped to [0, pi]).
    const double lo = std::max(0.0, (best - 1) * step);
    const double hi = std::min(std::numbers::pi, (best + 1) * step);
    const auto negative = [&](double omega) { return -sweep(omega)[i]; };
    const std::pair<double, double> refined = boost::math::tools::brent_find_minima(negative, lo, hi, options.refine_bits);
    if (-refined.second > best_value) {
      best_value = -refined.second;
      best_omega = refined.first;
    }
    mc.sigma_G_max[i] = best_value;
    mc.omega_at_max[i] = best_omega;
  }
  if (outputs.size() > 0) mc.e_max = outputs.rowwise().norm().maxCoeff();
  return mc;
}

}  // namespace vodoe::estimation
