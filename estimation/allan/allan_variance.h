// The Allan variance of a uniformly sampled rate-type series (IEEE Std 952-1997, Annex C; the
// thesis' eq. 2.1–2.2): overlapping (default), non-overlapping and modified estimators on an
// octave, decade, every-m or explicit grid of averaging times τ = m / fs.
//
// The samples y_0 … y_{N-1} are treated like gyro rate samples (DESIGN.md, "Conventions"): the
// cluster of m samples has mean ȳ, and with the cumulative sum S_k = Σ_{i<k} y_i
//   overlapping      σ²(τ) = Σ_{k=0}^{n-1} (S_{k+2m} − 2 S_{k+m} + S_k)² / (2 m² n),  n = N − 2m + 1
//   non-overlapping  the same sum over k = 0, m, 2m, …,                              n = ⌊N/m⌋ − 1
//   modified         Mod σ²(τ) = Σ_j (Σ_{i=j}^{j+m-1} (S_{i+2m} − 2 S_{i+m} + S_i))² / (2 m⁴ n),
//                                                                                    n = N − 3m + 2
// which are NIST SP 1065 eq. 9, 10 and 13 with the phase x_k = S_k / fs. The estimator with m
// equal to the thesis' cluster size "τ" and M = ⌊N/m⌋ clusters is eq. 2.2 (non-overlapping).
//
//   AllanOptions options;                      // overlapping, octave grid
//   AllanResult r = ComputeAllanVariance(err.samples.col(0), err.rate_hz, options);
//   for (std::size_t i = 0; i < r.tau.size(); ++i) std::cout << r.tau[i] << " " << r.adev[i];
//
// One cumulative sum of the mean-removed series is formed (the variance does not depend on
// a constant offset, and removing it keeps the sums small); each τ is then one vectorisable pass
// over it. For the overlapping estimator the passes are interleaved tile by tile: all small m in
// one sequential sweep, the large octave m in bands of levels that share a cache-sized window of
// tiles (allan_variance.cc, kTile), so that 10^8 samples cost about three passes over the sum.
// Nothing is allocated per τ.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimation/time_series.h"

namespace vodoe::estimation {

enum class AllanEstimator {
  kOverlapping,     // "oadev": every start index k (best confidence; the default)
  kNonOverlapping,  // "adev": adjacent clusters only, the thesis' eq. 2.2
  kModified,        // "mdev": the modified Allan variance (averages the phase too)
};

enum class TauGrid {
  kOctave,    // m = 1, 2, 4, 8, …
  kDecade,    // m = 1, 2, 4, 10, 20, 40, 100, … (1-2-4 per decade, as allantools' "decade")
  kAll,       // every m the estimator allows (O(N²) work for the overlapping estimator)
  kExplicit,  // the τ of AllanOptions::taus, each rounded to the nearest m ≥ 1
};

struct AllanOptions {
  AllanEstimator estimator = AllanEstimator::kOverlapping;
  TauGrid grid = TauGrid::kOctave;
  // Averaging times in seconds for TauGrid::kExplicit; ignored otherwise. Each is rounded to the
  // nearest whole number of samples m; duplicates are merged. A τ whose m the series is too short
  // for (n < 1) is an error.
  std::vector<double> taus;
};

// The estimate on the chosen grid, one entry per averaging time, in increasing τ.
struct AllanResult {
  AllanEstimator estimator = AllanEstimator::kOverlapping;
  double rate_hz = 0.0;
  std::int64_t length = 0;         // N, the number of samples used
  std::vector<std::int64_t> m;     // averaging factor, τ = m / fs
  std::vector<double> tau;         // s
  std::vector<double> avar;        // Allan (or modified Allan) variance, unit² of the samples
  std::vector<double> adev;        // its square root
  std::vector<std::int64_t> n;     // number of terms in the sum at each τ
};

// Largest m the estimator accepts for N samples (n ≥ 1): ⌊N/2⌋ for overlapping and
// non-overlapping, ⌊(N+1)/3⌋ for modified. 0 when N is too short for m = 1.
std::int64_t MaxAveragingFactor(AllanEstimator estimator, std::int64_t length);
// Number of terms n of the sum at averaging factor m (≤ 0 when m is too large).
std::int64_t TermCount(AllanEstimator estimator, std::int64_t length, std::int64_t m);

// The averaging factors of `options.grid` for a series of `length` samples at `rate_hz`.
// Throws std::invalid_argument when the series is too short for m = 1, or an explicit τ is
// not positive, rounds to m = 0, or needs more samples than there are.
std::vector<std::int64_t> AveragingFactors(std::int64_t length, double rate_hz,
                                           const AllanOptions& options);

// The Allan variance of `samples` at `rate_hz`. Throws std::invalid_argument naming the value
// and the index when a sample is NaN or infinite, when rate_hz is not a positive finite number,
// or when the series is too short for the grid.
AllanResult ComputeAllanVariance(const Eigen::Ref<const Eigen::VectorXd>& samples, double rate_hz,
                                 const AllanOptions& options = {});

// One axis of a TimeSeries (column `axis`, at its rate). Messages name the axis.
AllanResult ComputeAllanVariance(const TimeSeries& series, Eigen::Index axis, const AllanOptions& options = {});

// Same, at the given averaging factors (each 1 ≤ m ≤ MaxAveragingFactor), in the order given.
AllanResult ComputeAllanVarianceAt(const Eigen::Ref<const Eigen::VectorXd>& samples, double rate_hz,
                                   AllanEstimator estimator, const std::vector<std::int64_t>& m);

// "oadev" / "adev" / "mdev" and back; ParseAllanEstimator throws std::invalid_argument naming
// the word and the choices.
std::string AllanEstimatorName(AllanEstimator estimator);
AllanEstimator ParseAllanEstimator(const std::string& name);
// "octave" / "decade" / "all"; anything else is read as a comma-separated list of τ in seconds
// (TauGrid::kExplicit, the values put in options.taus). Throws on an unreadable list.
void ParseTauGrid(const std::string& text, AllanOptions& options);

}  // namespace vodoe::estimation
