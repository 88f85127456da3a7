#include "sim/vo_error/noise_coefficients.h"

#include <cmath>
#include <numbers>

namespace vodoe::sim {

double NoisePsd(const NoiseCoefficients& c, double f) {
  const double w = 2.0 * std::numbers::pi * f;
  double s = c.N * c.N;
  if (c.K != 0.0) s += (c.K / w) * (c.K / w);
  if (c.R != 0.0) s += c.R * c.R / (w * w * w);
  if (c.HasGaussMarkov()) s += c.Q_B / (1.0 / (c.T_B * c.T_B) + w * w);
  return s;
}

double NoiseAllanVariance(const NoiseCoefficients& c, double tau) {
  double v = c.N * c.N / tau + c.K * c.K * tau / 3.0 + c.R * c.R * tau * tau / 2.0;
  if (c.HasGaussMarkov()) {
    const double x = tau / c.T_B;
    v += c.Q_B * c.T_B * c.T_B / tau *
         (1.0 - (3.0 - 4.0 * std::exp(-x) + std::exp(-2.0 * x)) / (2.0 * x));  // eq. 2.17 squared
  }
  return v;
}

}  // namespace vodoe::sim
