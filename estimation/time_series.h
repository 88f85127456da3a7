// A uniformly sampled multi-axis series: the sample rate plus one column per axis, the
// form every estimator of vodoe takes (DESIGN.md, "Conventions").
//
//   TimeSeries err{.rate_hz = 15.0, .samples = Eigen::MatrixXd(n, 3), .names = {"x", "y", "z"}};
//   ValidateTimeSeries(err, "VO error of run 3");   // throws on NaN, rate <= 0, no samples
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace vodoe::estimation {

struct TimeSeries {
  double rate_hz = 0.0;         // samples per second, > 0
  Eigen::MatrixXd samples;      // rows = time, columns = axes
  std::vector<std::string> names;  // optional axis names, one per column (for messages)

  double SamplePeriod() const { return 1.0 / rate_hz; }
  Eigen::Index Length() const { return samples.rows(); }
  Eigen::Index Axes() const { return samples.cols(); }
  // The axis name for messages: names[axis] if given, otherwise "column <axis+1>".
  std::string AxisName(Eigen::Index axis) const;
};

// Throws std::invalid_argument naming `what`, the axis and the sample index when the rate is
// not a positive finite number, the series is empty, or a sample is NaN or infinite.
void ValidateTimeSeries(const TimeSeries& series, const std::string& what);

// Index of the first non-finite entry of `values`, or -1 when all are finite.
Eigen::Index FirstNonFinite(const Eigen::Ref<const Eigen::VectorXd>& values);

}  // namespace vodoe::estimation
