// Test fixtures for the subspace-identification tests: random stable MIMO systems with known
// eigenvalues, white inputs, and data generated with or without noise (deterministic seeds).
#pragma once

#include <cmath>
#include <complex>
#include <random>

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/QR>

#include "estimation/subspace/model_invariants.h"
#include "estimation/subspace/state_space.h"

namespace vodoe::estimation::testing {

// A random stable system of order n (n even: complex pairs; odd: one real pole too) with poles of
// modulus in [0.3, max_modulus], in a random basis; B, C, D standard normal.
inline StateSpaceModel RandomStableSystem(int n, int m, int l, std::uint64_t seed, double max_modulus = 0.9,
                                          bool feedthrough = true) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> modulus(0.3, max_modulus);
  std::uniform_real_distribution<double> angle(0.2, 2.8);
  Eigen::MatrixXd block = Eigen::MatrixXd::Zero(n, n);
  int i = 0;
  for (; i + 1 < n; i += 2) {
    const double r = modulus(rng);
    const double a = angle(rng);
    block(i, i) = r * std::cos(a);
    block(i, i + 1) = r * std::sin(a);
    block(i + 1, i) = -r * std::sin(a);
    block(i + 1, i + 1) = r * std::cos(a);
  }
  if (i < n) block(i, i) = modulus(rng) * (normal(rng) > 0 ? 1.0 : -1.0);
  Eigen::MatrixXd t(n, n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) t(r, c) = normal(rng);
  t += 2.0 * Eigen::MatrixXd::Identity(n, n);  // well-conditioned basis change
  StateSpaceModel sys;
  sys.A = t * block * t.inverse();
  sys.B.resize(n, m);
  sys.C.resize(l, n);
  sys.D.resize(l, m);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < m; ++c) sys.B(r, c) = normal(rng);
  for (int r = 0; r < l; ++r)
    for (int c = 0; c < n; ++c) sys.C(r, c) = normal(rng);
  for (int r = 0; r < l; ++r)
    for (int c = 0; c < m; ++c) sys.D(r, c) = feedthrough ? normal(rng) : 0.0;
  return sys;
}

inline Eigen::MatrixXd WhiteNoise(Eigen::Index samples, Eigen::Index channels, std::uint64_t seed, double sd = 1.0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, sd);
  Eigen::MatrixXd w(samples, channels);
  for (Eigen::Index t = 0; t < samples; ++t)
    for (Eigen::Index c = 0; c < channels; ++c) w(t, c) = normal(rng);
  return w;
}

// The largest relative eigenvalue error after nearest pairing, relative to each true modulus.
inline double RelativeEigenvalueError(const Eigen::MatrixXd& estimated, const Eigen::MatrixXd& truth) {
  const Eigen::VectorXcd et = SortedEigenvalues(truth);
  const double smallest = et.cwiseAbs().minCoeff();
  return EigenvalueMatchError(estimated, truth) / smallest;
}

// max_k ||h_k(est) - h_k(true)||_F / max_k ||h_k(true)||_F over the first `count` Markov parameters.
inline double RelativeMarkovError(const StateSpaceModel& estimated, const StateSpaceModel& truth, int count) {
  const auto he = MarkovParameters(estimated, count);
  const auto ht = MarkovParameters(truth, count);
  double worst = 0.0;
  double scale = 0.0;
  for (int k = 0; k < count; ++k) {
    worst = std::max(worst, (he[k] - ht[k]).norm());
    scale = std::max(scale, ht[k].norm());
  }
  return worst / scale;
}

}  // namespace vodoe::estimation::testing
