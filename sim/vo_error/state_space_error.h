// The identified VO error dynamics in innovation form (thesis section 4.3, eq. 4.71–4.74):
//   x(t+1) = A x(t) + B u(t) + K e(t),   y(t) = C x(t) + e(t),   e ~ N(0, Σe) white,
// u = VO position (m, 3 axes), y = VO position error (m), at the VO rate; every matrix is
// affine in one factor (TAV): M(v) = M₀ + v·M₁.
//
//   StateSpaceErrorModel model = ThesisStateSpaceModel();
//   StateSpaceMatrices m = model.At(0.4);              // throws unless A(0.4) is stable
//   StateSpaceErrorGenerator gen(m, key);
//   Eigen::Vector3d y = gen.Output();                  // y(t): draws e(t)
//   gen.Advance(vo_position);                          // x(t+1) from u(t)
//
// Because u is the VO position and the VO position contains y, the loop closes through D = 0:
// with u = p + y the state evolves as x' = (A + BC) x + B p + (B + K) e, which
// ImpliedOutputCovariance uses for the closed-form output covariances.
// Note (thesis_models.yaml): A is stable over TAV ∈ [0.2, 0.6] but A − KC is not at 0.2, so a
// predictor must not be built from the interpolated K there; the generator needs only A.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim/random_stream.h"

namespace vodoe::sim {

struct StateSpaceMatrices {
  Eigen::Matrix3d A, B, C, K;
  Eigen::Matrix3d innovation_covariance;  // Σe, m²
  double variable_value = 0.0;            // the TAV they were evaluated at
};

struct StateSpaceErrorModel {
  // Default innovation standard deviation per axis, m: the thesis gives no Σe; 2 mm is this
  // project's choice, the order of the per-sample white noise of the AVAR models at 15 Hz.
  static constexpr double kDefaultInnovationStd = 2e-3;

  std::string variable = "tav";  // the factor the matrices are affine in
  Eigen::Matrix3d a0 = Eigen::Matrix3d::Zero(), a1 = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d b0 = Eigen::Matrix3d::Zero(), b1 = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d c0 = Eigen::Matrix3d::Zero(), c1 = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d k0 = Eigen::Matrix3d::Zero(), k1 = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d innovation_covariance = Eigen::Matrix3d::Identity() * 4e-6;

  // Throws std::invalid_argument if A(v) has an eigenvalue of modulus ≥ 1 or Σe is not
  // symmetric positive semi-definite, naming the variable and value.
  StateSpaceMatrices At(double value) const;
};

class StateSpaceErrorGenerator {
 public:
  StateSpaceErrorGenerator(const StateSpaceMatrices& m, const StreamKey& key);
  // y(t) = C x(t) + e(t); draws e(t). Call once per sample, before Advance.
  Eigen::Vector3d Output();
  // x(t+1) = A x(t) + B u(t) + K e(t).
  void Advance(const Eigen::Vector3d& u);
  const Eigen::Vector3d& StateVector() const { return x_; }

 private:
  StateSpaceMatrices m_;
  Eigen::Matrix3d chol_;
  RandomStream rng_;
  Eigen::Vector3d x_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d e_ = Eigen::Vector3d::Zero();
};

// The lag-k output covariances E[y(t+k) y(t)ᵀ], k = 0..max_lag, of the stationary closed loop
// u = p + y with constant p = 0 (see above): P = F P Fᵀ + G Σe Gᵀ with F = A + BC, G = B + K,
// R(0) = C P Cᵀ + Σe, R(k) = C F^k P Cᵀ + C F^{k−1} G Σe. Throws if F is not stable.
std::vector<Eigen::Matrix3d> ImpliedOutputCovariance(const StateSpaceMatrices& m, int max_lag);

// The spectral radius of a 3 × 3 matrix.
double SpectralRadius(const Eigen::Matrix3d& a);

}  // namespace vodoe::sim
