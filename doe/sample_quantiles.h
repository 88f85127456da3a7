// Sample quantiles of a set of numbers: the 5, 25, 50, 75 and 95 % points that the bias studies
// give beside mean, sd and RMSE, because the errors of the fits and identifications are heavy
// tailed (a few flights with relative H2 errors of 10³ make the mean and RMSE say little about
// the typical flight).
//
//   SampleQuantiles q = ComputeSampleQuantiles({3.0, 1.0, 2.0, 10.0});
//   q.median;                                        // 2.5
//   double p90 = SampleQuantile({1.0, 2.0, 3.0}, 0.9);  // 2.8
//
// Definition: Hyndman & Fan (1996), "Sample quantiles in statistical packages", The American
// Statistician 50(4), 361–365, type 7 — the default of numpy.percentile / numpy.quantile
// (method "linear") and of R's quantile(); MATLAB's prctile defaults to type 5, so its numbers
// differ on small samples. With the n values sorted,
// x_(1) ≤ … ≤ x_(n), and h = (n − 1) p:
//   Q(p) = x_(⌊h⌋+1) + (h − ⌊h⌋) (x_(⌊h⌋+2) − x_(⌊h⌋+1)),
// i.e. linear interpolation between the order statistics at positions 0 … n−1. One value gives
// that value at every p; no value gives NaN. Values that are not finite are the caller's to
// leave out (the studies use finite values only).
#pragma once

#include <vector>

namespace vodoe::doe {

struct SampleQuantiles {
  double q05 = 0.0, q25 = 0.0, median = 0.0, q75 = 0.0, q95 = 0.0;  // NaN for no values
};

// The type-7 quantile at probability p ∈ [0, 1] of `values` (any order). Throws
// std::invalid_argument for p outside [0, 1] or NaN.
double SampleQuantile(std::vector<double> values, double p);

// The five quantiles of SampleQuantiles at once (one sort).
SampleQuantiles ComputeSampleQuantiles(std::vector<double> values);

}  // namespace vodoe::doe
