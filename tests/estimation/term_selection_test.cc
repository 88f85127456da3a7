// ANOVA-driven term selection and the parametric models fitted on the chosen terms: strong
// effects are kept and null ones dropped by the p < alpha rule, the k-largest-F rule keeps the
// ranking, and the split by a qualitative factor equals separate fits on each subset.
#include <random>

#include <gtest/gtest.h>

#include "estimation/linear_model/term_selection.h"

namespace vodoe::estimation {
namespace {

constexpr double kTolerance = 1e-12;

struct Campaign {
  FactorialData data;
  Eigen::VectorXd y;
};

// 2^4 x 3 replicates: height, tav in natural units, light, yf (0/1). y depends on height and tav
// only, with different slopes with and without yf.
Campaign MakeCampaign() {
  Campaign c;
  const int n = 48;
  Eigen::VectorXd height(n), tav(n), light(n), yf(n);
  c.y.resize(n);
  std::mt19937_64 gen(7);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (int r = 0; r < n; ++r) {
    height[r] = (r & 1) ? 2.0 : 1.0;
    tav[r] = (r & 2) ? 0.6 : 0.2;
    light[r] = (r & 4) ? 800.0 : 200.0;
    yf[r] = (r & 8) ? 1.0 : 0.0;
    const double slope = yf[r] > 0 ? 0.5 : 0.2;
    c.y[r] = 0.1 + 0.3 * height[r] + slope * tav[r] + noise(gen);
  }
  c.data.AddQualitativeNumeric("height", height);
  c.data.AddQualitativeNumeric("tav", tav);
  c.data.AddQualitativeNumeric("light", light);
  c.data.AddQualitativeNumeric("yf", yf);
  return c;
}

TEST(TermSelectionTest, DefaultRuleIsValid) { EXPECT_NO_THROW(ValidateRule(TermSelectionRule{})); }

TEST(TermSelectionTest, PValueRuleKeepsRealEffectsAndDropsNullOnes) {
  const Campaign c = MakeCampaign();
  const auto fits = SelectAndFit(c.data, c.y, ModelTerms::Parse("height, tav, light", c.data.Names()),
                                 {.kind = TermSelectionRule::Kind::kPValueBelow, .alpha = 0.001});
  ASSERT_EQ(fits.size(), 1u);
  EXPECT_EQ(fits[0].selection.names, (std::vector<std::string>{"height", "tav"}));
  ASSERT_EQ(fits[0].fit.coefficients.size(), 3u);
  EXPECT_NEAR(fits[0].fit.coefficients[1].estimate, 0.3, 0.02);  // height slope in natural units
}

TEST(TermSelectionTest, LargestFRuleKeepsTheTopTermInModelOrder) {
  const Campaign c = MakeCampaign();
  const ModelTerms terms = ModelTerms::Parse("height, tav, light", c.data.Names());
  const AnovaTable t = AnovaModel(c.data, terms).Analyze(c.y);
  const TermSelection s = SelectTerms(t, {.kind = TermSelectionRule::Kind::kLargestF, .count = 1});
  ASSERT_EQ(s.selected.size(), 1u);
  const std::size_t top = t.sources[0].f > t.sources[1].f ? 0 : 1;
  EXPECT_EQ(s.selected[0], top);
  EXPECT_THROW(SelectTerms(t, {.kind = TermSelectionRule::Kind::kLargestF, .count = 0}), std::invalid_argument);
  EXPECT_THROW(SelectTerms(t, {.kind = TermSelectionRule::Kind::kPValueBelow, .alpha = 1.5}), std::invalid_argument);
}

TEST(TermSelectionTest, SplitByQualitativeFactorEqualsSeparateFits) {
  const Campaign c = MakeCampaign();
  const auto fits = SelectAndFit(c.data, c.y, ModelTerms::Parse("height, tav, light", c.data.Names()),
                                 {.kind = TermSelectionRule::Kind::kLargestF, .count = 2}, std::string("yf"));
  ASSERT_EQ(fits.size(), 2u);
  for (const auto& m : fits) {
    EXPECT_EQ(m.split_factor, "yf");
    EXPECT_EQ(m.rows.size(), 24u);
    EXPECT_EQ(m.selection.names, (std::vector<std::string>{"height", "tav"}));
    Eigen::MatrixXd x(24, 2);
    Eigen::VectorXd y(24);
    for (int i = 0; i < 24; ++i) {
      x(i, 0) = c.data.Column(0).values[static_cast<Eigen::Index>(m.rows[i])];
      x(i, 1) = c.data.Column(1).values[static_cast<Eigen::Index>(m.rows[i])];
      y[i] = c.y[static_cast<Eigen::Index>(m.rows[i])];
    }
    const RegressionFit direct = FitRegression(x, y);
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(m.fit.coefficients[j].estimate, direct.coefficients[j].estimate, kTolerance);
    }
  }
  EXPECT_NEAR(fits[0].fit.coefficients[2].estimate, 0.2, 0.05);  // without YF
  EXPECT_NEAR(fits[1].fit.coefficients[2].estimate, 0.5, 0.05);  // with YF
  EXPECT_THROW(SelectAndFit(c.data, c.y, ModelTerms::MainEffects(4), {}, std::string("yf")), std::invalid_argument);
}

}  // namespace
}  // namespace vodoe::estimation
