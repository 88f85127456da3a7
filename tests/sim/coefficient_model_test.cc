// The thesis' chapter-4 coefficient models and the non-positive-value policy: evaluated at
// their own 16 design points they give exactly the 16 non-positive values listed in
// thesis_models.yaml; the thesis policy takes |N|, |K| and drops the Gauss-Markov term there,
// recording every change; without a policy the error names the cell, coefficient and value.
#include <cmath>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "sim/vo_error/coefficient_model.h"
#include "sim/vo_error/thesis_models.h"

namespace vodoe::sim {
namespace {

std::string Cell(double h, double tav, bool yf, double light) {
  std::ostringstream s;
  s << "(" << h << ", " << tav << ", " << (yf ? "yes" : "no") << ", " << light << ")";
  return s.str();
}

TEST(CoefficientModel, ThesisModelsGiveTheSixteenListedNonPositiveValues) {
  const NoiseModelSet models = ThesisNoiseModels();
  std::vector<CoefficientAdjustment> all;
  for (double light : {100.0, 250.0})
    for (bool yf : {false, true})
      for (double tav : {0.2, 0.6})
        for (double h : {1.0, 2.0}) {
          const EvaluatedNoise e = EvaluateNoiseModels(models, {{"height", h}, {"tav", tav}, {"light", light}}, yf,
                                                       NonPositivePolicy::kThesis, Cell(h, tav, yf, light));
          for (const auto& c : e.coefficients) {
            EXPECT_GE(c.N, 0.0);
            EXPECT_GE(c.K, 0.0);
            EXPECT_TRUE(!c.HasGaussMarkov() || (c.T_B > 0.0 && c.Q_B > 0.0));
          }
          all.insert(all.end(), e.adjustments.begin(), e.adjustments.end());
        }
  EXPECT_EQ(all.size(), 16u);
  std::set<std::string> seen;
  for (const auto& a : all) seen.insert(a.cell + " " + a.coefficient + "_" + kAxisNames[a.axis]);
  // A few of the list of thesis_models.yaml, with their values.
  EXPECT_TRUE(seen.count(Cell(1, 0.6, false, 250) + " T_B_x"));
  EXPECT_TRUE(seen.count(Cell(1, 0.2, false, 250) + " T_B_z"));
  EXPECT_TRUE(seen.count(Cell(1, 0.2, false, 250) + " Q_B_z"));
  EXPECT_TRUE(seen.count(Cell(2, 0.6, true, 100) + " T_B_y"));
  EXPECT_TRUE(seen.count(Cell(2, 0.2, false, 100) + " N_x"));
  for (const auto& a : all) {
    if (a.cell == Cell(1, 0.6, false, 250) && a.coefficient == "T_B") {
      EXPECT_NEAR(a.value, -5.3, 0.05);
    }
    if (a.cell == Cell(1, 0.2, false, 250) && a.coefficient == "T_B") {
      EXPECT_NEAR(a.value, -90.5, 0.05);
    }
    if (a.cell == Cell(2, 0.6, true, 100) && a.coefficient == "T_B") {
      EXPECT_NEAR(a.value, -40.8, 0.05);
    }
  }
}

TEST(CoefficientModel, WithoutPolicyTheErrorNamesCellCoefficientAndValue) {
  try {
    EvaluateNoiseModels(ThesisNoiseModels(), {{"height", 1}, {"tav", 0.6}, {"light", 250}}, false,
                        NonPositivePolicy::kError, "run 11 (height=1, tav=0.6, yf=no, light=250)");
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("run 11 (height=1, tav=0.6, yf=no, light=250)"), std::string::npos) << what;
    EXPECT_NE(what.find("T_B on axis x"), std::string::npos) << what;
    EXPECT_NE(what.find("evaluates to -5.29559"), std::string::npos) << what;
  }
}

TEST(CoefficientModel, ThesisPolicyTakesAbsoluteValuesAndDropsGaussMarkov) {
  AxisNoiseCoefficients raw{};
  raw[0] = {.N = -2e-4, .K = 1e-3, .T_B = 10.0, .Q_B = 1e-5};
  raw[1] = {.N = 1e-4, .K = -3e-3, .T_B = -4.0, .Q_B = 1e-5};
  raw[2] = {.N = 1e-4, .K = 0.0, .T_B = 10.0, .Q_B = 0.0};
  const EvaluatedNoise e = ApplyNonPositivePolicy(raw, NonPositivePolicy::kThesis, "cell");
  EXPECT_EQ(e.coefficients[0].N, 2e-4);
  EXPECT_EQ(e.coefficients[0].T_B, 10.0);
  EXPECT_EQ(e.coefficients[1].K, 3e-3);
  EXPECT_FALSE(e.coefficients[1].HasGaussMarkov());
  EXPECT_FALSE(e.coefficients[2].HasGaussMarkov());
  EXPECT_EQ(e.adjustments.size(), 4u);  // N_x, K_y, T_B_y, Q_B_z
}

TEST(CoefficientModel, MissingFactorIsNamed) {
  LinearCoefficientModel m{{"wind"}, {1.0, 2.0}, true};
  try {
    m.Evaluate({{"height", 1.0}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'wind'"), std::string::npos);
  }
}

}  // namespace
}  // namespace vodoe::sim
