// The pieces of the scenario text `vodoe fit` writes that do not depend on the error model: YAML
// scalars that read back exactly, the manifest's factors, and the analysis section — shared by
// the noise-term route (doe/noise_term_models.h) and the spectral route (doe/spectral_scenario.h).
#pragma once

#include <string>

#include "doe/analysis_spec.h"
#include "doe/manifest.h"

namespace vodoe::doe {

// The shortest text that reads back as v (std::to_chars).
std::string YamlNumber(double v);
// A double-quoted YAML scalar that reads back as s.
std::string YamlQuoted(const std::string& s);
// "factors:\n  - {name: …, levels: […]}\n…" of the manifest's factors.
std::string FactorsYaml(const Manifest& manifest);
// "analysis:\n  noise_model: …\n…" reproducing `analysis`.
std::string AnalysisYaml(const AnalysisSpec& analysis);

}  // namespace vodoe::doe
