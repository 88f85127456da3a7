// The covariance matrix of the Allan-variance estimates at the τ of one grid, for a Gaussian
// series made of the noise terms of the thesis' model (white N, rate random walk K,
// Gauss–Markov T_B/Q_B, and the rate ramp R taken as a deterministic ramp R·t, as IEEE Std 952
// derives R²τ²/2): what the noise-term fit needs to give honest standard errors, since the
// estimates at neighbouring τ share most of their data and are strongly correlated (on the
// octave grid of the overlapping estimator the correlation of neighbours is 0.5–0.9).
//
// Model. The samples y_i (rate data, i = 0 … N−1 at fs) are the discrete processes the simulator
// and tests/estimation/allan_simulated_noise.h generate: white with per-sample variance N²·fs, a
// random walk with step variance K²/fs, an AR(1) Gauss–Markov term with φ = e^{−1/(fs T_B)} and
// stationary variance Q_B·T_B/2, plus R·i/fs. One term of the estimator at averaging factor m is
//   ξ_k = (S_{k+2m} − 2 S_{k+m} + S_k) / m,   S_k = Σ_{i<k} y_i,        σ̂²(m) = Σ_k ξ_k² / (2n),
// over k = 0 … n−1 (overlapping) or k = 0, m, 2m, … (non-overlapping). The second difference
// annihilates polynomials of degree ≤ 1 in k, so the covariance of two such terms follows from
// the generalised covariance K_S of S (Matheron's intrinsic random functions of order 1; Chilès &
// Delfiner, Geostatistics, 2nd ed. 2012, §4.3):
//   Cov(ξ^{(i)}_k, ξ^{(j)}_l) = c_ij(l − k) = (1/(m_i m_j)) Σ_{p,q∈{0,1,2}} W_p W_q K_S(l − k + q m_j − p m_i),
// W = (1, −2, 1), with the K_S of each term (from ∇²K_S = −K_y, K_y = −γ/2, γ the variogram):
//   white        K_S(h) = −s²|h|/2                                  (s² = N² fs)
//   random walk  K_S(h) = q (|h|³ − |h|)/12                          (q = K²/fs)
//   Gauss–Markov K_S(h) = −σ²|h|(1+φ)/(2(1−φ)) + σ² φ(1 − φ^{|h|})/(1−φ)²   (σ² = Q_B T_B/2)
// For Gaussian ξ (Isserlis' theorem) with the ramp's mean μ_i = R τ_i of every ξ^{(i)},
//   Cov(σ̂²_i, σ̂²_j) = [2 Σ_{k,l} c_ij(d_kl)² + 4 μ_i μ_j Σ_{k,l} c_ij(d_kl)] / (4 n_i n_j).
// This is the exact finite-sample covariance (no large-n or EDF approximation):
// tests/estimation/allan_covariance_test.cc checks it against the brute-force 2 tr(A_i Σ A_j Σ)
// + 4 μᵀA_i Σ A_j μ of the quadratic forms (to 1e-9) and against Monte Carlo series. (Its
// diagonal is 2σ⁴/EDF; the Greenhall–Riley EDF of allan_confidence.h, an approximation at
// small m, differs from it by up to 17 % at m = 1 for white noise and agrees from m ≈ 64.) The same quadratic-form covariance is what the GMWM of Guerrier et al. (J. Amer.
// Statist. Assoc. 108, 2013, "Wavelet variance based estimation for composite stochastic
// processes") uses to weight a fit of wavelet (Haar = Allan) variances; there it is estimated
// from the data, here it is computed from the fitted model (a parametric plug-in), which needs
// no resampling and no choice of block length.
//
// Cost: inside the overlap of two terms' windows c comes from a table of the second difference
// of K_S at the larger factor (three lookups a lag, summed four lags at a time in double-double,
// second_difference_lags.h); outside it from the closed-form geometric tail of the Gauss–Markov
// term (the white and random-walk parts vanish exactly). The overlapping estimator costs
// O(m_i + m_j) per pair of τ — ~30 ms of one core for the 19 τ of a 10^6-sample octave grid
// (bench/allan_bench.cc, BM_AllanCovarianceNkgm); the non-overlapping one costs O(n_i n_j).
//
//   Eigen::MatrixXd c = AllanCovariance(fit.terms, r);   // r: the AllanResult that was fitted
//   double se_avar_0 = std::sqrt(c(0, 0));
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "estimation/allan/allan_variance.h"
#include "estimation/allan/noise_terms.h"

namespace vodoe::estimation {

// Above this many samples the covariance is not computed (AllanCovarianceAvailable is false):
// the tables and sums grow as N per pair of τ, and for the non-overlapping estimator as
// (N/m_i)(N/m_j). The noise fit then falls back to independent τ (noise_fit.h, se_method).
inline constexpr std::int64_t kAllanCovarianceMaxLength = 4'000'000;
inline constexpr std::int64_t kAllanCovarianceMaxNonOverlappingLength = 40'000;

// Whether AllanCovariance supports this estimator and length (overlapping or non-overlapping,
// length within the limits above).
bool AllanCovarianceAvailable(AllanEstimator estimator, std::int64_t length);

// The covariance of the estimates at averaging factors `m` (τ = m/fs) of a series of `length`
// samples at `rate_hz` whose noise is `terms` (b, f0 ignored). Throws std::invalid_argument for a
// modified estimator, an m outside 1 … MaxAveragingFactor, a non-positive rate, T_B ≤ 0 with
// Q_B > 0, or a length beyond the limits above.
Eigen::MatrixXd AllanCovariance(const NoiseTerms& terms, double rate_hz, std::int64_t length,
                                const std::vector<std::int64_t>& m, AllanEstimator estimator);
// The same for the grid of an estimate already computed (its rate, length, m and estimator).
Eigen::MatrixXd AllanCovariance(const NoiseTerms& terms, const AllanResult& result);

// n² / Σ_ij ρ_ij², the effective number of independent estimates among n correlated ones (the
// participation ratio of the correlation matrix ρ; Bayley & Hammersley, J. R. Statist. Soc.
// Suppl. 8, 1946): n for independent estimates, 1 for perfectly correlated ones.
double EffectiveCount(const Eigen::MatrixXd& covariance);

}  // namespace vodoe::estimation
