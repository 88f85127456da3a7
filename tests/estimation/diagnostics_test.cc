// Residual diagnostics: Shapiro–Wilk W and p against R's shapiro.test (the same AS R94
// algorithm) on normal and exponential samples of 3 to 400 values (tests/peers/regression_r.R),
// and the plotting positions of the normal probability plot against their closed forms.
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "estimation/linear_model/diagnostics.h"
#include "test_paths.h"

namespace vodoe::estimation {
namespace {

constexpr double kRelativeTolerance = 1e-9;

TEST(DiagnosticsTest, ShapiroWilkMatchesRShapiroTest) {
  std::ifstream in = vodoe::testing::OpenForReading(vodoe::testing::Fixture("regression/shapiro.csv"));
  std::string line;
  std::getline(in, line);
  int samples = 0;
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string id, n, w, p, values;
    std::getline(s, id, ',');
    std::getline(s, n, ',');
    std::getline(s, w, ',');
    std::getline(s, p, ',');
    std::getline(s, values, ',');
    std::istringstream vs(values);
    std::vector<double> x;
    double v;
    while (vs >> v) x.push_back(v);
    ASSERT_EQ(x.size(), std::stoul(n));
    const NormalityTest t = ShapiroWilk(Eigen::Map<const Eigen::VectorXd>(x.data(), x.size()));
    EXPECT_NEAR(t.statistic, std::stod(w), kRelativeTolerance * std::stod(w)) << "sample " << id << " n=" << n;
    EXPECT_NEAR(t.p, std::stod(p), kRelativeTolerance * std::stod(p)) << "sample " << id << " n=" << n;
    ++samples;
  }
  EXPECT_EQ(samples, 18);
}

TEST(DiagnosticsTest, ShapiroWilkRejectsConstantAndTooShortSamples) {
  EXPECT_THROW(ShapiroWilk(Eigen::Vector2d(1.0, 2.0)), std::invalid_argument);
  EXPECT_THROW(ShapiroWilk(Eigen::Vector4d(1.0, 1.0, 1.0, 1.0)), std::invalid_argument);
}

TEST(DiagnosticsTest, PlottingPositionsFollowTheirNamedFormulas) {
  Eigen::VectorXd r(5);
  r << 0.3, -1.2, 0.0, 2.5, -0.4;
  const auto blom = NormalProbabilityPlot(r, PlottingPosition::kBlom);
  const auto hazen = NormalProbabilityPlot(r, PlottingPosition::kHazen);
  const auto weibull = NormalProbabilityPlot(r, PlottingPosition::kWeibull);
  const Eigen::Index expected_rows[] = {1, 4, 2, 0, 3};
  for (int k = 0; k < 5; ++k) {
    const double i = k + 1;
    EXPECT_EQ(blom[k].row, expected_rows[k]);
    EXPECT_DOUBLE_EQ(blom[k].probability, (i - 0.375) / 5.25);
    EXPECT_DOUBLE_EQ(hazen[k].probability, (i - 0.5) / 5.0);
    EXPECT_DOUBLE_EQ(weibull[k].probability, i / 6.0);
    // Φ(q) = p: the quantile inverts the normal CDF (erfc form, independent of Boost's quantile).
    EXPECT_NEAR(0.5 * std::erfc(-blom[k].normal_quantile / std::sqrt(2.0)), blom[k].probability, 1e-15);
  }
  // The middle of an odd sample sits at quantile 0 for every symmetric position.
  EXPECT_NEAR(blom[2].normal_quantile, 0.0, 1e-15);
  EXPECT_EQ(PlottingPositionName(PlottingPosition::kHazen), "Hazen (i-1/2)/n");
}

}  // namespace
}  // namespace vodoe::estimation
