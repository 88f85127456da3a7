// The minimum-phase innovations form of an innovation-form model: the same output spectrum
// with a stable predictor, the model that second-order identification methods converge to.
//
// A model x(t+1) = A x + B u + K e, y = C x + e, cov e = Σe has the output disturbance spectrum
// Φ(z) = H(z) Σe H(z⁻¹)ᵀ with H(z) = I + C (zI − A)⁻¹ K. When the predictor A − K C is unstable
// (H is not minimum phase — the thesis' interpolated noise model at TAV 0.2 has ρ(A − K C) =
// 1.009), no predictor fitted to data can reach that K: every consistent method sees only Φ and
// returns its spectral factor with a stable inverse. That factor is the steady-state Kalman
// predictor of the same noise, w = K e and v = e, i.e. Q = K Σe Kᵀ, S = K Σe, R = Σe in the
// filter Riccati equation (Anderson & Moore 1979, Optimal Filtering, §9.3), solved here by
// Newton's method from a stabilising gain: it returns (K_mp, Σe_mp) with ρ(A − K_mp C) < 1 and the
// same Φ; a model that is already minimum phase is returned unchanged. A, B, C (and D) are kept.
//
//   InnovationForm reachable = MinimumPhaseInnovationForm(truth);
//   CompareInnovationModels(identified, reachable);   // the noise channel against what can be reached
#pragma once

#include "estimation/subspace/model_comparison.h"

namespace vodoe::estimation {

// Throws std::invalid_argument on sizes that do not fit or a Σe that is not positive definite,
// and std::runtime_error when the Riccati equation has no stabilising solution (a pole of the
// noise channel on the unit circle).
InnovationForm MinimumPhaseInnovationForm(const InnovationForm& model);

}  // namespace vodoe::estimation
