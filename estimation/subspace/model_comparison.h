// The state-basis-free comparison of an identified innovation-form model with the true one —
//   x(t+1) = A x(t) + B u(t) + K e(t),   y(t) = C x(t) + e(t),   e ~ N(0, Σe)
// (thesis eq. 3.31 with D = 0) — in quantities that do not change under a change of state
// basis x → T x, so that an identified model can be compared with the generator's directly:
//
//   - eig_abs: |λ_i(A)| sorted decreasing (the moduli of the poles);
//   - rel_h2_error = ‖G − G_true‖₂ / ‖G_true‖₂ of the input channel G(z) = C (zI − A)⁻¹ B;
//   - rel_h2_noise_error = ‖H − H_true‖₂ / ‖H_true‖₂ of the noise channel
//     H(z) = (C (zI − A)⁻¹ K + I) Σe^½ (the spectral factor of the output disturbance, Σe^½ the
//     symmetric square root, so Φ_v = H H*), which sees errors of K and of Σe alike;
//   - rel_freq_error = max over ω ∈ [0, π] of σ_max(G(e^{jω}) − G_true(e^{jω})) / σ_max(G_true(e^{jω}))
//     on `grid_points` evenly spaced frequencies (up to Nyquist).
// H2 norms as estimation/subspace/model_invariants.h (controllability Gramian by Smith's
// iteration); a relative error is NaN when a model is unstable (no H2 norm) or the true norm is 0
// (e.g. Σe = 0: no noise channel).
//
//   ModelComparison c = CompareInnovationModels(identified, truth, 512);
//   c.rel_h2_error;      // 0 for a perfect identification
#pragma once

#include <Eigen/Core>

#include "estimation/subspace/state_space.h"

namespace vodoe::estimation {

struct InnovationForm {
  StateSpaceModel model;       // A, B, C, D (D = 0 in the thesis' models)
  Eigen::MatrixXd K;           // n × l Kalman gain
  Eigen::MatrixXd innovation_cov;  // l × l Σe
};

// The innovation form of (A, B, C, K, Σe) with D = 0, as the thesis' models are.
InnovationForm MakeInnovationForm(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& c,
                                  const Eigen::MatrixXd& k, const Eigen::MatrixXd& innovation_cov);

struct ModelComparison {
  Eigen::VectorXd eig_abs, eig_abs_true;   // sorted decreasing
  double rel_h2_error = 0.0;
  double rel_h2_noise_error = 0.0;
  double rel_freq_error = 0.0;
};

// Throws std::invalid_argument when the two models differ in inputs or outputs, or a matrix has
// the wrong size. The orders may differ (eig_abs then have different lengths).
ModelComparison CompareInnovationModels(const InnovationForm& identified, const InnovationForm& truth,
                                        int grid_points = 512);

// The symmetric positive semi-definite square root of a symmetric matrix (negative eigenvalues
// from rounding are set to 0).
Eigen::MatrixXd SymmetricSquareRoot(const Eigen::MatrixXd& s);

}  // namespace vodoe::estimation
