#include "doe/sweep.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <set>
#include <stdexcept>

#include "doe/yaml_edit.h"
#include "doe/yaml_reader.h"

namespace vodoe::doe {
namespace {

// The location prefix the loader puts on a message about a variant, stripped so that the
// message can be re-anchored at the sweep section.
constexpr const char* kVariantSource = "<sweep variant>";

std::string Location(const std::string& source, const YAML::Mark& mark) {
  std::string s = source;
  if (mark.line >= 0) s += ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
  return s;
}

[[noreturn]] void FailAt(const std::string& source, const YAML::Node& node, const std::string& key,
                         const std::string& message) {
  throw ScenarioError(Location(source, node.Mark()) + ": " + key + ": " + message);
}

// "<sweep variant>:12:5: flight.trajectory.laps: expected …" → "flight.trajectory.laps: expected …".
std::string StripVariantLocation(const std::string& message) {
  std::string m = message;
  const std::string prefix = kVariantSource;
  if (m.rfind(prefix, 0) != 0) return m;
  m = m.substr(prefix.size());
  // ":line:column" (optional), then ": ".
  std::size_t i = 0;
  for (int part = 0; part < 2 && i < m.size() && m[i] == ':'; ++part) {
    std::size_t j = i + 1;
    while (j < m.size() && std::isdigit(static_cast<unsigned char>(m[j]))) ++j;
    if (j == i + 1) break;
    i = j;
  }
  if (m.compare(i, 2, ": ") == 0) i += 2;
  return m.substr(i);
}

std::string Sanitize(const std::string& text) {
  std::string s;
  for (char c : text) {
    const bool keep = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '+' || c == '-';
    if (keep) {
      s += c;
    } else if (!s.empty() && s.back() != '_') {
      s += '_';
    }
  }
  if (s.size() > 40) s.resize(40);  // a mapping or a long list: its start names it
  while (!s.empty() && s.back() == '_') s.pop_back();
  return s.empty() ? "value" : s;
}

std::uint64_t SplitMix64(std::uint64_t x) {
  // Steele, Lea & Flood, "Fast splittable pseudorandom number generators", OOPSLA 2014: the
  // finaliser of SplitMix64 (golden-gamma increment, then two xor-shift-multiply rounds).
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

struct ParsedAxis {
  SweepAxis axis;
  YAML::Node key_node;
  std::vector<YAML::Node> value_nodes;
  std::string where;  // "sweep.axes[0]"
};

std::vector<ParsedAxis> ParseAxes(const YAML::Node& section, const std::string& source, bool& zip) {
  YAML::Node list;
  std::string base = "sweep";
  zip = false;
  if (section.IsSequence()) {
    list = section;
  } else if (section.IsMap()) {
    const YamlReader r(section, "sweep", source);
    r.AllowKeys({"axes", "zip"});
    zip = r.Get<bool>("zip", false);
    if (!r.Has("axes")) r.Fail("", "a sweep needs 'axes': a list of {key: KEY.PATH, values: [...]}");
    list = section["axes"];
    base = "sweep.axes";
    if (!list.IsSequence()) r.Fail("axes", "expected a list of {key: KEY.PATH, values: [...]}");
  } else {
    FailAt(source, section, "sweep", "expected a list of axes {key: KEY.PATH, values: [...]}, or a mapping with axes: and zip:");
  }
  if (list.size() == 0) FailAt(source, list, base, "the sweep has no axes; give at least one {key: KEY.PATH, values: [...]}");
  std::vector<ParsedAxis> axes;
  std::set<std::string> keys;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string where = base + "[" + std::to_string(i) + "]";
    if (!list[i].IsMap()) FailAt(source, list[i], where, "expected a mapping {key: KEY.PATH, values: [...]}");
    const YamlReader r(list[i], where, source);
    r.AllowKeys({"key", "values"});
    ParsedAxis a;
    a.where = where;
    a.axis.key = r.Require<std::string>("key");
    a.key_node = list[i]["key"];
    try {
      const std::vector<std::string> segments = SplitKeyPath(a.axis.key);
      if (segments.front() == "sweep") r.Fail("key", "the sweep section itself cannot be swept");
      a.axis.label = segments.back();
    } catch (const std::invalid_argument& e) {
      r.Fail("key", e.what());
    }
    if (!keys.insert(a.axis.key).second) r.Fail("key", "the key '" + a.axis.key + "' is swept twice; give each key one axis");
    if (!r.Has("values")) r.Fail("", "the axis of '" + a.axis.key + "' has no 'values' list");
    const YAML::Node values = list[i]["values"];
    if (!values.IsSequence()) r.Fail("values", "expected a list of the values '" + a.axis.key + "' takes");
    if (values.size() == 0) r.Fail("values", "the list of values of '" + a.axis.key + "' is empty; give at least one");
    std::set<std::string> seen;
    for (std::size_t k = 0; k < values.size(); ++k) {
      const std::string text = EmitFlow(values[k]);
      if (!seen.insert(text).second) {
        FailAt(source, values[k], where + ".values[" + std::to_string(k) + "]",
               "the value " + text + " of '" + a.axis.key + "' is listed twice");
      }
      a.axis.values.push_back(text);
      a.value_nodes.push_back(values[k]);
    }
    axes.push_back(std::move(a));
  }
  // Two axes ending in the same key ("flight.vo.rate", "flight.mocap.rate") are labelled by their full key.
  std::map<std::string, int> label_count;
  for (const ParsedAxis& a : axes) ++label_count[a.axis.label];
  for (ParsedAxis& a : axes) {
    if (label_count[a.axis.label] > 1) a.axis.label = a.axis.key;
  }
  if (zip) {
    for (const ParsedAxis& a : axes) {
      if (a.axis.values.size() != axes.front().axis.values.size()) {
        FailAt(source, a.key_node, a.where + ".values",
               "zip: true pairs the i-th values of every axis, but '" + a.axis.key + "' has " +
                   std::to_string(a.axis.values.size()) + " values and '" + axes.front().axis.key + "' has " +
                   std::to_string(axes.front().axis.values.size()));
      }
    }
  }
  return axes;
}

}  // namespace

std::uint64_t VariantSeed(std::uint64_t seed, const std::vector<int>& value_index) {
  std::uint64_t s = seed;
  for (int i : value_index) s = SplitMix64(s ^ SplitMix64(static_cast<std::uint64_t>(i) + 1));
  return s;
}

Sweep ExpandSweep(const Scenario& scenario) {
  const std::string& source = scenario.source;
  const YAML::Node root = ParseYaml(scenario.text, source);
  if (!root.IsMap() || !root["sweep"].IsDefined() || root["sweep"].IsNull()) {
    throw ScenarioError(source + ": the scenario has no 'sweep:' section; add one with the axes to sweep, e.g. "
                        "sweep: [{key: flight.trajectory.laps, values: [2, 8]}]");
  }
  Sweep sweep;
  sweep.name = DisplayName(scenario);
  std::vector<ParsedAxis> axes = ParseAxes(root["sweep"], source, sweep.zip);
  for (const ParsedAxis& a : axes) sweep.axes.push_back(a.axis);

  // The combinations: the i-th of every axis (zip), or the grid with the last axis fastest.
  std::vector<std::vector<int>> combos;
  if (sweep.zip) {
    for (std::size_t i = 0; i < axes.front().axis.values.size(); ++i) combos.emplace_back(axes.size(), static_cast<int>(i));
  } else {
    double count = 1.0;
    for (const ParsedAxis& a : axes) count *= static_cast<double>(a.axis.values.size());
    if (count > 10000.0) {
      FailAt(source, root["sweep"], "sweep", "the grid has " + std::to_string(static_cast<long long>(count)) +
                                                 " variants; at most 10000 are supported (use zip: true or fewer values)");
    }
    const auto total = static_cast<std::size_t>(count);
    for (std::size_t t = 0; t < total; ++t) {
      std::vector<int> index(axes.size(), 0);
      std::size_t rest = t;
      for (std::size_t a = axes.size(); a-- > 0;) {
        index[a] = static_cast<int>(rest % axes[a].axis.values.size());
        rest /= axes[a].axis.values.size();
      }
      combos.push_back(std::move(index));
    }
  }
  YAML::Node base = YAML::Clone(root);
  base.remove("sweep");
  const bool seed_swept = [&] {
    for (const ParsedAxis& a : axes) {
      if (a.axis.key == "seed") return true;
    }
    return false;
  }();
  const std::uint64_t order_seed = scenario.design.order_seed.value_or(scenario.seed);

  std::set<std::string> names;
  for (std::size_t v = 0; v < combos.size(); ++v) {
    SweepVariant variant;
    variant.index = static_cast<int>(v);
    variant.value_index = sweep.zip ? std::vector<int>{combos[v].front()} : combos[v];
    YAML::Node tree = YAML::Clone(base);
    std::string name;
    for (std::size_t a = 0; a < axes.size(); ++a) {
      const int k = combos[v][a];
      variant.values.push_back(axes[a].axis.values[static_cast<std::size_t>(k)]);
      name += (a ? "_" : "") + Sanitize(axes[a].axis.label) + "-" + Sanitize(axes[a].axis.values[static_cast<std::size_t>(k)]);
    }
    if (!names.insert(name).second) {
      name += "-" + std::to_string(v + 1);
      names.insert(name);
    }
    variant.name = name;
    if (!seed_swept) tree["seed"] = VariantSeed(scenario.seed, variant.value_index);
    if (!tree["design"].IsDefined() || tree["design"].IsNull()) tree["design"] = YAML::Node(YAML::NodeType::Map);
    if (!tree["design"].IsMap()) FailAt(source, root["design"], "design", "expected a mapping of keys to values");
    if (!tree["design"]["order_seed"].IsDefined()) tree["design"]["order_seed"] = order_seed;
    tree["name"] = sweep.name + "/" + name;
    // The axis values, in order; the first one that the loader rejects is reported at its line.
    std::size_t last_axis = 0;
    try {
      for (std::size_t a = 0; a < axes.size(); ++a) {
        last_axis = a;
        SetKeyPath(tree, axes[a].axis.key, axes[a].value_nodes[static_cast<std::size_t>(combos[v][a])]);
      }
    } catch (const std::invalid_argument& e) {
      FailAt(source, axes[last_axis].key_node, axes[last_axis].where + ".key",
             "the key path '" + axes[last_axis].axis.key + "' does not fit the scenario: " + e.what());
    }
    const std::string text = EmitYaml(tree);
    try {
      variant.scenario = LoadScenarioText(text, kVariantSource);
      variant.design = BuildScenarioDesign(variant.scenario);
    } catch (const ScenarioError& e) {
      const std::string inner = StripVariantLocation(e.what());
      // Which axis: an unknown key names the key path's last segment; otherwise the axis whose
      // key the message names, else the last axis with a value that differs from the base.
      std::size_t culprit = axes.size();
      for (std::size_t a = 0; a < axes.size() && culprit == axes.size(); ++a) {
        const std::vector<std::string> segments = SplitKeyPath(axes[a].axis.key);
        if (inner.find("unknown key '" + segments.back() + "'") != std::string::npos) {
          FailAt(source, axes[a].key_node, axes[a].where + ".key",
                 "the scenario has no key '" + axes[a].axis.key + "': " + inner);
        }
      }
      for (std::size_t a = 0; a < axes.size() && culprit == axes.size(); ++a) {
        if (inner.find(axes[a].axis.key) != std::string::npos) culprit = a;
      }
      if (culprit == axes.size()) culprit = axes.size() - 1;
      const std::size_t k = static_cast<std::size_t>(combos[v][culprit]);
      FailAt(source, axes[culprit].value_nodes[k], axes[culprit].where + ".values[" + std::to_string(k) + "]",
             "the variant " + variant.name + " is not a valid scenario: " + inner);
    }
    variant.scenario.source = source + " (sweep variant " + variant.name + ")";
    sweep.variants.push_back(std::move(variant));
  }
  return sweep;
}

std::int64_t VariantFlightCount(const SweepVariant& variant, int campaigns) {
  return static_cast<std::int64_t>(campaigns) * static_cast<std::int64_t>(variant.design.runs.size());
}

int VariantShardIndex(std::int64_t offset, int shard_index, int shard_count) {
  const std::int64_t n = shard_count;
  return static_cast<int>(((shard_index - offset) % n + n) % n);
}

std::vector<std::int64_t> VariantFlightOffsets(const Sweep& sweep, int campaigns) {
  std::vector<std::int64_t> offsets;
  std::int64_t total = 0;
  for (const SweepVariant& v : sweep.variants) {
    offsets.push_back(total);
    total += VariantFlightCount(v, campaigns);
  }
  return offsets;
}

}  // namespace vodoe::doe
