// A VO error given by its power spectral density: a stationary Gaussian process per axis whose
// PSD is a table over frequency (log-log interpolated), for errors that the fundamental noises of
// eq. 2.19 cannot describe — the smoothed estimates of VIO, whose Allan deviation rises with slope
// ≈ +½ … +1 at short τ and turns over at a few seconds (issue 21) — and a flight-to-flight
// variation of its level, so that simulated trials spread as logged trials of one condition do.
//
//   SpectralErrorModel m;  m.frequencies = {...};  m.psd = {{...}, {...}, {...}};
//   m.variation_frequencies = {0.1, 1.0};  m.variation_sd = {{0.3, 0.1}, …};  // between flights
//   m.Validate();
//   Eigen::MatrixX3d e = GenerateSpectralError(m, /*rate=*/20.0, /*samples=*/1350, key);
//   double avar = SpectralAllanVariance(m, /*axis=*/0, /*tau=*/1.6, /*rate=*/20.0);
//
// Convention (that of sim/vo_error/noise_coefficients.h, IEEE Std 952): S(f) is the two-sided
// density, so a series sampled at f_s has per-sample variance ∫_{−f_s/2}^{f_s/2} S df and white
// noise S = N² has σ²(τ) = N²/τ. Between table points S is interpolated linearly in log S over
// log f; below the first and above the last point it is held at the end value.
//
// Generation (spectral synthesis on a circulant of M ≥ 2n points, Percival & Walden 1993 §7.8):
// x_j = Re Σ_k c_k e^{2πi jk/M} over k = 1 … M/2 with independent complex Gaussian c_k of
// E|c_k|² = 2 S(f_k) Δf (k < M/2), Δf = f_s/M, and the first n samples kept; the sample mean is
// left at 0 (k = 0 omitted: the Allan variance and every alignment ignore it).
//
// Flight-to-flight variation (a hierarchical model): each flight's PSD on axis a is
// S_a(f) · exp(2 u_a(f) − 2 v_a(f)), where the log-amplitude u_a is linear in log f between the
// nodes `variation_frequencies` (held beyond the first and last) with values z·sd drawn per flight,
// axis and node (z ~ N(0, 1) independent), and v_a(f) = Var u_a(f), so that the mean PSD over
// flights is the table's: real trials of one condition differ more at some τ than at others (a
// relocalisation changes the drift, not the jitter), which one amplitude for all τ cannot give.
// With variation_dof ν > 0 the values are Student-t (see the field) and v stays the normal
// variance (a t has no finite mean of e^{2u}), so the median flight is where it is for ν = 0.
//
// Why the sampling spread takes part (variation_sampling_sd = s_s at the logged duration T_0):
// what n logged trials estimate is the whole spread of a flight's ln σ²(τ) about the condition's
// mean, Var = 4 sd_u² + V_s (level variation plus the Allan estimate's own sampling variance V_s =
// 4 s_s²), with n − 1 degrees of freedom. The predictive law of a new flight is then Student-t
// for the whole deviation (normal theory, unknown mean and variance): given the flight's χ²_ν
// draw w = ν/χ²_ν, the deviation is normal with variance w · Var. The synthesis adds V_s by
// itself, so the node value's variance is w sd² + (w − 1) s_s² (T_0/T) (floored at 0; the
// sampling variance of an Allan point falls as 1/T), which is w sd² without the sampling term and
// sd² at w = 1. Without it the t tails widen only the level part: when sampling is most of the
// spread the 90 % band of 5 trials comes out ≈ 1.3× too narrow (t₄'s 2.13 against 1.64).
//
// Allan variance in closed form for the sampled process (τ = m/f_s): the m-sample average has
// gain sin²(πfτ)/(m sin(πf/f_s))², the difference of consecutive averages 4 sin²(πfτ), so
//   σ²(τ) = 4 ∫₀^{f_s/2} S(f) sin⁴(πfτ) / (m sin(πf/f_s))² df,
// which tends to IEEE 952's 4∫ S sin⁴(πfτ)/(πfτ)² df as f_s → ∞; evaluated by the trapezoid rule on
// a log-spaced grid fine enough for the integrand's oscillation.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim/random_stream.h"

namespace vodoe::sim {

struct SpectralErrorModel {
  std::vector<double> frequencies;          // Hz, increasing, > 0
  std::array<std::vector<double>, 3> psd;   // m²/Hz per axis (x, y, z), one value per frequency, > 0
  std::vector<double> variation_frequencies;       // Hz, increasing; empty: no variation
  std::array<std::vector<double>, 3> variation_sd; // per axis, one sd ≥ 0 per node
  // Degrees of freedom ν of the variation's scale: 0 draws the node values as z·sd; ν > 0 as
  // z·sd·√(ν/χ²_ν), one χ²_ν per flight — Student's t, the predictive law of a new flight when the
  // sd itself was estimated from ν + 1 trials (a few trials understate the spread as often as not).
  int variation_dof = 0;
  // The sd of the log-amplitude that sampling alone gives a flight of `sampling_duration` seconds
  // at each node (per axis; empty: not given). With ν > 0 it lets the scale's uncertainty widen
  // the whole spread of a new flight, not only its flight-to-flight part (see Generation below).
  std::array<std::vector<double>, 3> variation_sampling_sd;
  double variation_sampling_duration = 0.0;  // s, > 0 when variation_sampling_sd is given

  // Throws std::invalid_argument naming the first bad entry (sizes, order, non-finite or
  // non-positive values).
  void Validate() const;
  // S(f) of one axis, log-log interpolated, held at the ends.
  double PsdAt(int axis, double frequency) const;
};

// n samples per axis at `rate` Hz; keys: substream 0 draws the variation (axis by axis, node by
// node), 1 + axis the axis' Fourier coefficients. Throws std::invalid_argument for a non-positive rate.
Eigen::MatrixX3d GenerateSpectralError(const SpectralErrorModel& m, double rate, Eigen::Index n, const StreamKey& key);

// The log-amplitude u_a(f) of one flight given its node values (z·sd), and its variance v_a(f).
double VariationAt(const SpectralErrorModel& m, const std::vector<double>& node_values, double frequency);
double VariationVariance(const SpectralErrorModel& m, int axis, double frequency);

// The closed form above: the mean over flights (the variation's factor has mean 1).
double SpectralAllanVariance(const SpectralErrorModel& m, int axis, double tau, double rate);

}  // namespace vodoe::sim
