// Main-effect and interaction means with the thesis' "mean variation", on a 2x3 design whose
// cell means are known in closed form.
#include <cmath>

#include <gtest/gtest.h>

#include "estimation/linear_model/factor_means.h"

namespace vodoe::estimation {
namespace {

constexpr double kTolerance = 1e-14;

TEST(FactorMeansTest, LevelMeansStepsAndVariationOfAnAdditiveResponse) {
  // y = 10 + 2·[A = hi] + (0, 1, 5)[B level], two replicates per cell, plus ±0.5 that cancels.
  FactorialData data;
  std::vector<std::string> a;
  Eigen::VectorXd b(12), y(12);
  const double b_effect[] = {0.0, 1.0, 5.0};
  for (int r = 0; r < 12; ++r) {
    const int ia = (r / 3) % 2, ib = r % 3;
    a.push_back(ia ? "hi" : "lo");
    b[r] = 0.5 * (ib + 1);
    y[r] = 10.0 + 2.0 * ia + b_effect[ib] + (r < 6 ? 0.5 : -0.5);
  }
  data.AddQualitative("A", a);
  data.AddQualitativeNumeric("B", b);
  const auto m = MainEffectMeans(data, y);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].levels, (std::vector<std::string>{"hi", "lo"}));
  EXPECT_NEAR(m[0].means[0], 10.0 + 2.0 + 2.0, kTolerance);  // hi: 10 + 2 + mean B effect 2
  EXPECT_NEAR(m[0].variation, -2.0, kTolerance);             // lo - hi (levels sorted as text)
  EXPECT_NEAR(m[1].means[2] - m[1].means[0], 5.0, kTolerance);
  EXPECT_NEAR(m[1].steps[0], 1.0, kTolerance);
  EXPECT_NEAR(m[1].steps[1], 4.0, kTolerance);
  EXPECT_NEAR(m[1].range, 5.0, kTolerance);
  EXPECT_EQ(m[1].counts[1], 4);
  const InteractionMeans ab = TwoFactorMeans(data, y, 0, 1);
  EXPECT_EQ(ab.name, "A*B");
  EXPECT_NEAR(ab.means(1, 2), 10.0 + 5.0, kTolerance);
  EXPECT_EQ(ab.counts(0, 0), 2);
}

TEST(FactorMeansTest, EmptyCellIsNaN) {
  FactorialData data;
  data.AddQualitative("A", {"1", "1", "2"});
  data.AddQualitative("B", {"1", "2", "1"});
  const InteractionMeans ab = TwoFactorMeans(data, Eigen::Vector3d(1, 2, 3), 0, 1);
  EXPECT_TRUE(std::isnan(ab.means(1, 1)));
  EXPECT_EQ(ab.means(1, 0), 3.0);
}

}  // namespace
}  // namespace vodoe::estimation
