// Checks the chunked (streaming) Allan variance: it equals the in-memory estimator for any
// chunking, its memory does not grow with the series, and bad options are refused. (The CSV
// column it is fed from in `vodoe allan --stream` is tested in tests/results/csv_table_test.cc.)
#include "estimation/allan/streaming_allan.h"

#include <random>

#include <gtest/gtest.h>

#include "estimation/allan_simulated_noise.h"

namespace vodoe::estimation {
namespace {

constexpr double kBatchRelative = 1e-12;

Eigen::VectorXd Series(Eigen::Index n, std::uint64_t seed) {
  testing::SimulatedTerms t;
  t.n = 0.02;
  t.k = 1e-3;
  t.t_b = 5.0;
  t.q_b = 1e-4;
  t.r = 1e-5;
  Eigen::VectorXd y = testing::SimulateRateSeries(t, 10.0, n, seed);
  y.array() += 3.0;  // an offset the variance must not see
  return y;
}

TEST(AllanStreamingTest, EqualsBatchEstimatorForRandomChunking) {
  const Eigen::VectorXd y = Series(300000, 11);
  for (const AllanEstimator e : {AllanEstimator::kOverlapping, AllanEstimator::kNonOverlapping}) {
    StreamingAllanOptions o;
    o.estimator = e;
    o.max_m = 1 << 12;
    StreamingAllanVariance s(10.0, o);
    std::mt19937_64 rng(5);
    std::uniform_int_distribution<Eigen::Index> size(1, 40000);
    for (Eigen::Index i = 0; i < y.size();) {
      const Eigen::Index c = std::min(size(rng), y.size() - i);
      s.Add(y.segment(i, c));
      i += c;
    }
    const AllanResult streamed = s.Result();
    const AllanResult batch = ComputeAllanVarianceAt(y, 10.0, e, streamed.m);
    ASSERT_EQ(streamed.m.size(), 13u);
    for (std::size_t i = 0; i < streamed.m.size(); ++i) {
      EXPECT_EQ(streamed.n[i], batch.n[i]) << "m=" << streamed.m[i];
      EXPECT_NEAR(streamed.avar[i] / batch.avar[i] - 1.0, 0.0, kBatchRelative) << AllanEstimatorName(e) << " m=" << streamed.m[i];
    }
  }
}

TEST(AllanStreamingTest, ShortSeriesGivesOnlyTheLevelsItAllows) {
  const Eigen::VectorXd y = Series(1000, 3);
  StreamingAllanVariance s(10.0);
  s.Add(y);
  const AllanResult streamed = s.Result();
  const AllanResult batch = ComputeAllanVariance(y, 10.0);
  ASSERT_EQ(streamed.m, batch.m);
  for (std::size_t i = 0; i < batch.m.size(); ++i) EXPECT_NEAR(streamed.avar[i] / batch.avar[i], 1.0, kBatchRelative);
}

TEST(AllanStreamingTest, MemoryIsIndependentOfTheSeriesLength) {
  StreamingAllanOptions o;
  o.max_m = 1 << 10;
  StreamingAllanVariance a(1.0, o), b(1.0, o);
  a.Add(Series(50000, 1));
  b.Add(Series(1500000, 2));
  EXPECT_EQ(a.MemoryBytes(), b.MemoryBytes());
  EXPECT_LT(b.MemoryBytes(), 2u << 20);  // well under the 12 MB of the series itself
}

TEST(AllanStreamingTest, BadOptionsAreRefused) {
  EXPECT_THROW(StreamingAllanVariance(0.0), std::invalid_argument);
  EXPECT_THROW(StreamingAllanVariance(1.0, {.estimator = AllanEstimator::kModified}), std::invalid_argument);
}

}  // namespace
}  // namespace vodoe::estimation
