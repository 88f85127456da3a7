// The synthetic VO error of one flight: the sum of the enabled parts — the fundamental noises
// (eq. 2.19, per axis, world frame), the innovation-form error dynamics (eq. 4.71–4.74), the
// spectral model fitted to logged flights (sim/vo_error/spectral_error.h) and the optional
// physical model — generated at the VO sample times from the true positions.
//
//   VoErrorParameters p;  p.noise = …;  p.state_space = model.At(tav);  p.use_state_space = true;
//   VoErrorSeries e = GenerateVoError(p, truth_at_vo, yaw_at_vo, base_key);
//   e.total.row(j);     // the error of VO sample j (vo = truth + error)
//
// The state-space part's input u is the VO position (truth + total error, as in the thesis'
// identification) unless `state_space_input_is_truth` is set.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "sim/random_stream.h"
#include "sim/vo_error/coefficient_model.h"
#include "sim/vo_error/noise_coefficients.h"
#include "sim/vo_error/physical_error.h"
#include "sim/vo_error/spectral_error.h"
#include "sim/vo_error/state_space_error.h"

namespace vodoe::sim {

// The true generator parameters of one flight (stored with its results).
struct VoErrorParameters {
  double rate = 15.0;                 // Hz, the VO rate the noises are generated at
  bool use_noise = true;
  bool use_state_space = false;
  bool use_physical = false;
  bool use_spectral = false;
  bool state_space_input_is_truth = false;
  AxisNoiseCoefficients noise{};      // after the non-positive policy
  std::vector<CoefficientAdjustment> adjustments;  // what the policy changed
  StateSpaceMatrices state_space{};   // evaluated at the flight's TAV
  PhysicalErrorOptions physical{};
  SpectralErrorModel spectral{};      // the flight's cell of error_model.spectral
};

struct VoErrorSeries {
  Eigen::MatrixX3d total, noise, state_space, physical, spectral;  // one row per VO sample
};

// Keys: noise from StreamId::kVoError (substream axis), innovations from kInnovation, the
// physical model from kPhysicalError, the spectral model from kSpectralError; `base` gives seed, design point and replicate.
VoErrorSeries GenerateVoError(const VoErrorParameters& p, const Eigen::MatrixX3d& truth,
                              const Eigen::VectorXd& yaw, const StreamKey& base);

}  // namespace vodoe::sim
