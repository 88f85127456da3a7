#include "estimation/ingest/sample_timing.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace vodoe::estimation {
namespace {

std::string Number(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

void CheckIncreasing(const Eigen::VectorXd& t) {
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i])) throw std::invalid_argument("The sample time " + std::to_string(i) + " is not finite.");
    if (i > 0 && !(t[i] > t[i - 1])) {
      throw std::invalid_argument("The sample times must increase strictly; time " + std::to_string(i) + " (" +
                                  Number(t[i]) + " s) follows " + Number(t[i - 1]) + " s.");
    }
  }
}

}  // namespace

SampleTiming MeasureSampleTiming(const Eigen::VectorXd& t) {
  if (t.size() < 3) {
    throw std::invalid_argument("The sample timing needs at least 3 samples; found " + std::to_string(t.size()) + ".");
  }
  CheckIncreasing(t);
  SampleTiming s;
  s.samples = t.size();
  std::vector<double> dt(static_cast<std::size_t>(t.size() - 1));
  for (Eigen::Index i = 0; i + 1 < t.size(); ++i) dt[static_cast<std::size_t>(i)] = t[i + 1] - t[i];
  std::vector<double> sorted = dt;
  const std::size_t mid = sorted.size() / 2;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(mid), sorted.end());
  double median = sorted[mid];
  if (sorted.size() % 2 == 0) {
    median = 0.5 * (median + *std::max_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(mid)));
  }
  s.median_interval = median;
  s.median_rate_hz = 1.0 / median;
  s.mean_rate_hz = static_cast<double>(t.size() - 1) / (t[t.size() - 1] - t[0]);
  for (std::size_t i = 0; i < dt.size(); ++i) {
    const double deviation = std::abs(dt[i] - median) / median;
    if (deviation > s.max_relative_deviation) {
      s.max_relative_deviation = deviation;
      s.worst_interval = static_cast<Eigen::Index>(i);
    }
    s.largest_interval = std::max(s.largest_interval, dt[i]);
  }
  return s;
}

bool ShouldResample(const SampleTiming& timing, ResamplePolicy policy, double tolerance) {
  switch (policy) {
    case ResamplePolicy::kAlways: return true;
    case ResamplePolicy::kNever: return false;
    case ResamplePolicy::kAuto: break;
  }
  return timing.max_relative_deviation > tolerance;
}

UniformSeries ResampleUniform(const Eigen::VectorXd& t, const Eigen::MatrixXd& values, double rate_hz) {
  if (values.rows() != t.size()) {
    throw std::invalid_argument("The resampling needs one row of values per time; found " +
                                std::to_string(values.rows()) + " rows for " + std::to_string(t.size()) + " times.");
  }
  if (t.size() < 2) throw std::invalid_argument("The resampling needs at least 2 samples.");
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) {
    throw std::invalid_argument("The resampling rate must be a positive number of Hz, not " + Number(rate_hz) + ".");
  }
  CheckIncreasing(t);
  const double t0 = t[0];
  const double span = t[t.size() - 1] - t0;
  // The grid is t0 + k / rate (not an accumulated sum, so it does not drift); the 1e-9 slack
  // keeps a last sample that falls on the grid up to rounding (the time is clamped below).
  const auto n = static_cast<Eigen::Index>(std::floor(span * rate_hz + 1e-9)) + 1;
  UniformSeries u;
  u.rate_hz = rate_hz;
  u.t.resize(n);
  u.values.resize(n, values.cols());
  Eigen::Index j = 0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const double g = std::min(t0 + static_cast<double>(k) / rate_hz, t[t.size() - 1]);
    while (j + 2 < t.size() && t[j + 1] <= g) ++j;
    const double w = std::clamp((g - t[j]) / (t[j + 1] - t[j]), 0.0, 1.0);
    u.t[k] = g;
    u.values.row(k) = (1.0 - w) * values.row(j) + w * values.row(j + 1);
    u.interpolated.push_back(std::min(w, 1.0 - w) > kInterpolatedWeight);
  }
  return u;
}

double UniformSeries::InterpolatedFraction() const {
  if (interpolated.empty()) return 0.0;
  return static_cast<double>(std::count(interpolated.begin(), interpolated.end(), true)) /
         static_cast<double>(interpolated.size());
}

const char* ResamplePolicyName(ResamplePolicy policy) {
  switch (policy) {
    case ResamplePolicy::kAuto: return "auto";
    case ResamplePolicy::kAlways: return "always";
    case ResamplePolicy::kNever: return "never";
  }
  return "auto";
}

ResamplePolicy ParseResamplePolicy(const std::string& name) {
  for (ResamplePolicy p : {ResamplePolicy::kAuto, ResamplePolicy::kAlways, ResamplePolicy::kNever}) {
    if (name == ResamplePolicyName(p)) return p;
  }
  throw std::invalid_argument("Unknown resample policy '" + name + "'; expected auto, always or never.");
}

}  // namespace vodoe::estimation
