// The fitted VO error models of the thesis, transcribed from
// ../shared/thesis/thesis_models.yaml (itself from the thesis text): the least-squares models
// of the noise coefficients N, K, T_B, Q_B per axis, split by yaw following (section 4.2,
// eq. 4.1–4.70; R was not modelled), and the identified innovation-form error dynamics with
// matrices linear in TAV (section 4.3, eq. 4.71–4.74). These are the simulator's defaults.
//
// Known slip: eq. 4.42–4.44 (K_y with YF) names its second variable "light" but Table 4.3 and
// the magnitudes say height; height is used, as thesis_models.yaml notes.
#pragma once

#include "sim/vo_error/coefficient_model.h"
#include "sim/vo_error/state_space_error.h"

namespace vodoe::sim {

NoiseModelSet ThesisNoiseModels();
// eq. 4.71–4.74 with the project's default innovation covariance (the thesis gives none):
// StateSpaceErrorModel::kDefaultInnovationStd on each axis, uncorrelated.
StateSpaceErrorModel ThesisStateSpaceModel();

}  // namespace vodoe::sim
