// The overlapping (or non-overlapping) Allan variance on the octave grid, computed from a series
// fed in chunks, in memory that depends on the largest averaging factor only — for series from
// a file or an HDF5 dataset larger than memory.
//
// It keeps the running cumulative sum S_k (Kahan-compensated, offset by the first sample, which
// the variance does not depend on) and a window of the last 2·max_m values of it; each chunk is
// appended to that window and every octave level m = 1, 2, 4, … ≤ max_m accumulates its squared
// second differences (S_{k+2m} − S_{k+m}) − (S_{k+m} − S_k) over the new indices, vectorised as in
// allan_variance.h. The result equals ComputeAllanVariance on the whole series to rounding
// (1e-12 relative, tested), for every m ≤ max_m that the series turned out long enough for.
// Memory: (2·max_m + chunk) doubles, ≈ 16 MiB for the default max_m = 2^20 (τ up to 19 h at 15 Hz).
//
//   StreamingAllanVariance s(15.0);
//   while (reader.Next(chunk)) s.Add(chunk);           // any chunk sizes
//   AllanResult r = s.Result();
//
//
// `vodoe allan --stream` feeds it a CSV column block by block (results::StreamCsvColumn).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimation/allan/allan_variance.h"

namespace vodoe::estimation {

struct StreamingAllanOptions {
  // kOverlapping or kNonOverlapping (the modified estimator is not streamed).
  AllanEstimator estimator = AllanEstimator::kOverlapping;
  // Largest averaging factor kept; rounded down to a power of two. Memory is 16·max_m bytes.
  std::int64_t max_m = std::int64_t{1} << 20;
};

class StreamingAllanVariance {
 public:
  // Throws std::invalid_argument for a rate that is not positive, max_m < 1, or the modified estimator.
  explicit StreamingAllanVariance(double rate_hz, const StreamingAllanOptions& options = {});

  // Appends samples; throws std::invalid_argument naming the global sample index of a NaN/Inf.
  void Add(const Eigen::Ref<const Eigen::VectorXd>& chunk);
  void Add(const double* samples, std::int64_t count);

  std::int64_t Length() const { return length_; }
  // The octave levels with at least one term so far. Throws when fewer than 2 samples were added.
  AllanResult Result() const;
  // Bytes held for the window (independent of the series length).
  std::size_t MemoryBytes() const { return window_.capacity() * sizeof(double); }

 private:
  void Process();

  double rate_hz_;
  StreamingAllanOptions options_;
  std::vector<std::int64_t> m_;     // octave levels ≤ max_m
  std::vector<double> sums_;        // Σ D² per level
  std::vector<std::int64_t> terms_; // n per level
  std::vector<double> window_;      // S values: window_[0] is S_{base_}
  std::int64_t base_ = 0;           // index of window_[0]
  std::int64_t length_ = 0;         // samples added
  double offset_ = 0.0;             // the first sample
  double s_ = 0.0, c_ = 0.0;        // running sum and its Kahan compensation
};

}  // namespace vodoe::estimation
