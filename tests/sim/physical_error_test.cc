// The optional physically-motivated VO error and the VO clock: the drift's variance grows
// linearly with the path length (σ_s² s) and with the yaw turned (σ_ψ² |ψ|), the stereo depth
// noise on z has standard deviation c_z h², each within the 99.9 % chi-squared interval of the
// sample variance; VO timestamps with jitter stay increasing and have the asked spread.
#include <cmath>

#include <boost/math/distributions/chi_squared.hpp>
#include <gtest/gtest.h>

#include "sim/sensors/vo_clock.h"
#include "sim/vo_error/physical_error.h"

namespace vodoe::sim {
namespace {

constexpr double kConfidence = 0.999;

// Whether `sample_var` of `n` zero-mean draws is consistent with `expected` at kConfidence.
void ExpectVarianceConsistent(double sample_var, double expected, int n) {
  const boost::math::chi_squared chi(n);
  const double lo = boost::math::quantile(chi, (1 - kConfidence) / 2) / n * expected;
  const double hi = boost::math::quantile(chi, (1 + kConfidence) / 2) / n * expected;
  EXPECT_GT(sample_var, lo);
  EXPECT_LT(sample_var, hi);
}

TEST(PhysicalError, DriftVarianceGrowsWithDistanceFlownAndYawTurned) {
  const PhysicalErrorOptions o{.distance_drift = 0.02, .yaw_drift = 0.01, .depth_coefficient = 0.0};
  const int replicates = 3000, steps = 50;
  const double ds = 0.04, dpsi = 0.02;  // per sample: 2 m and 1 rad in total
  double sum_sq = 0.0;
  for (int r = 0; r < replicates; ++r) {
    PhysicalErrorGenerator gen(o, {.seed = 5, .replicate = static_cast<std::uint32_t>(r), .stream = StreamId::kPhysicalError});
    Eigen::Vector3d e;
    for (int k = 0; k <= steps; ++k) e = gen.Next(Eigen::Vector3d(k * ds, 0, 1), k * dpsi);
    sum_sq += e.x() * e.x();
  }
  const double expected = o.distance_drift * o.distance_drift * steps * ds + o.yaw_drift * o.yaw_drift * steps * dpsi;
  ExpectVarianceConsistent(sum_sq / replicates, expected, replicates);
}

TEST(PhysicalError, DepthNoiseGrowsWithHeightSquared) {
  const PhysicalErrorOptions o{.distance_drift = 0.0, .yaw_drift = 0.0, .depth_coefficient = 0.003};
  for (double h : {1.0, 2.0}) {
    PhysicalErrorGenerator gen(o, {.seed = 9, .stream = StreamId::kPhysicalError});
    const int n = 20000;
    double sum_sq = 0.0;
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d e = gen.Next(Eigen::Vector3d(0, 0, h), 0.0);
      EXPECT_EQ(e.x(), 0.0);
      sum_sq += e.z() * e.z();
    }
    const double sd = o.depth_coefficient * h * h;
    ExpectVarianceConsistent(sum_sq / n, sd * sd, n);
  }
}

TEST(VoClock, JitteredTimesIncreaseAndHaveTheAskedSpread) {
  const VoSensorOptions o{.rate = 15.0, .jitter = 0.004};
  VoClock clock(o, {.seed = 2, .stream = StreamId::kTimestampJitter});
  const std::vector<double> t = clock.Times(600.0);
  ASSERT_EQ(t.size(), 9001u);
  double sum_sq = 0.0;
  for (std::size_t j = 1; j + 1 < t.size(); ++j) {
    EXPECT_GT(t[j], t[j - 1]);
    const double d = t[j] - j / o.rate;
    sum_sq += d * d;
  }
  // Clipping at ±0.4 period (26.7 ms = 6.7 σ) removes nothing measurable.
  ExpectVarianceConsistent(sum_sq / (t.size() - 2), o.jitter * o.jitter, static_cast<int>(t.size() - 2));
  EXPECT_THROW(VoClock({.rate = 15.0, .jitter = 0.1}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace vodoe::sim
