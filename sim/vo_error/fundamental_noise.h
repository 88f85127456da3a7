// The generator of the fundamental noises of one axis of the VO error (eq. 2.19): white (N),
// rate random walk (K), first-order Gauss-Markov (T_B, Q_B) and rate ramp (R), summed.
//
//   FundamentalNoise noise(coefficients, /*sample_rate=*/15.0, key);   // one axis
//   double e = noise.Next();                                           // the next sample
//
// Each sample is the exact average over its sample interval h = 1/rate of the continuous-time
// process (as a rate gyro's sample is), generated from the exact joint Gaussian law of (state at
// the interval's end, interval average) given the state at its start. The Allan variance of the
// samples at τ = m h is then exactly the continuous closed form of
// sim/vo_error/noise_coefficients.h at every m, with no discretisation bias:
//   white:  a = N ξ / √h;
//   RRW:    Ω' = Ω + K √h ξ₁,  a = Ω + K (√h/2 ξ₁ + √(h/12) ξ₂);
//   GM:     z' = φ z + w₁,  a = z T_B (1 − φ)/h + w₂,  φ = e^{−h/T_B}, (w₁, w₂) with the exact
//           covariance of the integrals of eq. 2.15 (see fundamental_noise.cc);
//   ramp:   a = ±R (t + h/2), a deterministic ramp of random sign (IEEE Std 952 treats the rate
//           ramp as deterministic; its Allan variance R²τ²/2 is that of eq. 2.19's f⁻³ term).
// The random walk starts at 0, the Gauss-Markov state in its stationary law N(0, Q_B T_B/2).
// Each term draws from its own substream (key.substream·8 + term), so switching one term off
// leaves the others' samples unchanged.
#pragma once

#include "sim/random_stream.h"
#include "sim/vo_error/noise_coefficients.h"

namespace vodoe::sim {

class FundamentalNoise {
 public:
  // Throws std::invalid_argument if the rate is not positive or a Gauss-Markov term has a
  // non-positive T_B or Q_B (apply the policy of coefficient_model.h first).
  FundamentalNoise(const NoiseCoefficients& coefficients, double sample_rate, const StreamKey& key);

  double Next();
  // The four parts of the next sample (white, random walk, Gauss-Markov, ramp); Next() is their sum.
  void NextTerms(double terms[4]);

 private:
  NoiseCoefficients c_;
  double h_;
  RandomStream white_, walk_, markov_, ramp_;
  double white_std_ = 0.0;
  double walk_state_ = 0.0, walk_step_ = 0.0, walk_mid_ = 0.0, walk_extra_ = 0.0;
  double gm_state_ = 0.0, gm_phi_ = 0.0, gm_gain_ = 0.0, gm_l11_ = 0.0, gm_l21_ = 0.0, gm_l22_ = 0.0;
  double ramp_slope_ = 0.0;
  long long index_ = 0;
};

}  // namespace vodoe::sim
