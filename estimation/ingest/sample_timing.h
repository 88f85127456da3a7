// How uniform the sample times of a logged series are, and its resampling onto a uniform grid:
// the Allan variance (estimation/allan/) takes a series at a fixed rate (τ = m / rate, DESIGN.md
// conventions), while a real VO log has timestamp jitter and, worse, dropped frames.
//
//   SampleTiming timing = MeasureSampleTiming(t);          // median rate, interval deviation
//   if (ShouldResample(timing, ResamplePolicy::kAuto)) {
//     UniformSeries u = ResampleUniform(t, error, timing.median_rate_hz);
//     AnalyzeAxisNoise(u.values.col(0), u.rate_hz, spec);
//   }
//
// The choice of `auto` (resample only when the largest interval deviates from the median by
// more than `tolerance`, default 0.5): the two defects need opposite treatments.
//  - Jitter of the timestamps around a steady frame rate (host reception, USB, ROS): the
//    samples themselves are uniform and the times are noisy. Taking the samples as they are,
//    at the mean rate (the thesis' eq. 1.3, F_s = (n_s − 1)/T), is then right, while linear
//    resampling would be wrong: a grid point between two samples with weights w and 1 − w
//    averages them, so white noise keeps only w² + (1 − w)² of its variance there (2/3 on
//    average over random phases, 1/2 at mid-points): the Allan variance at the shortest τ
//    drops by up to a third, and the fitted N with it.
//  - Dropped or duplicated frames (an interval of about 2× or 0× the median): the sample index
//    no longer measures time, and every τ after the gap is wrong. Resampling at the median rate
//    keeps the grid on the samples between the gaps (weights 0 or 1, no smoothing there) and
//    interpolates only across the missing frames.
// A deviation of 0.5 separates the two: jitter at 15 Hz of a few milliseconds gives deviations
// of 0.1–0.3, a dropped frame 1.0. `always` and `never` override the judgement.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace vodoe::estimation {

struct SampleTiming {
  Eigen::Index samples = 0;
  double median_interval = 0.0;   // s
  double median_rate_hz = 0.0;    // 1 / median_interval
  double mean_rate_hz = 0.0;      // (n − 1) / (t_last − t_first), the thesis' eq. 1.3
  // max_i |Δt_i − median| / median over the intervals Δt_i = t_{i+1} − t_i.
  double max_relative_deviation = 0.0;
  Eigen::Index worst_interval = 0;  // i of that interval (between samples i and i + 1)
  double largest_interval = 0.0;    // s
};

// Throws std::invalid_argument for fewer than 3 samples or times that are not finite and
// strictly increasing (naming the index).
SampleTiming MeasureSampleTiming(const Eigen::VectorXd& t);

enum class ResamplePolicy {
  kAuto,    // "auto": resample when max_relative_deviation > tolerance (see above)
  kAlways,  // "always"
  kNever,   // "never": take the samples as uniform at the mean rate
};

bool ShouldResample(const SampleTiming& timing, ResamplePolicy policy, double tolerance = 0.5);

// A grid value counts as interpolated when both samples around it weigh more than this in it
// (min(w, 1 − w) > 0.05): it is then not a logged sample but a blend, which keeps less than 90.5 %
// of a white-noise sample's variance (w² + (1 − w)²) — the smoothing that biases the Allan
// variance at short τ. On a steady grid between dropped frames the weights are 0 or 1.
inline constexpr double kInterpolatedWeight = 0.05;

struct UniformSeries {
  double rate_hz = 0.0;
  Eigen::VectorXd t;       // t_0 + k / rate_hz, k = 0 … while ≤ t_last
  Eigen::MatrixXd values;  // one row per grid time, columns as the input
  std::vector<bool> interpolated;  // per grid time: a blend of two samples (kInterpolatedWeight), not a sample
  double InterpolatedFraction() const;
};

// The columns of `values` (one row per t) linearly interpolated onto the grid t_0 + k / rate_hz
// that lies inside [t_0, t_last]. Throws std::invalid_argument for sizes that differ, fewer
// than 2 samples, non-increasing times or a rate that is not positive.
UniformSeries ResampleUniform(const Eigen::VectorXd& t, const Eigen::MatrixXd& values, double rate_hz);

// "auto" / "always" / "never" and back; the parser throws std::invalid_argument naming the word.
const char* ResamplePolicyName(ResamplePolicy policy);
ResamplePolicy ParseResamplePolicy(const std::string& name);

}  // namespace vodoe::estimation
