// Test support for the Allan-variance suites: a small generator of rate-type series with known
// noise terms (white N, rate random walk K, Gauss–Markov T_B/Q_B, rate ramp R), written here on
// std::mt19937_64 so that estimation/ tests depend on nothing of sim/, and the exact expected
// Allan variance of that discrete generator (from its variogram, no estimator code involved).
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "estimation/allan/allan_variance.h"

namespace vodoe::estimation::testing {

// Continuous-time terms in the units of eq. 2.19 (white intensity N² gives σ² = N²/τ).
struct SimulatedTerms {
  double n = 0.0;    // white, per-sample std N·√fs
  double k = 0.0;    // rate random walk: b_{i+1} = b_i + K √Δt w
  double t_b = 1.0;  // Gauss–Markov time constant, s
  double q_b = 0.0;  // Gauss–Markov driving intensity; stationary variance Q_B T_B / 2
  double r = 0.0;    // rate ramp: R t
};

inline Eigen::VectorXd SimulateRateSeries(const SimulatedTerms& t, double rate_hz, Eigen::Index length,
                                          std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  const double dt = 1.0 / rate_hz;
  const double phi = std::exp(-dt / t.t_b);
  const double gm_var = t.q_b * t.t_b / 2.0;
  const double gm_step = std::sqrt(gm_var * (1.0 - phi * phi));
  double walk = 0.0;
  double gm = std::sqrt(gm_var) * normal(rng);  // start in the stationary distribution
  Eigen::VectorXd y(length);
  for (Eigen::Index i = 0; i < length; ++i) {
    y[i] = t.n * std::sqrt(rate_hz) * normal(rng) + walk + gm + t.r * static_cast<double>(i) * dt;
    walk += t.k * std::sqrt(dt) * normal(rng);
    gm = phi * gm + gm_step * normal(rng);
  }
  return y;
}

// The weights of one term of the estimator on the samples: ξ = Σ w_i y_i, σ² = E[ξ²]/2.
inline std::vector<double> EstimatorWeights(AllanEstimator estimator, std::int64_t m) {
  const double md = static_cast<double>(m);
  if (estimator != AllanEstimator::kModified) {
    std::vector<double> w(static_cast<std::size_t>(2 * m));
    for (std::int64_t i = 0; i < m; ++i) {
      w[static_cast<std::size_t>(i)] = -1.0 / md;
      w[static_cast<std::size_t>(i + m)] = 1.0 / md;
    }
    return w;
  }
  std::vector<double> w(static_cast<std::size_t>(3 * m - 1), 0.0);
  for (std::int64_t j = 0; j < m; ++j) {  // (1/m) Σ_j (ȳ_{j+m} − ȳ_j)
    for (std::int64_t i = 0; i < m; ++i) {
      w[static_cast<std::size_t>(j + i)] -= 1.0 / (md * md);
      w[static_cast<std::size_t>(j + m + i)] += 1.0 / (md * md);
    }
  }
  return w;
}

// The exact E[σ̂²] of the generator: −¼ Σ_ab w_a w_b γ(a − b) with the variogram γ of the
// stochastic part (the weights sum to zero), plus the ramp's deterministic (Σ w_i R t_i)²/2.
// The lag sums c(h) = Σ_a w_a w_{a+h} are closed-form for the two-cluster weights (O(m)) and
// summed directly for the modified estimator (O(m²); use it for small m only).
inline double ExpectedAvar(const SimulatedTerms& t, double rate_hz, AllanEstimator estimator, std::int64_t m) {
  const std::vector<double> w = EstimatorWeights(estimator, m);
  const double dt = 1.0 / rate_hz;
  const double phi = std::exp(-dt / t.t_b);
  const double gm_var = t.q_b * t.t_b / 2.0;
  const std::int64_t len = static_cast<std::int64_t>(w.size());
  const double md = static_cast<double>(m);
  double s = 0.0;
  double ramp = 0.0;
  for (std::int64_t h = 0; h < len; ++h) {
    const double hd = static_cast<double>(h);
    const double gamma =
        (h == 0 ? 0.0 : 2.0 * t.n * t.n * rate_hz) + t.k * t.k * dt * hd + 2.0 * gm_var * (1.0 - std::pow(phi, hd));
    double c = 0.0;
    if (estimator == AllanEstimator::kModified) {
      for (std::int64_t a = 0; a + h < len; ++a) c += w[static_cast<std::size_t>(a)] * w[static_cast<std::size_t>(a + h)];
    } else {
      c = (h <= m ? 2.0 * (md - hd) - hd : -(2.0 * md - hd)) / (md * md);
    }
    s += (h == 0 ? 1.0 : 2.0) * c * gamma;
    ramp += w[static_cast<std::size_t>(h)] * t.r * hd * dt;
  }
  return -0.25 * s + 0.5 * ramp * ramp;
}

// VODOE_TEST_QUICK=1 (the sanitizer preset) asks for small Monte Carlo sizes.
inline bool QuickMode() {
  const char* q = std::getenv("VODOE_TEST_QUICK");
  return q != nullptr && q[0] == '1';
}

}  // namespace vodoe::estimation::testing
