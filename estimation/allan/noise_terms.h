// The noise terms of the thesis (section 2.1.2): their PSDs (eq. 2.9, 2.12, 2.16, 2.18, 2.19),
// their closed-form Allan variances (eq. 2.7, 2.10, 2.13, 2.17 and R²τ²/2), and the Allan
// variance of any PSD by the integral transform eq. 2.4, against which each closed form is
// checked.
//
// Units and convention (DESIGN.md): S(f) as in eq. 2.19, for f ≥ 0, with eq. 2.4's factor 4
// (IEEE Std 952-1997, Annex C): a white term S = N² has σ²(τ) = N²/τ, so white samples of standard
// deviation s at rate fs have N = s/√fs. For the Gauss–Markov term (eq. 2.15) Q_B is the intensity
// of the driving noise in the same convention; its stationary variance is Q_B·T_B/2.
//
//   NoiseTerms t{.n = 2e-4, .k = 5e-3, .t_b = 20.0, .q_b = 1e-6};
//   double avar = ModelAvar(t, 4.0);                      // closed forms, summed
//   double same = AvarFromPsd([&](double f) { return ModelPsd(t, f); }, 4.0);   // eq. 2.4
//
// The rate ramp's PSD R²/(2πf)³ (eq. 2.18) makes the integral eq. 2.4 diverge logarithmically at
// f → 0 (an f⁻³ spectrum has no finite Allan variance; IEEE 952 derives R²τ²/2 from the
// deterministic ramp R·t instead), so that term is checked against a ramp, not against eq. 2.4.
#pragma once

#include <functional>
#include <limits>

namespace vodoe::estimation {

// The coefficients of eq. 2.19, plus the bias-instability term of eq. 2.12 (not part of the
// thesis' fitted models; b = 0 or f0 = 0 leaves it out). A zero coefficient leaves its term out.
struct NoiseTerms {
  double n = 0.0;    // white noise (ARW) N: S = N²
  double k = 0.0;    // rate random walk K: S = (K / 2πf)²
  double t_b = 0.0;  // Gauss–Markov time constant T_B, s (> 0 when q_b > 0)
  double q_b = 0.0;  // Gauss–Markov intensity Q_B: S = Q_B / (T_B⁻² + (2πf)²)
  double r = 0.0;    // rate ramp R: S = R² / (2πf)³
  double b = 0.0;    // bias instability B: S = B² / (2πf) for f < f0
  double f0 = 0.0;   // bias-instability cut-off frequency, Hz
};

// eq. 2.7 squared: N² / τ.
double WhiteNoiseAvar(double n, double tau);
// eq. 2.10 squared: K² τ / 3.
double RandomWalkAvar(double k, double tau);
// eq. 2.13 (the thesis writes σ_B but the bracket is the variance): with x = π f0 τ,
//   (2B²/π) [ln 2 − sin³x (sin x + 4x cos x) / (2x²) + Ci(2x) − Ci(4x)].
double BiasInstabilityAvar(double b, double f0, double tau);
// eq. 2.17 squared: (Q_B T_B² / τ) [1 − (T_B / 2τ)(3 − 4 e^{−τ/T_B} + e^{−2τ/T_B})]; the bracket is
// summed as its Taylor series for τ/T_B < 0.5, where the closed form cancels.
double GaussMarkovAvar(double t_b, double q_b, double tau);
// R² τ² / 2.
double RateRampAvar(double r, double tau);
// The sum of the closed forms of every term present in `terms`.
double ModelAvar(const NoiseTerms& terms, double tau);

// eq. 2.19 (+ eq. 2.12 when b, f0 > 0) at f > 0.
double ModelPsd(const NoiseTerms& terms, double f);

// The cosine integral Ci(x) = −∫_x^∞ cos t / t dt (eq. 2.14), x > 0. Boost.Math has no Ci, so it
// is computed from Boost's quadrature: Ci(x) = γ + ln x + ∫₀ˣ (cos t − 1)/t dt (Gauss–Kronrod) for
// x ≤ 4, and for x > 4 from the contour rotation t = x + is,
//   Ci(x) = sin x ∫₀^∞ x e^{−s}/(x² + s²) ds − cos x ∫₀^∞ s e^{−s}/(x² + s²) ds   (exp-sinh).
// Throws std::domain_error for x ≤ 0.
double CosineIntegral(double x);

// eq. 2.4: σ²(τ) = 4 ∫₀^{f_max} S(f) sin⁴(πfτ)/(πfτ)² df, by Gauss–Kronrod over each half period
// of sin²(πfτ) up to u = πfτ = 64π, then (for f_max = ∞) the tail with sin⁴ = 3/8 − cos 2u/2 +
// cos 4u/8: the mean part by exp-sinh, the oscillating parts by Boost's Ooura Fourier integrals.
// `breakpoint` (Hz, optional) is a frequency where S jumps (e.g. f0 of eq. 2.12).
double AvarFromPsd(const std::function<double(double)>& psd, double tau,
                   double f_max = std::numeric_limits<double>::infinity(), double breakpoint = 0.0);

}  // namespace vodoe::estimation
