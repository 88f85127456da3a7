// Matrix-entry interpolation (thesis section 4.3): entries whose level means differ beyond the
// threshold get the least-squares line, the others the overall mean, and the printed form
// follows eq. 4.71-4.74.
#include <gtest/gtest.h>

#include "estimation/linear_model/matrix_interpolation.h"

namespace vodoe::estimation {
namespace {

constexpr double kTolerance = 1e-13;

TEST(MatrixInterpolationTest, LinearEntriesAreRecoveredAndConstantOnesAveraged) {
  // 8 runs at TAV x in {0.2, 0.6}; entry (0,1) = 0.1 - 0.5x exactly, (1,0) = 0.3 + 2x exactly,
  // (0,0) and (1,1) constant up to a ±1e-4 wiggle that is below the threshold.
  std::vector<Eigen::MatrixXd> runs;
  Eigen::VectorXd x(8);
  for (int r = 0; r < 8; ++r) {
    x[r] = (r % 2) ? 0.6 : 0.2;
    const double wiggle = (r % 4 < 2) ? 1e-4 : -1e-4;
    Eigen::Matrix2d m;
    m << 0.9 + wiggle, 0.1 - 0.5 * x[r], 0.3 + 2.0 * x[r], -0.05 - wiggle;
    runs.emplace_back(m);
  }
  const MatrixModel model = InterpolateMatrices(runs, x, {.mean_difference_threshold = 0.01});
  EXPECT_EQ(model.LinearEntries(), 2);
  EXPECT_FALSE(model.Entry(0, 0).linear);
  EXPECT_NEAR(model.Entry(0, 0).intercept, 0.9, kTolerance);
  EXPECT_TRUE(model.Entry(0, 1).linear);
  EXPECT_NEAR(model.Entry(0, 1).slope, -0.5, kTolerance);
  EXPECT_NEAR(model.Entry(0, 1).intercept, 0.1, kTolerance);
  EXPECT_NEAR(model.Entry(0, 1).mean_difference, 0.2, kTolerance);
  EXPECT_NEAR(model.Entry(1, 0).slope, 2.0, kTolerance);
  EXPECT_NEAR(model.Evaluate(0.4)(1, 0), 0.3 + 0.8, kTolerance);
  EXPECT_EQ(model.Format("x"), "[0.9, 0.1 - 0.5x; 0.3 + 2x, -0.05]");
}

TEST(MatrixInterpolationTest, RangeIndicatorAddsEntriesWhoseSpreadChanges) {
  // Same means at both levels but a spread that grows with x.
  std::vector<Eigen::MatrixXd> runs;
  Eigen::VectorXd x(4);
  const double values[] = {1.0, 1.0, 0.5, 1.5};
  for (int r = 0; r < 4; ++r) {
    x[r] = r < 2 ? 0.0 : 1.0;
    runs.emplace_back(Eigen::MatrixXd::Constant(1, 1, r < 2 ? 1.0 : values[r]));
  }
  EXPECT_EQ(InterpolateMatrices(runs, x, {.mean_difference_threshold = 0.1}).LinearEntries(), 0);
  EXPECT_EQ(InterpolateMatrices(runs, x, {.mean_difference_threshold = 0.1, .range_difference_threshold = 0.5})
                .LinearEntries(),
            1);
}

TEST(MatrixInterpolationTest, RejectsMismatchedSizesAndASingleLevel) {
  std::vector<Eigen::MatrixXd> runs = {Eigen::Matrix2d::Identity(), Eigen::Matrix3d::Identity()};
  EXPECT_THROW(InterpolateMatrices(runs, Eigen::Vector2d(0, 1)), std::invalid_argument);
  runs[1] = Eigen::Matrix2d::Identity();
  EXPECT_THROW(InterpolateMatrices(runs, Eigen::Vector2d(1, 1)), std::invalid_argument);
}

}  // namespace
}  // namespace vodoe::estimation
