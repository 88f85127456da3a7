// The inner sum of the overlapping Allan covariance (allan_covariance.cc): over a run of lags
// where the three lookups of the second-difference table V_M each move by one entry a lag,
//   Σ_{k<count} n_k u_k²,   u_k = V(s_0 + d_0 k) − 2 V(s_1 + d_1 k) + V(s_2 + d_2 k),
//   n_k = n_0 + slope·k  (the number of pairs of terms at that lag),
// with V stored as hi + lo doubles (exactly the long-double entries) and d_p = ±1.
//
// u is a cancelling combination (its terms are up to ~10^10 times u for a far pair of τ), so it
// is formed in double-double: the hi parts by error-free TwoSum (Knuth, TAOCP vol. 2, §4.2.2),
// then the lo parts and the two rounding errors, then one rounding to double — error ≲ 2⁻⁵³|u| +
// 2⁻¹⁰⁶|V|, where the long-double sum it replaces had ≲ 2⁻⁶³|V|. n_k u_k² are positive and summed
// in four double lanes, flushed to long double every 256 lags (relative error ≲ 64·2⁻⁵³). Four
// lags at a time in 256-bit vectors where AVX2 is there (runtime dispatch, as allan_variance.cc);
// the long-double loop took ~8 cycles a lag, mostly x87 loads.
#pragma once

#include <cstdint>

namespace vodoe::estimation {

struct SecondDifferenceRun {
  std::int64_t start[3];  // s_p, indices into hi / lo
  int direction[3];       // d_p = +1 or −1
  std::int64_t count;
  double n0, slope;       // n_k = n0 + slope·k, exact integers
};

long double CountWeightedSquares(const double* hi, const double* lo, const SecondDifferenceRun& run);

}  // namespace vodoe::estimation
