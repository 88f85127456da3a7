// Properties of the ANOVA engine that need no peer: the degrees of freedom of the thesis'
// 1-way and 2-way models on the unreplicated 2^4 campaign, the equality of Type I, II and III on
// a balanced design, sources that add up to the total when the design is orthogonal, and the
// errors for inestimable terms, one-level factors, NaN responses and no error d.f.
#include <cmath>
#include <random>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "estimation/linear_model/anova.h"

namespace vodoe::estimation {
namespace {

using ::testing::HasSubstr;

constexpr double kRelativeTolerance = 1e-12;

// The 2^4 full factorial of the thesis (height, TAV, YF, light), `replicates` runs per cell.
FactorialData TwoToTheFour(int replicates) {
  FactorialData data;
  const char* names[] = {"height", "tav", "yf", "light"};
  for (int f = 0; f < 4; ++f) {
    Eigen::VectorXd v(16 * replicates);
    for (int r = 0; r < 16 * replicates; ++r) v[r] = ((r % 16) >> (3 - f)) & 1 ? 2.0 : 1.0;
    data.AddQualitativeNumeric(names[f], v);
  }
  return data;
}

Eigen::VectorXd RandomResponse(Eigen::Index n, unsigned seed) {
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) y[i] = 3.0 + normal(gen);
  return y;
}

TEST(AnovaDesignTest, UnreplicatedTwoToTheFourLeavesFiveErrorDfForTwoWayAndElevenForOneWay) {
  const FactorialData data = TwoToTheFour(1);
  const AnovaModel two_way(data, ModelTerms::TwoWay(4));
  const AnovaModel one_way(data, ModelTerms::MainEffects(4));
  EXPECT_EQ(two_way.ErrorDf(), 5.0);
  EXPECT_EQ(one_way.ErrorDf(), 11.0);
  EXPECT_EQ(two_way.TermNames().size(), 10u);
  EXPECT_EQ(two_way.TermNames()[4], "height*tav");
  EXPECT_EQ(two_way.TermNames()[9], "yf*light");
  const AnovaTable t = two_way.Analyze(RandomResponse(16, 1));
  EXPECT_EQ(t.total.df, 15.0);
}

TEST(AnovaDesignTest, OrthogonalDesignSourcesAndErrorAddUpToTotalForAllTypes) {
  const FactorialData data = TwoToTheFour(3);
  const Eigen::VectorXd y = RandomResponse(48, 2);
  const AnovaTable t3 = AnovaModel(data, ModelTerms::TwoWay(4), {.type = SumOfSquares::kTypeIII}).Analyze(y);
  const AnovaTable t2 = AnovaModel(data, ModelTerms::TwoWay(4), {.type = SumOfSquares::kTypeII}).Analyze(y);
  const AnovaTable t1 = AnovaModel(data, ModelTerms::TwoWay(4), {.type = SumOfSquares::kTypeI}).Analyze(y);
  double sum = t3.error.ss;
  for (std::size_t s = 0; s < t3.sources.size(); ++s) {
    sum += t3.sources[s].ss;
    EXPECT_NEAR(t3.sources[s].ss, t2.sources[s].ss, kRelativeTolerance * t3.total.ss);
    EXPECT_NEAR(t3.sources[s].ss, t1.sources[s].ss, kRelativeTolerance * t3.total.ss);
  }
  EXPECT_NEAR(sum, t3.total.ss, kRelativeTolerance * t3.total.ss);
  // Residuals are orthogonal to the fit and add up to y.
  EXPECT_NEAR(t3.residuals.dot(t3.fitted - Eigen::VectorXd::Constant(48, y.mean())), 0.0,
              kRelativeTolerance * t3.total.ss);
  EXPECT_NEAR((t3.fitted + t3.residuals - y).norm(), 0.0, kRelativeTolerance * y.norm());
  EXPECT_NEAR(t3.residuals.squaredNorm(), t3.error.ss, kRelativeTolerance * t3.total.ss);
}

TEST(AnovaDesignTest, TypeOneDependsOnTermOrderOnUnbalancedData) {
  FactorialData data = TwoToTheFour(1);
  data = data.Subset({0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 0, 5, 9});
  const Eigen::VectorXd y = RandomResponse(17, 3);
  const auto names = data.Names();
  const AnovaTable ab = AnovaModel(data, ModelTerms::Parse("height, tav", names), {.type = SumOfSquares::kTypeI}).Analyze(y);
  const AnovaTable type3 = AnovaModel(data, ModelTerms::Parse("height, tav", names)).Analyze(y);
  // Sequential: height first gets the unadjusted SS; Type III adjusts it for tav.
  EXPECT_GT(std::abs(ab.sources[0].ss - type3.sources[0].ss), 1e-6 * ab.total.ss);
  EXPECT_NEAR(ab.sources[1].ss, type3.sources[1].ss, kRelativeTolerance * ab.total.ss);
}

TEST(AnovaDesignTest, FullModelWithoutReplicatesIsRejectedForNoErrorDf) {
  try {
    AnovaModel(TwoToTheFour(1), ModelTerms::Full(4));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("no degrees of freedom are left for the error"));
  }
}

