#include "doe/sample_quantiles.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace vodoe::doe {
namespace {

// Type 7 on values already sorted (Hyndman & Fan 1996, eq. for Q7).
double SortedQuantile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double h = static_cast<double>(sorted.size() - 1) * p;
  const double below = std::floor(h);
  const std::size_t j = static_cast<std::size_t>(below);
  if (j + 1 >= sorted.size()) return sorted.back();
  // Interpolated from the nearer order statistic, as numpy's _lerp does, so that the numbers
  // equal numpy.percentile's to the last bit (tests/cli/export_readback.py compares them).
  const double t = h - below, a = sorted[j], b = sorted[j + 1];
  return t >= 0.5 ? b - (b - a) * (1.0 - t) : a + (b - a) * t;
}

}  // namespace

double SampleQuantile(std::vector<double> values, double p) {
  if (!(p >= 0.0 && p <= 1.0)) {
    throw std::invalid_argument("A quantile's probability must lie in [0, 1], not " + std::to_string(p) + ".");
  }
  std::sort(values.begin(), values.end());
  return SortedQuantile(values, p);
}

SampleQuantiles ComputeSampleQuantiles(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  SampleQuantiles q;
  q.q05 = SortedQuantile(values, 0.05);
  q.q25 = SortedQuantile(values, 0.25);
  q.median = SortedQuantile(values, 0.5);
  q.q75 = SortedQuantile(values, 0.75);
  q.q95 = SortedQuantile(values, 0.95);
  return q;
}

}  // namespace vodoe::doe
