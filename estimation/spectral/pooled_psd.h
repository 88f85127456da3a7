// The power spectral density of an error process estimated from several series of one
// condition (the logged trials of a cell), as the table sim/vo_error/spectral_error.h
// generates from: log-spaced frequency bins, each the mean of every series' periodogram
// ordinates that fall in it.
//
//   PooledPsd p = EstimatePooledPsd({trial1, trial2, …}, {20.0, 20.0, …});
//   p.frequencies[i];  p.psd[i];   // Hz; m²/Hz, two-sided (noise_coefficients.h's convention)
//
// Each series x (rate f_s, n samples) is prewhitened by its first difference d_j = x_{j+1} − x_j
// — VIO position errors are red (S ∝ f^−2 … f^−3), and a taper alone leaks their low-frequency
// power into the high-frequency ordinates (Percival & Walden 1993, §6.5) —, d is centred, tapered
// with a Hann window w, and its periodogram P_d(f_k) = |Σ w_j d_j e^{−2πijk/L}|² / (f_s Σ w_j²),
// k = 1 … L/2, is recoloured by the difference filter's gain: P_x = P_d / (4 sin²(πf/f_s)).
// Limitation: the lowest ordinate (k = 1, f = 1/T) is too high where the spectrum is flat at the
// lowest frequencies (13× on white noise; 0.8× on a random walk, and close on red VIO errors).
// The ordinates of all series are averaged in bins of equal width in log f (bins_per_decade per
// decade, from the lowest ordinate to the highest Nyquist frequency); a bin's frequency is the
// geometric mean of its ordinates' and empty bins are left out. Averaging ordinates in the linear
// domain keeps the level unbiased; a bin of one ordinate per series has 2 × series degrees of
// freedom.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace vodoe::estimation {

struct PooledPsd {
  std::vector<double> frequencies;  // Hz, increasing
  std::vector<double> psd;          // two-sided density, unit²/Hz
  std::vector<int> ordinates;       // periodogram ordinates averaged in each bin
};

// Throws std::invalid_argument when no series is given, the sizes differ, a rate is not
// positive, a series has fewer than 16 samples or a non-finite value (naming the series).
PooledPsd EstimatePooledPsd(const std::vector<Eigen::VectorXd>& series, const std::vector<double>& rates,
                            int bins_per_decade = 10);

}  // namespace vodoe::estimation
