// The warning of a campaign test with a measured limit (doe/anova_test_caveat.h): none for the
// default F test and the permutation test, one line naming the key for tobit and fit_se.
#include <string>

#include <gtest/gtest.h>

#include "doe/anova_test_caveat.h"

namespace vodoe::doe {
namespace {

TEST(AnovaTestCaveat, OnlyTheTestsMeasuredAboveAlphaWarn) {
  AnalysisSpec::Anova spec;
  EXPECT_EQ(AnovaTestCaveat(spec), "");
  spec.test = AnovaTest::kPermutation;
  EXPECT_EQ(AnovaTestCaveat(spec), "");
  spec.test = AnovaTest::kTobit;
  const std::string tobit = AnovaTestCaveat(spec);
  EXPECT_EQ(tobit.rfind("analysis.anova.test: tobit ", 0), 0u) << tobit;
  EXPECT_NE(tobit.find("above alpha"), std::string::npos) << tobit;
  EXPECT_EQ(tobit.find('\n'), std::string::npos);  // one line
  spec.test = AnovaTest::kF;
  spec.weights = AnovaWeights::kFitSe;
  const std::string weights = AnovaTestCaveat(spec);
  EXPECT_EQ(weights.rfind("analysis.anova.weights: fit_se ", 0), 0u) << weights;
  EXPECT_NE(weights.find("use weights: none"), std::string::npos) << weights;
}

}  // namespace
}  // namespace vodoe::doe
