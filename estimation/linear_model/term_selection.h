// ANOVA-driven choice of the regressors of a parametric model (thesis chapter 4): run the
// ANOVA of a response on the candidate factors, keep the terms a stated rule selects, then fit
// the least-squares model y = a + b·x1 + c·x2 + … on the kept terms in natural units (Table 4.1),
// optionally separately for each level of a qualitative factor (the thesis' fits with and
// without yaw following, Tables 4.2 and 4.3).
//
//   TermSelectionRule rule{.kind = TermSelectionRule::Kind::kPValueBelow, .alpha = 0.05};
//   std::vector<SelectedModel> fits = SelectAndFit(data, y, ModelTerms::MainEffects(3), rule, "yf");
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimation/linear_model/anova.h"
#include "estimation/linear_model/factorial_data.h"
#include "estimation/linear_model/model_terms.h"
#include "estimation/linear_model/regression.h"

namespace vodoe::estimation {

struct TermSelectionRule {
  enum class Kind {
    kPValueBelow,  // keep every term with p < alpha
    kLargestF,     // keep the `count` terms of largest F (ties broken by model order)
  };
  Kind kind = Kind::kPValueBelow;
  double alpha = 0.05;  // kPValueBelow: the significance level, in (0, 1)
  int count = 2;        // kLargestF: how many terms, >= 1
  SumOfSquares type = SumOfSquares::kTypeIII;  // of the ANOVA that ranks the terms
};

// Throws std::invalid_argument naming the field and value when the rule is malformed.
void ValidateRule(const TermSelectionRule& rule);

struct TermSelection {
  AnovaTable anova;                   // the ANOVA the choice was made on
  std::vector<std::size_t> selected;  // indices into the model's terms, in model order
  std::vector<std::string> names;     // their names ("tav", "height*tav")
};

// Applies `rule` to an ANOVA table.
TermSelection SelectTerms(const AnovaTable& anova, const TermSelectionRule& rule);

struct SelectedModel {
  std::string split_factor;  // empty when not split
  std::string split_level;   // the level of split_factor this fit is for
  std::vector<std::size_t> rows;  // rows of the table used
  TermSelection selection;
  RegressionFit fit;         // y on the selected terms in natural units (an interaction = product)
};

// ANOVA of `y` on `terms` (over the rows of each level of `split_by` when given; that factor must
// not appear in `terms`), selection by `rule`, then the regression. Factors used as regressors
// need numeric values (natural units); a text factor is rejected by name. When no term is
// selected the fit is the intercept-only model (the mean).
std::vector<SelectedModel> SelectAndFit(const FactorialData& data, const Eigen::Ref<const Eigen::VectorXd>& y,
                                        const ModelTerms& terms, const TermSelectionRule& rule,
                                        const std::optional<std::string>& split_by = std::nullopt,
                                        const RegressionOptions& regression = {});

}  // namespace vodoe::estimation
