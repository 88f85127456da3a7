// The summary characteristics of an identified model that the thesis analyses with ANOVA
// (section 3.3): the directionality of B, the peak singular values of the frequency response,
// and the largest position error.
//
//  - dsigma_B = sigma_max(B) - sigma_min(B)                         (Delta sigma_B^max)
//  - sigma_G_max[k] = max over omega in [0, pi] of sigma_k(G(e^{j omega})),
//    G = C (e^{j omega} I - A)^{-1} B (+ D), k = 1..min(l, m)        (sigma_G1..3^max)
//    found on a grid and refined by Brent's method (Boost.Math) around the best grid point
//  - e_max = max_t ||y(t)||_2                                        (e)
//
//   ModelCharacteristics mc = ComputeModelCharacteristics(model, y, {});
#pragma once

#include <Eigen/Core>

#include "estimation/subspace/state_space.h"

namespace vodoe::estimation {

struct CharacteristicsOptions {
  // Frequencies of the initial grid on [0, pi] (rad/sample, i.e. up to Nyquist). A peak narrower
  // than pi / grid_points may be missed; 1024 resolves resonances of damping ~1e-3.
  int grid_points = 1024;
  // Bits of precision of the Brent refinement of each peak frequency.
  int refine_bits = 40;
};

struct ModelCharacteristics {
  double dsigma_B = 0.0;
  Eigen::VectorXd sigma_G_max;   // one per singular value, decreasing order of the index k
  Eigen::VectorXd omega_at_max;  // rad/sample where each peak is attained
  double e_max = 0.0;            // of `outputs`; 0 when no outputs are given
};

// `outputs` (T x l) are the error samples e is taken over (the thesis: the measured VO error);
// pass an empty matrix to skip e_max.
ModelCharacteristics ComputeModelCharacteristics(const StateSpaceModel& model, const Eigen::MatrixXd& outputs,
                                                 const CharacteristicsOptions& options);

// sigma_k(G(e^{j omega})) for all k, decreasing.
Eigen::VectorXd FrequencyResponseSingularValues(const StateSpaceModel& model, double omega);

}  // namespace vodoe::estimation
