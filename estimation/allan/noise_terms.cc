#include "estimation/allan/noise_terms.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <boost/math/constants/constants.hpp>
#include <boost/math/quadrature/exp_sinh.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/quadrature/ooura_fourier_integrals.hpp>

namespace vodoe::estimation {

namespace {

constexpr double kPi = boost::math::constants::pi<double>();
// Below this τ/T_B the Gauss–Markov bracket is summed as a series (see the header).
constexpr double kGaussMarkovSeriesBelow = 0.5;
// Ci: quadrature of (cos t − 1)/t up to here, the rotated contour beyond.
constexpr double kCiSplit = 4.0;
// eq. 2.4: half periods of sin²u integrated one by one before the tail formula takes over.
constexpr int kHalfPeriods = 64;
// With a finite f_max every half period up to it is integrated; more than this is refused.
constexpr int kMaxHalfPeriods = 200000;

double GaussKronrod(const std::function<double(double)>& f, double a, double b) {
  return boost::math::quadrature::gauss_kronrod<double, 31>::integrate(f, a, b, 10, 1e-13);
}

}  // namespace

double WhiteNoiseAvar(double n, double tau) { return n * n / tau; }

double RandomWalkAvar(double k, double tau) { return k * k * tau / 3.0; }

double RateRampAvar(double r, double tau) { return r * r * tau * tau / 2.0; }

double GaussMarkovAvar(double t_b, double q_b, double tau) {
  if (q_b == 0.0) return 0.0;
  if (!(t_b > 0.0)) {
    std::ostringstream msg;
    msg << "The Gauss-Markov time constant T_B = " << t_b << " s must be positive (eq. 2.17).";
    throw std::invalid_argument(msg.str());
  }
  const double x = tau / t_b;
  double bracket = 0.0;
  if (x < kGaussMarkovSeriesBelow) {
    // 1 − (3 − 4e^{−x} + e^{−2x})/(2x) = Σ_{j≥3} (−1)^{j+1} (2^j − 4) x^{j−1} / (2 j!)
    double term_power = x * x;  // x^{j−1}
    double factorial = 6.0;     // j!
    double two_j = 8.0;
    for (int j = 3; j < 40; ++j) {
      const double term = ((j + 1) % 2 == 0 ? 1.0 : -1.0) * (two_j - 4.0) * term_power / (2.0 * factorial);
      bracket += term;
      if (std::abs(term) < 1e-18 * std::abs(bracket)) break;
      term_power *= x;
      factorial *= (j + 1);
      two_j *= 2.0;
    }
  } else {
    bracket = 1.0 - (-4.0 * std::expm1(-x) + std::expm1(-2.0 * x)) / (2.0 * x);
  }
  return q_b * t_b * t_b / tau * bracket;  // eq. 2.17
}

double CosineIntegral(double x) {
  if (!(x > 0.0)) {
    std::ostringstream msg;
    msg << "The cosine integral Ci(x) is defined for x > 0; got x = " << x << ".";
    throw std::domain_error(msg.str());
  }
  if (x <= kCiSplit) {
    const double integral = GaussKronrod([](double t) { return t == 0.0 ? 0.0 : (std::cos(t) - 1.0) / t; }, 0.0, x);
    return boost::math::constants::euler<double>() + std::log(x) + integral;
  }
  boost::math::quadrature::exp_sinh<double> integrator;
  const double f = integrator.integrate([x](double s) { return x * std::exp(-s) / (x * x + s * s); }, 0.0,
                                        std::numeric_limits<double>::infinity());
  const double g = integrator.integrate([x](double s) { return s * std::exp(-s) / (x * x + s * s); }, 0.0,
                                        std::numeric_limits<double>::infinity());
  return f * std::sin(x) - g * std::cos(x);
}

double BiasInstabilityAvar(double b, double f0, double tau) {
  if (b == 0.0 || f0 == 0.0) return 0.0;
  const double x = kPi * f0 * tau;
  const double s = std::sin(x);
  const double bracket = std::log(2.0) - s * s * s / (2.0 * x * x) * (s + 4.0 * x * std::cos(x)) +
                         CosineIntegral(2.0 * x) - CosineIntegral(4.0 * x);
  return 2.0 * b * b / kPi * bracket;  // eq. 2.13
}

double ModelAvar(const NoiseTerms& t, double tau) {
  return WhiteNoiseAvar(t.n, tau) + RandomWalkAvar(t.k, tau) + GaussMarkovAvar(t.t_b, t.q_b, tau) +
         RateRampAvar(t.r, tau) + BiasInstabilityAvar(t.b, t.f0, tau);
}

double ModelPsd(const NoiseTerms& t, double f) {
  const double w = 2.0 * kPi * f;
  double s = t.n * t.n + (t.k / w) * (t.k / w) + t.r * t.r / (w * w * w);  // eq. 2.19
  if (t.q_b != 0.0) s += t.q_b / (1.0 / (t.t_b * t.t_b) + w * w);
  if (t.b != 0.0 && f < t.f0) s += t.b * t.b / w;  // eq. 2.12
  return s;
}

double AvarFromPsd(const std::function<double(double)>& psd, double tau, double f_max, double breakpoint) {
  // u = π f τ: σ² = (4/(πτ)) ∫ S(u/(πτ)) sin⁴u / u² du.
  const double scale = kPi * tau;
  auto integrand = [&](double u) {
    if (u == 0.0) return 0.0;
    const double s = std::sin(u);
    return psd(u / scale) * (s * s * s * s) / (u * u);
  };
  const double u_max = f_max * scale;
  // Whole half periods up to 64π, or up to u_max when f_max is finite (then no tail is needed).
  const double u_split = std::isinf(u_max) ? kHalfPeriods * kPi : u_max;
  if (u_split > kMaxHalfPeriods * kPi) {
    std::ostringstream msg;
    msg << "AvarFromPsd: f_max = " << f_max << " Hz at tau = " << tau << " s spans more than " << kMaxHalfPeriods
        << " half periods of the Allan kernel; integrate to infinity or lower f_max.";
    throw std::invalid_argument(msg.str());
  }
  std::vector<double> knots;
  for (int k = 0; k * kPi < u_split; ++k) knots.push_back(k * kPi);
  knots.push_back(u_split);
  // Geometric knots in the first half period resolve knees of S far below 1/τ (e.g. a
  // Gauss–Markov corner 1/(2π T_B) with T_B ≫ τ).
  for (double u = kPi / 10.0; u > 1e-14 * kPi; u /= 10.0) knots.push_back(std::min(u, u_split));
  if (breakpoint > 0.0 && breakpoint * scale < u_split) knots.push_back(breakpoint * scale);
  std::sort(knots.begin(), knots.end());
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < knots.size(); ++i) {
    if (knots[i + 1] > knots[i]) sum += GaussKronrod(integrand, knots[i], knots[i + 1]);
  }
  if (u_max > u_split) {
    if (breakpoint * scale > u_split) {
      throw std::invalid_argument("AvarFromPsd: a PSD breakpoint beyond 64 half periods of the Allan kernel needs a finite f_max.");
    }
    // Tail from U = 64π: sin⁴u = 3/8 − cos(2u)/2 + cos(4u)/8, and cos(2U) = cos(4U) = 1.
    const double u0 = u_split;
    auto g = [&](double u) { return psd(u / scale) / (u * u); };
    boost::math::quadrature::exp_sinh<double> mean_part;
    const double mean = mean_part.integrate(g, u0, std::numeric_limits<double>::infinity());
    auto shifted = [&](double t) { return g(u0 + t); };
    boost::math::quadrature::ooura_fourier_cos<double> fourier(1e-12);
    const double c2 = fourier.integrate(shifted, 2.0).first;
    const double c4 = fourier.integrate(shifted, 4.0).first;
    sum += 0.375 * mean - 0.5 * c2 + 0.125 * c4;
  }
  return 4.0 / scale * sum;  // eq. 2.4
}

}  // namespace vodoe::estimation
