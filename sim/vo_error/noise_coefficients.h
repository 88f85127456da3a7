// The five coefficients of the fundamental noises of one axis of the VO error (thesis eq. 2.19)
// and their closed forms: the one-sided PSD
//   S(f) = N² + (K / 2πf)² + Q_B / ((1/T_B)² + (2πf)²) + R² / (2πf)³             (eq. 2.19)
// and the Allan variance of the error treated as rate data (τ in s)
//   σ²(τ) = N²/τ + K²τ/3 + (Q_B T_B²/τ)[1 − T_B/(2τ)(3 − 4e^{−τ/T_B} + e^{−2τ/T_B})] + R²τ²/2
// (white noise eq. 2.7, rate random walk eq. 2.10, Gauss-Markov eq. 2.17, rate ramp IEEE 952).
//
// Units, with the error in metres read as rate data: N in m·√s, K in m/√s, T_B in s, Q_B in
// m²/s (the intensity of the white noise driving the Gauss-Markov state, eq. 2.15), R in m/s.
// S(f) is the density in which white noise of level N² has σ²(τ) = N²/τ, i.e. per-sample
// variance N²·fs: the convention of eq. 2.7 and IEEE Std 952's σ² = 4∫₀^∞ S sin⁴(πfτ)/(πfτ)² df.
#pragma once

#include <array>

namespace vodoe::sim {

struct NoiseCoefficients {
  double N = 0.0;    // white noise
  double K = 0.0;    // rate random walk
  double T_B = 0.0;  // Gauss-Markov correlation time, s (0 with Q_B = 0: no Gauss-Markov term)
  double Q_B = 0.0;  // Gauss-Markov driving-noise intensity
  double R = 0.0;    // rate ramp

  bool HasGaussMarkov() const { return T_B != 0.0 || Q_B != 0.0; }
};

using AxisNoiseCoefficients = std::array<NoiseCoefficients, 3>;  // x, y, z

// eq. 2.19.
double NoisePsd(const NoiseCoefficients& c, double frequency);
// The Allan variance of the continuous-time model at averaging time tau (s).
double NoiseAllanVariance(const NoiseCoefficients& c, double tau);

// The names of the coefficients in messages and files, in this order: N, K, T_B, Q_B, R.
inline constexpr std::array<const char*, 5> kNoiseCoefficientNames = {"N", "K", "T_B", "Q_B", "R"};
inline constexpr std::array<const char*, 3> kAxisNames = {"x", "y", "z"};

}  // namespace vodoe::sim
