// ATE statistics and the rpg relative error (estimation/ingest/trajectory_error.h): the
// statistics as numpy computes them, the sub-trajectory ends equal rpg's O(n²) scan (ported
// below as the reference) on paths with stationary stretches and ties, and the relative error is
// zero for a perfect estimate, invariant to a rigid change of the estimate's frame, and equal to
// a hand-computed case. The comparison with rpg itself on public logs is in
// tests/doe/trajectory_peers_test.cc.
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "estimation/ingest/trajectory_error.h"

namespace vodoe::estimation {
namespace {

// rpg's trajectory_utils.compute_comparison_indices_length, line by line.
std::vector<Eigen::Index> RpgComparisons(const Eigen::VectorXd& d, double dist, double max_dist_diff) {
  std::vector<Eigen::Index> out;
  for (Eigen::Index idx = 0; idx < d.size(); ++idx) {
    Eigen::Index best = -1;
    double error = max_dist_diff;
    for (Eigen::Index i = idx; i < d.size(); ++i) {
      if (std::abs(d[i] - (d[idx] + dist)) < error) {
        best = i;
        error = std::abs(d[i] - (d[idx] + dist));
      }
    }
    if (best != -1) out.push_back(best);
  }
  return out;
}

TEST(TrajectoryError, StatisticsAreNumpys) {
  Eigen::VectorXd e(4);
  e << 3.0, 1.0, 4.0, 2.0;
  const ErrorStatistics s = ComputeErrorStatistics(e);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);                       // mean of the two middle values
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));              // ddof = 0
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(30.0 / 4.0));
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.max, 4.0);
  EXPECT_EQ(s.count, 4);
  EXPECT_DOUBLE_EQ(ComputeErrorStatistics(e.head(3)).median, 3.0);
  const ErrorStatistics empty = ComputeErrorStatistics(Eigen::VectorXd());
  EXPECT_EQ(empty.count, 0);
  EXPECT_TRUE(std::isnan(empty.rmse));
}

TEST(TrajectoryError, SubtrajectoryEndsEqualRpgsScan) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> step(0.0, 0.1);
  std::bernoulli_distribution stop(0.2);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::MatrixX3d p = Eigen::MatrixX3d::Zero(300, 3);
    for (Eigen::Index i = 1; i < p.rows(); ++i) {
      p.row(i) = p.row(i - 1);
      if (!stop(rng)) p(i, trial % 3) += (trial % 2 ? 0.05 : step(rng));  // equal steps: ties
    }
    const Eigen::VectorXd d = DistanceFromStart(p);
    for (double length : {0.5, 1.0, 3.3, 20.0}) {
      EXPECT_EQ(SubtrajectoryEnds(d, length, 0.2 * length), RpgComparisons(d, length, 0.2 * length))
          << "trial " << trial << " length " << length;
    }
  }
}

TEST(TrajectoryError, DefaultLengthsAreTruncatedPercentagesOfThePath) {
  Eigen::MatrixX3d p = Eigen::MatrixX3d::Zero(3, 3);
  p(1, 0) = 3.0;
  p(2, 0) = 3.0;
  p(2, 1) = 6.999;  // path 9.999 m
  const std::vector<double> l = DefaultSubtrajectoryLengths(p);
  ASSERT_EQ(l.size(), 5u);
  EXPECT_DOUBLE_EQ(l[0], 0.99);  // 0.9999 truncated, not rounded
  EXPECT_DOUBLE_EQ(l[4], 4.99);
}

// A helical path with orientations that turn with it.
void Helix(int n, Eigen::MatrixX3d& p, std::vector<Eigen::Quaterniond>& q) {
  p.resize(n, 3);
  q.clear();
  for (int i = 0; i < n; ++i) {
    const double a = 0.05 * i;
    p.row(i) << std::cos(a), std::sin(a), 0.01 * i;
    q.emplace_back(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.1 * std::sin(a), Eigen::Vector3d::UnitX()));
  }
}

TEST(TrajectoryError, PerfectEstimateHasZeroErrorInAnyFrame) {
  Eigen::MatrixX3d gt;
  std::vector<Eigen::Quaterniond> gq;
  Helix(200, gt, gq);
  const Eigen::Quaterniond frame(Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, 2, 3).normalized()));
  Eigen::MatrixX3d es = (gt * frame.toRotationMatrix().transpose()).rowwise() + Eigen::RowVector3d(5, -2, 1);
  std::vector<Eigen::Quaterniond> eq;
  for (const auto& q : gq) eq.push_back(frame * q);
  const RelativeError r = RelativeTrajectoryError(es, eq, gt, gq, 2.0);
  ASSERT_GT(r.translation.count, 100);
  EXPECT_LT(r.translation.max, 1e-12);
  EXPECT_LT(r.rotation_deg.max, 1e-5);  // arccos near 1 amplifies rounding to ~1e-6 deg
}