TEST(AnovaDesignTest, EmptyCellMakesTheInteractionInestimableAndIsNamed) {
  // A 2x2 with both replicates of cell (2,2) missing: the A*B interaction cannot be estimated.
  FactorialData data;
  data.AddQualitative("A", {"1", "1", "2", "1", "1", "2"});
  data.AddQualitative("B", {"1", "2", "1", "1", "2", "1"});
  try {
    AnovaModel(data, ModelTerms::Full(2));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("Term 'A*B' cannot be estimated"));
  }
  EXPECT_NO_THROW(AnovaModel(data, ModelTerms::MainEffects(2)));
}

TEST(AnovaDesignTest, OneLevelFactorIsRejectedByName) {
  FactorialData data;
  data.AddQualitative("A", {"x", "y", "x", "y"});
  data.AddQualitative("light", {"on", "on", "on", "on"});
  try {
    AnovaModel(data, ModelTerms::MainEffects(2));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("Factor 'light' has only one level (on)"));
  }
}

TEST(AnovaDesignTest, NanResponseIsRejectedWithItsRow) {
  const AnovaModel model(TwoToTheFour(1), ModelTerms::MainEffects(4));
  Eigen::VectorXd y = RandomResponse(16, 4);
  y[6] = std::nan("");
  try {
    model.Analyze(y);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("NaN in row 7"));
  }
}

TEST(AnovaDesignTest, ExplicitTermListIsParsedInModelOrder) {
  const FactorialData data = TwoToTheFour(2);
  const ModelTerms terms = ModelTerms::Parse("tav*height, light, height", data.Names());
  ASSERT_EQ(terms.Size(), 3u);
  EXPECT_EQ(terms.Name(0, data.Names()), "light");
  EXPECT_EQ(terms.Name(1, data.Names()), "height");
  EXPECT_EQ(terms.Name(2, data.Names()), "height*tav");
  EXPECT_THROW(ModelTerms::Parse("height, speed", data.Names()), std::invalid_argument);
}

TEST(AnovaDesignTest, CovariateTakesOneDegreeOfFreedom) {
  FactorialData data = TwoToTheFour(2);
  Eigen::VectorXd x(32);
  for (int i = 0; i < 32; ++i) x[i] = 0.1 * i * i;
  data.AddCovariate("x", x);
  const AnovaModel model(data, ModelTerms::Parse("height, x, height*x", data.Names()));
  EXPECT_EQ(model.TermDf()[1], 1.0);
  EXPECT_EQ(model.TermDf()[2], 1.0);
  EXPECT_EQ(model.ErrorDf(), 28.0);
}

}  // namespace
}  // namespace vodoe::estimation
