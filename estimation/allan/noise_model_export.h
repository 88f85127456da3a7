// Text exports of fitted noise terms: the per-axis noise-model block the simulator's VO-error
// generator consumes, and a Kalibr-style imu.yaml-like summary (noise density, random walk).
//
// Both are plain YAML written here (estimation/ links only Eigen and Boost); numbers are printed
// with 17 significant digits so that they read back as the same doubles. Units: the thesis'
// eq. 2.19 PSD convention (noise_terms.h) — a generator draws white samples of standard deviation
// N·√fs, random-walk steps of K·√Δt, a Gauss–Markov process with stationary variance Q_B·T_B/2,
// and adds the ramp R·t. Kalibr's continuous-time "noise_density" σ_c (σ_d = σ_c·√fs) is N and its
// "random_walk" σ_b (steps σ_b·√Δt) is K, so those two map exactly; T_B, Q_B and R have no Kalibr
// field and are listed as comments.
//
//   std::vector<AxisNoiseModel> axes = {{"x", fit_x}, {"y", fit_y}, {"z", fit_z}};
//   std::ofstream("noise_model.yaml") << NoiseModelYaml(axes, 15.0);
//
// Simulator block:
//   noise_model:
//     rate_hz: 15
//     psd: "one-sided S(f) of eq. 2.19 with eq. 2.4's factor 4 (IEEE 952): S = N^2 gives avar N^2/tau"
//     model: nkgm
//     axes:
//       x: {N: …, K: …, T_B: …, Q_B: …, R: …}
#pragma once

#include <string>
#include <vector>

#include "estimation/allan/noise_fit.h"

namespace vodoe::estimation {

struct AxisNoiseModel {
  std::string axis;  // e.g. "x"; must be a plain YAML key (letters, digits, '_', '-')
  NoiseFit fit;
};

// The simulator block above. Throws std::invalid_argument for an empty list, an axis name that
// is not a plain key, or a rate that is not positive.
std::string NoiseModelYaml(const std::vector<AxisNoiseModel>& axes, double rate_hz);

// Kalibr-style summary: update_rate, and per axis noise_density (= N) and random_walk (= K);
// the remaining terms as comments.
std::string KalibrImuYaml(const std::vector<AxisNoiseModel>& axes, double rate_hz);

}  // namespace vodoe::estimation
