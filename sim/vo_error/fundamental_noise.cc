#include "sim/vo_error/fundamental_noise.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace vodoe::sim {

namespace {
StreamKey TermKey(StreamKey key, std::uint32_t term) {
  key.substream = key.substream * 8 + term;
  return key;
}
}  // namespace

FundamentalNoise::FundamentalNoise(const NoiseCoefficients& c, double rate, const StreamKey& key)
    : c_(c), h_(1.0 / rate), white_(TermKey(key, 0)), walk_(TermKey(key, 1)), markov_(TermKey(key, 2)),
      ramp_(TermKey(key, 3)) {
  if (!(rate > 0.0) || !std::isfinite(rate)) {
    std::ostringstream msg;
    msg << "The VO error sample rate " << rate << " Hz must be positive.";
    throw std::invalid_argument(msg.str());
  }
  const double h = h_;
  white_std_ = std::abs(c.N) / std::sqrt(h);
  walk_step_ = std::abs(c.K) * std::sqrt(h);
  walk_mid_ = 0.5 * walk_step_;
  walk_extra_ = std::abs(c.K) * std::sqrt(h / 12.0);
  if (c.HasGaussMarkov()) {
    if (!(c.T_B > 0.0) || !(c.Q_B > 0.0)) {
      std::ostringstream msg;
      msg << "The Gauss-Markov term needs T_B > 0 and Q_B > 0, found T_B = " << c.T_B << " and Q_B = " << c.Q_B
          << "; apply a non-positive-coefficient policy first.";
      throw std::invalid_argument(msg.str());
    }
    const double t = c.T_B, q = c.Q_B, x = h / t;
    const double one_minus_phi = -std::expm1(-x), one_minus_phi2 = -std::expm1(-2.0 * x);
    gm_phi_ = 1.0 - one_minus_phi;
    gm_gain_ = t * one_minus_phi / h;
    // w₁ = √Q ∫₀ʰ e^{−(h−s)/T} dW,  w₂ = (√Q/h) ∫₀ʰ T (1 − e^{−(h−s)/T}) dW:
    const double v1 = 0.5 * q * t * one_minus_phi2;
    const double c12 = (q * t * t / h) * (one_minus_phi - 0.5 * one_minus_phi2);
    const double v2 = (q * t * t * t / (h * h)) * (x - 2.0 * one_minus_phi + 0.5 * one_minus_phi2);
    gm_l11_ = std::sqrt(v1);
    gm_l21_ = c12 / gm_l11_;
    gm_l22_ = std::sqrt(std::max(0.0, v2 - gm_l21_ * gm_l21_));
    gm_state_ = std::sqrt(0.5 * q * t) * markov_.Normal();  // stationary start
  }
  if (c.R != 0.0) ramp_slope_ = (ramp_.Uniform() < 0.5 ? -1.0 : 1.0) * std::abs(c.R);
}

void FundamentalNoise::NextTerms(double terms[4]) {
  terms[0] = white_std_ > 0.0 ? white_std_ * white_.Normal() : 0.0;
  terms[1] = 0.0;
  if (walk_step_ > 0.0) {
    const double z1 = walk_.Normal(), z2 = walk_.Normal();
    terms[1] = walk_state_ + walk_mid_ * z1 + walk_extra_ * z2;
    walk_state_ += walk_step_ * z1;
  }
  terms[2] = 0.0;
  if (c_.HasGaussMarkov()) {
    const double z1 = markov_.Normal(), z2 = markov_.Normal();
    terms[2] = gm_state_ * gm_gain_ + gm_l21_ * z1 + gm_l22_ * z2;
    gm_state_ = gm_phi_ * gm_state_ + gm_l11_ * z1;
  }
  terms[3] = ramp_slope_ * (static_cast<double>(index_) + 0.5) * h_;
  ++index_;
}

double FundamentalNoise::Next() {
  double t[4];
  NextTerms(t);
  return t[0] + t[1] + t[2] + t[3];
}

}  // namespace vodoe::sim
