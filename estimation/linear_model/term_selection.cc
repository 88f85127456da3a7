#include "estimation/linear_model/term_selection.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace vodoe::estimation {

void ValidateRule(const TermSelectionRule& rule) {
  if (rule.kind == TermSelectionRule::Kind::kPValueBelow && !(rule.alpha > 0.0 && rule.alpha < 1.0)) {
    throw std::invalid_argument("TermSelectionRule.alpha is " + std::to_string(rule.alpha) +
                                "; a significance level must lie in (0, 1).");
  }
  if (rule.kind == TermSelectionRule::Kind::kLargestF && rule.count < 1) {
    throw std::invalid_argument("TermSelectionRule.count is " + std::to_string(rule.count) +
                                "; at least one term must be kept.");
  }
}

TermSelection SelectTerms(const AnovaTable& anova, const TermSelectionRule& rule) {
  ValidateRule(rule);
  TermSelection s;
  s.anova = anova;
  const std::size_t t = anova.sources.size();
  if (rule.kind == TermSelectionRule::Kind::kPValueBelow) {
    for (std::size_t i = 0; i < t; ++i) {
      if (anova.sources[i].p < rule.alpha) s.selected.push_back(i);
    }
  } else {
    std::vector<std::size_t> order(t);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return anova.sources[a].f > anova.sources[b].f; });
    order.resize(std::min<std::size_t>(t, static_cast<std::size_t>(rule.count)));
    std::sort(order.begin(), order.end());
    s.selected = order;
  }
  for (std::size_t i : s.selected) s.names.push_back(anova.sources[i].name);
  return s;
}

namespace {

SelectedModel FitOne(const FactorialData& data, const Eigen::VectorXd& y, const ModelTerms& terms,
                     const TermSelectionRule& rule, const RegressionOptions& regression) {
  SelectedModel m;
  const AnovaModel model(data, terms, {.type = rule.type});
  m.selection = SelectTerms(model.Analyze(y), rule);
  Eigen::MatrixXd x(static_cast<Eigen::Index>(data.Rows()), static_cast<Eigen::Index>(m.selection.selected.size()));
  for (std::size_t k = 0; k < m.selection.selected.size(); ++k) {
    Eigen::VectorXd column = Eigen::VectorXd::Ones(x.rows());
    for (std::size_t f : terms[m.selection.selected[k]]) {
      const FactorColumn& c = data.Column(f);
      if (!c.quantitative && std::isnan(c.level_values.front())) {
        throw std::invalid_argument("Factor '" + c.name +
                                    "' has text levels, so it cannot be a regressor in natural units; "
                                    "code its levels as numbers.");
      }
      column = column.cwiseProduct(c.values);
    }
    x.col(static_cast<Eigen::Index>(k)) = column;
  }
  m.fit = FitRegression(x, y, m.selection.names, regression);
  return m;
}

}  // namespace

std::vector<SelectedModel> SelectAndFit(const FactorialData& data, const Eigen::Ref<const Eigen::VectorXd>& y,
                                        const ModelTerms& terms, const TermSelectionRule& rule,
                                        const std::optional<std::string>& split_by,
                                        const RegressionOptions& regression) {
  ValidateRule(rule);
  std::vector<SelectedModel> out;
  if (!split_by) {
    SelectedModel m = FitOne(data, y, terms, rule, regression);
    m.rows.resize(data.Rows());
    std::iota(m.rows.begin(), m.rows.end(), std::size_t{0});
    out.push_back(std::move(m));
    return out;
  }
  const std::size_t split = data.IndexOf(*split_by);
  for (const auto& t : terms.Terms()) {
    if (std::find(t.begin(), t.end(), split) != t.end()) {
      throw std::invalid_argument("The model uses '" + *split_by +
                                  "', the factor it is split by; remove it from the terms.");
    }
  }
  const FactorColumn& c = data.Column(split);
  for (int level = 0; level < c.Levels(); ++level) {
    const std::vector<std::size_t> rows = data.RowsAtLevel(split, level);
    // The sub-table without the split factor (constant there); term indices shift past it.
    FactorialData sub;
    const FactorialData all = data.Subset(rows);
    for (std::size_t f = 0; f < all.Factors(); ++f) {
      if (f == split) continue;
      const FactorColumn& col = all.Column(f);
      if (col.quantitative) {
        sub.AddCovariate(col.name, col.values);
      } else if (!std::isnan(col.level_values.front())) {
        sub.AddQualitativeNumeric(col.name, col.values);
      } else {
        std::vector<std::string> labels;
        for (int code : col.codes) labels.push_back(col.level_names[code]);
        sub.AddQualitative(col.name, labels);
      }
    }
    std::vector<Term> shifted;
    for (const auto& t : terms.Terms()) {
      Term s;
      for (std::size_t f : t) s.push_back(f > split ? f - 1 : f);
      shifted.push_back(s);
    }
    Eigen::VectorXd ys(static_cast<Eigen::Index>(rows.size()));
    for (std::size_t i = 0; i < rows.size(); ++i) ys[static_cast<Eigen::Index>(i)] = y[static_cast<Eigen::Index>(rows[i])];
    SelectedModel m = FitOne(sub, ys, ModelTerms(shifted), rule, regression);
    m.split_factor = *split_by;
    m.split_level = c.level_names[level];
    m.rows = rows;
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace vodoe::estimation
