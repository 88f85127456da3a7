#include "doe/anova_test_caveat.h"

namespace vodoe::doe {

std::string AnovaTestCaveat(const AnalysisSpec::Anova& spec) {
  if (spec.test == AnovaTest::kTobit && spec.scale == TobitScale::kCommon) {
    return "analysis.anova.test: tobit with scale: common assumes one latent normal spread in every cell; on fitted "
           "noise terms whose cell spreads differ (up to 20x on the thesis' N_x) it rejects true nulls above alpha "
           "(N_x 0.24 with bootstrap: 0 and 0.22 with bootstrap: 199, N_y 0.17 and 0.15, of cell-centred thesis data "
           "at r = 3; K holds alpha; README 'Tests for responses at their bound'): use the defaults scale: main, "
           "bootstrap: 199, or test: f.";
  }
  if (spec.test == AnovaTest::kTobit && spec.bootstrap == 0) {
    return "analysis.anova.bootstrap: 0 refers the Tobit likelihood ratio with a scale model to F on the F scale, which "
           "does not count the scale model's coefficients and rejects true nulls above alpha (scale: main: 0.07-0.08 on "
           "N_x, N_y, K_x, K_y of cell-centred thesis data at r = 3; README 'Tests for responses at their bound'): use "
           "bootstrap: 199 (the default).";
  }
  if (spec.test == AnovaTest::kWild) {
    return "analysis.anova.test: wild refers each Wald statistic to a bootstrap whose errors carry only the residual "
           "degrees of freedom of the model without the term; with few of them it rejects true nulls above alpha "
           "(0.10-0.12 on cell-centred thesis data at r = 1 with the 2-way model, 5 error df; 0.06-0.08 with model: "
           "main, 11 df; it holds alpha at r = 3; README 'Tests for responses at their bound'): at r = 1 use test: f.";
  }
  if (spec.weights == AnovaWeights::kFitSe) {
    return "analysis.anova.weights: fit_se weighs by the Allan fits' standard errors, which are not the "
           "flight-to-flight spread near the bound 0 (up to 5x it on the thesis' N_x, unevenly across cells); the "
           "weighted F test rejects true nulls above alpha (0.06-0.21 on cell-centred thesis data, README 'Tests for "
           "responses at their bound'): use weights: none.";
  }
  return "";
}

}  // namespace vodoe::doe
