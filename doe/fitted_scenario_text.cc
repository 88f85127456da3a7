#include "doe/fitted_scenario_text.h"

#include <charconv>
#include <sstream>

namespace vodoe::doe {

std::string YamlNumber(double v) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

std::string YamlQuoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string FactorsYaml(const Manifest& manifest) {
  std::ostringstream y;
  y << "factors:\n";
  for (const Factor& f : manifest.factors) {
    y << "  - {name: " << YamlQuoted(f.name);
    if (!f.unit.empty()) y << ", unit: " << YamlQuoted(f.unit);
    y << ", levels: [";
    for (std::size_t i = 0; i < f.labels.size(); ++i) {
      y << (i ? ", " : "") << (f.IsQuantitative() ? YamlNumber(f.values[i]) : YamlQuoted(f.labels[i]));
    }
    y << "]" << (f.IsQuantitative() ? "" : ", kind: qualitative") << "}\n";
  }
  return y.str();
}

std::string AnalysisYaml(const AnalysisSpec& a) {
  std::ostringstream y;
  y << "analysis:\n  noise_model: " << estimation::NoiseModelName(a.noise_model) << "\n  taus: " << TauGridName(a.taus)
    << "\n  estimator: " << (a.estimator == estimation::AllanEstimator::kNonOverlapping ? "non_overlapping" : "overlapping")
    << "\n  ident: {method: " << estimation::ToString(a.ident.method) << ", order: " << a.ident.order
    << ", block_rows: " << a.ident.block_rows << ", feedthrough: " << (a.ident.feedthrough ? "true" : "false")
    << "}\n  anova: {model: " << AnovaModelChoiceName(a.anova.model) << ", sstype: " << a.anova.sstype
    << ", alpha: " << YamlNumber(a.anova.alpha);
  if (a.anova.test != AnovaTest::kF) y << ", test: " << AnovaTestName(a.anova.test);
  if (a.anova.test == AnovaTest::kPermutation) y << ", permutations: " << a.anova.permutations;
  if (a.anova.test == AnovaTest::kWild) {
    y << ", hc: " << estimation::HcTypeName(a.anova.hc) << ", auxiliary: " << WildAuxiliaryName(a.anova.auxiliary)
      << ", bootstrap: " << a.anova.bootstrap;
  }
  if (a.anova.weights != AnovaWeights::kNone) y << ", weights: " << AnovaWeightsName(a.anova.weights);
  y << "}\n";
  return y.str();
}

}  // namespace vodoe::doe