TEST(TrajectoryError, ConstantScaleErrorGivesItsShareOfTheLength) {
  // An estimate whose positions are 2 % too large with exact orientations: over a straight line
  // (identity orientations) the relative translation error is 2 % of each pair's true distance
  // (1 m, or 0.9 m near the end of the path, where max_length_difference = 0.2 m admits it).
  const int n = 101;
  Eigen::MatrixX3d gt = Eigen::MatrixX3d::Zero(n, 3);
  for (int i = 0; i < n; ++i) gt(i, 0) = 0.1 * i;
  const Eigen::MatrixX3d es = 1.02 * gt;
  const std::vector<Eigen::Quaterniond> q(n, Eigen::Quaterniond::Identity());
  const RelativeError r = RelativeTrajectoryError(es, q, gt, q, 1.0);
  const std::vector<Eigen::Index> ends = SubtrajectoryEnds(DistanceFromStart(gt), 1.0, 0.2);
  double distance = 0.0;
  for (std::size_t k = 0; k < ends.size(); ++k) distance += gt(ends[k], 0) - gt(static_cast<Eigen::Index>(k), 0);
  distance /= static_cast<double>(ends.size());
  EXPECT_GT(distance, 0.99);
  EXPECT_EQ(r.translation.count, static_cast<Eigen::Index>(ends.size()));
  EXPECT_NEAR(r.translation.mean, 0.02 * distance, 1e-12);
  EXPECT_NEAR(r.translation_percent.mean, 2.0 * distance, 1e-10);
  EXPECT_EQ(r.rotation_deg.max, 0.0);
  // The alignment's scale enters as rpg's `scale`: 1/1.02 removes the error.
  const RelativeError s = RelativeTrajectoryError(es, q, gt, q, 1.0, {.max_length_difference = 0.2, .scale = 1.0 / 1.02});
  EXPECT_LT(s.translation.max, 1e-12);
  // Too short a path for the length: no pairs, no statistics.
  EXPECT_EQ(RelativeTrajectoryError(es, q, gt, q, 50.0).translation.count, 0);
  EXPECT_THROW(RelativeTrajectoryError(es, q, gt, q, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace vodoe::estimation

namespace vodoe::estimation {
namespace {

TEST(TrajectoryError, RotationAngleIsTheAngleOfTheAxisAngleAtEverySize) {
  // From 1e-9 rad (where arccos((tr R − 1)/2) has lost every digit) to near π, about axes that
  // make each branch of Shepperd's method the chosen one.
  for (double angle : {1e-9, 1e-6, 1e-3, 0.3, 1.5, 3.0, 3.14}) {
    for (const Eigen::Vector3d& axis : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1),
                                        Eigen::Vector3d(1, 2, -3).normalized()}) {
      const Eigen::Matrix3d r = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
      EXPECT_NEAR(RotationAngle(r), angle, 1e-12 * angle + 1e-15) << angle;
    }
  }
}

TEST(TrajectoryError, RotationErrorIsTheAngleLeftAfterTheAlignment) {
  const Eigen::Matrix3d a = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0, 0, 1)).toRotationMatrix();
  const Eigen::Matrix3d est = Eigen::AngleAxisd(0.2, Eigen::Vector3d(1, 0, 0)).toRotationMatrix();
  const Eigen::Matrix3d extra = Eigen::AngleAxisd(0.05, Eigen::Vector3d(0, 1, 0)).toRotationMatrix();
  // ground truth = alignment · estimate · a further 0.05 rad: the error is that 0.05 rad.
  const Eigen::VectorXd deg = RotationErrorDegrees({est, est}, a, {a * est * extra, a * est});
  EXPECT_NEAR(deg[0], 0.05 * 180.0 / std::numbers::pi, 1e-12);
  EXPECT_NEAR(deg[1], 0.0, 1e-12);
  EXPECT_THROW(RotationErrorDegrees({est}, a, {}), std::invalid_argument);
}

}  // namespace
}  // namespace vodoe::estimation
