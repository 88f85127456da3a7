// The warning of a campaign test with a measured limit (doe/anova_test_caveat.h): none for the
// default F test, the permutation test and tobit with its defaults; one line naming the key for the
// tobit configurations measured above alpha, for wild (liberal with few error df) and for fit_se.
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
  // tobit with its defaults (the scale model on every main effect, the parametric bootstrap)
  // holds alpha on the thesis: no warning; today's common-σ F-scale test and the F-scale reference
  // of a scale model warn, naming what to use instead.
  spec.test = AnovaTest::kTobit;
  EXPECT_EQ(AnovaTestCaveat(spec), "");
  spec.scale = TobitScale::kCommon;
  spec.bootstrap = 0;
  const std::string tobit = AnovaTestCaveat(spec);
  EXPECT_EQ(tobit.rfind("analysis.anova.test: tobit with scale: common ", 0), 0u) << tobit;
  EXPECT_NE(tobit.find("above alpha"), std::string::npos) << tobit;
  EXPECT_NE(tobit.find("use the defaults scale: main, bootstrap: 199"), std::string::npos) << tobit;
  EXPECT_EQ(tobit.find('\n'), std::string::npos);  // one line
  spec.scale = TobitScale::kMain;
  const std::string reference = AnovaTestCaveat(spec);
  EXPECT_EQ(reference.rfind("analysis.anova.bootstrap: 0 ", 0), 0u) << reference;
  EXPECT_NE(reference.find("use bootstrap: 199"), std::string::npos) << reference;
  spec.scale = TobitScale::kCommon;
  spec.bootstrap = 199;  // the bootstrap of the wrong (common-σ) model does not repair it
  EXPECT_EQ(AnovaTestCaveat(spec), tobit);
  spec.test = AnovaTest::kWild;  // liberal with few error df (r = 1 on the thesis)
  const std::string wild = AnovaTestCaveat(spec);
  EXPECT_EQ(wild.rfind("analysis.anova.test: wild ", 0), 0u) << wild;
  EXPECT_NE(wild.find("at r = 1 use test: f"), std::string::npos) << wild;
  EXPECT_EQ(wild.find('\n'), std::string::npos);
  spec.test = AnovaTest::kF;
  spec.weights = AnovaWeights::kFitSe;
  const std::string weights = AnovaTestCaveat(spec);
  EXPECT_EQ(weights.rfind("analysis.anova.weights: fit_se ", 0), 0u) << weights;
  EXPECT_NE(weights.find("use weights: none"), std::string::npos) << weights;
}

}  // namespace
}  // namespace vodoe::doe
