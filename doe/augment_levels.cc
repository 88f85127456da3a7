#include "doe/augment_levels.h"

#include <algorithm>
#include <cmath>

#include "doe/numeric_levels.h"
#include "doe/scenario.h"
#include "doe/yaml_reader.h"

namespace vodoe::doe {

bool HasAugmentLevels(const Scenario& scenario) {
  // Each level checked before it is indexed: yaml-cpp throws on a key of a missing node.
  const YAML::Node root = ParseYaml(scenario.text, scenario.source);
  if (!root.IsMap()) return false;
  const YAML::Node studies = root["studies"];
  if (!studies.IsDefined() || !studies.IsMap()) return false;
  const YAML::Node plan = studies["plan"];
  return plan.IsDefined() && plan.IsMap() && plan["augment"].IsDefined() && !plan["augment"].IsNull();
}

AugmentLevels ParseAugmentLevels(const Scenario& scenario, const std::vector<std::string>& responses) {
  AugmentLevels out;
  out.curvature_sd.assign(responses.size(), 0.0);
  if (!HasAugmentLevels(scenario)) return out;
  const YAML::Node root = ParseYaml(scenario.text, scenario.source);
  const YamlReader r(root["studies"]["plan"]["augment"], "studies.plan.augment", scenario.source);
  if (!r.Node().IsMap()) r.Fail("", "expected a mapping such as {levels: [{factor: height, levels: [1.5]}], curvature_sd: {N_x: 0}}");
  r.AllowKeys({"levels", "curvature_sd"});
  const std::vector<YamlReader> entries = r.Sequence("levels");
  if (!r.Has("levels") || entries.empty()) r.Fail("levels", "expected a list of {factor: NAME, levels: [v1, …]} entries");
  for (const YamlReader& e : entries) {
    if (!e.Node().IsMap()) e.Fail("", "expected {factor: NAME, levels: [v1, …]}");
    e.AllowKeys({"factor", "levels"});
    const std::size_t f = ParseQuantitativeFactor(e, scenario.factors, "a new level needs a number to place it on the pilot's straight line");
    const Factor& factor = scenario.factors[f];
    const std::string& name = factor.name;
    if (factor.LevelCount() != 2) {
      e.Fail("factor", "'" + name + "' has " + std::to_string(factor.LevelCount()) + " levels; the pilot's factors are two-level");
    }
    if (!e.Has("levels")) e.Fail("", "the required key 'levels' is missing");
    const NumericLevels levels = ParseNumericLevels(e, 1, "expected a list of one or more new levels, e.g. [1.5]");
    AugmentLevelSet set{.factor = f, .values = levels.values, .labels = levels.labels, .low = factor.values[0],
                        .high = factor.values[1], .name = name, .factors = scenario.factors};
    for (std::size_t i = 0; i < levels.values.size(); ++i) {
      if (std::find(factor.values.begin(), factor.values.end(), levels.values[i]) != factor.values.end()) {
        e.Fail("levels[" + std::to_string(i) + "]", levels.labels[i] + " is already a level of '" + name +
                                                        "' the pilot flies; give a new one");
      }
      set.name += (i ? ", " : " ") + levels.labels[i];
    }
    if (!(factor.values[0] != factor.values[1])) e.Fail("factor", "'" + name + "' has two equal levels");
    for (const AugmentLevelSet& other : out.sets) {
      if (other.factor == f && other.values == set.values) e.Fail("levels", "the new levels " + set.name + " are listed twice");
    }
    // The factor as the combined campaign flies it: every level, ascending (labels as written).
    Factor& combined = set.factors[f];
    std::vector<std::pair<double, std::string>> all;
    for (std::size_t l = 0; l < 2; ++l) all.emplace_back(factor.values[l], factor.labels[l]);
    for (std::size_t l = 0; l < set.values.size(); ++l) all.emplace_back(set.values[l], set.labels[l]);
    std::sort(all.begin(), all.end());
    combined.values.clear();
    combined.labels.clear();
    for (const auto& [v, label] : all) {
      combined.values.push_back(v);
      combined.labels.push_back(label);
    }
    out.sets.push_back(std::move(set));
  }
  if (r.Has("curvature_sd") && !r.Node()["curvature_sd"].IsNull()) {
    const YamlReader c = r.Child("curvature_sd");
    for (const auto& item : c.Node()) {
      const std::string response = item.first.as<std::string>();
      const auto it = std::find(responses.begin(), responses.end(), response);
      if (it == responses.end()) {
        std::string list;
        for (const std::string& name : responses) list += (list.empty() ? "" : ", ") + name;
        c.Fail(response, "'" + response + "' is not one of studies.plan.responses (" + list + ")");
      }
      const double sd = c.Require<double>(response);
      if (!(std::isfinite(sd) && sd >= 0.0)) c.Fail(response, "expected a finite standard deviation ≥ 0 in the response's units");
      out.curvature_sd[static_cast<std::size_t>(it - responses.begin())] = sd;
    }
  }
  return out;
}

}  // namespace vodoe::doe
