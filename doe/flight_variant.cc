#include "doe/flight_variant.h"

#include <algorithm>
#include <set>

#include "doe/cell_levels.h"
#include "doe/yaml_reader.h"

namespace vodoe::doe {
namespace {

// A node in YAML flow style on one line ("{levels: {tav: 0.6}, trajectory: {laps: 6}}").
std::string FlowText(const YAML::Node& node) {
  YAML::Emitter e;
  e << YAML::Flow << node;
  return e.c_str();
}

// `node` without the keys in `drop` (the values keep their marks, so errors still point into the file).
YAML::Node Without(const YAML::Node& node, const std::set<std::string>& drop) {
  YAML::Node out(YAML::NodeType::Map);
  for (const auto& item : node) {
    if (!drop.count(item.first.Scalar())) out[item.first] = item.second;
  }
  return out;
}

// Per full-design cell (standard order, 2^k cells): the last entry whose levels it has, or −1.
std::vector<int> EntryOfCell(const std::vector<CellFlightSettings>& parsed, std::size_t k) {
  std::vector<int> out(std::size_t{1} << k, -1);
  for (std::size_t c = 0; c < out.size(); ++c) {
    for (std::size_t i = parsed.size(); i-- > 0;) {
      bool match = true;
      for (const auto& [f, l] : parsed[i].levels) match = match && static_cast<int>((c >> f) & 1U) == l;
      if (match) {
        out[c] = static_cast<int>(i);
        break;
      }
    }
  }
  return out;
}

// What sets each full-design cell's flight, as text: the variant's own flight-section keys and
// the text (without levels) of the last entry matching the cell. Equal text, equal flight.
std::vector<std::string> CellSettingsText(const std::string& base, const std::vector<YamlReader>& entries,
                                          const std::vector<int>& entry_of) {
  std::vector<std::string> out(entry_of.size(), base + "\x1f");
  for (std::size_t c = 0; c < out.size(); ++c) {
    if (entry_of[c] >= 0) out[c] += FlowText(Without(entries[static_cast<std::size_t>(entry_of[c])].Node(), {"levels"}));
  }
  return out;
}

using Leaves = std::vector<std::pair<std::string, std::string>>;

// The leaves of a mapping as key paths and values, in order, a later one replacing an earlier
// one of the same path: {trajectory: {laps: 6}} → ("trajectory.laps", "6").
void AddLeaves(const YAML::Node& node, const std::string& prefix, Leaves& out) {
  for (const auto& item : node) {
    const std::string key = prefix.empty() ? item.first.Scalar() : prefix + "." + item.first.Scalar();
    if (item.second.IsMap() && item.second.size() > 0) {
      AddLeaves(item.second, key, out);
      continue;
    }
    const std::string value = item.second.IsScalar() ? item.second.Scalar() : FlowText(item.second);
    const auto it = std::find_if(out.begin(), out.end(), [&](const auto& leaf) { return leaf.first == key; });
    if (it != out.end()) {
      it->second = value;
    } else {
      out.emplace_back(key, value);
    }
  }
}

// "trajectory.laps: 6, trajectory.hover_time: 2".
std::string LeavesText(const Leaves& leaves) {
  std::string out;
  for (const auto& [key, value] : leaves) out += (out.empty() ? "" : ", ") + key + ": " + value;
  return out;
}

// Per cell: what it flies over the flight section (the variant's own keys, then its entry's).
std::vector<std::string> CellSettingsLeaves(const YAML::Node& base, const std::vector<YamlReader>& entries,
                                            const std::vector<int>& entry_of) {
  std::vector<std::string> out;
  for (const int e : entry_of) {
    Leaves leaves;
    AddLeaves(base, "", leaves);
    if (e >= 0) AddLeaves(Without(entries[static_cast<std::size_t>(e)].Node(), {"levels"}), "", leaves);
    out.push_back(LeavesText(leaves));
  }
  return out;
}

// The settings a variant writes, one line each with the cells they reach.
std::vector<std::string> Changes(const YAML::Node& base, const std::vector<YamlReader>& entries,
                                 const std::vector<CellFlightSettings>& parsed, const std::vector<int>& entry_of,
                                 const std::vector<Factor>& factors, bool replaces_scenario_cells) {
  std::vector<std::string> out;
  const std::string all = std::to_string(entry_of.size());
  Leaves own;
  AddLeaves(base, "", own);
  if (!own.empty()) out.push_back(LeavesText(own) + " in every cell (over the flight section)");
  for (std::size_t i = 0; i < entries.size(); ++i) {
    Leaves leaves;
    AddLeaves(Without(entries[i].Node(), {"levels"}), "", leaves);
    std::string where;
    for (const auto& [f, l] : parsed[i].levels) {
      const Factor& factor = factors[static_cast<std::size_t>(f)];
      where += (where.empty() ? "" : ", ") + factor.name + " " + factor.labels[static_cast<std::size_t>(l)];
    }
    const auto cells = std::count(entry_of.begin(), entry_of.end(), static_cast<int>(i));
    out.push_back(LeavesText(leaves) + " at " + where + " (" + std::to_string(cells) + " of " + all + " cells)");
  }
  if (replaces_scenario_cells) out.push_back("the scenario's flight.cells replaced by these");
  return out;
}

}  // namespace

std::vector<FlightVariant> ParseFlightVariants(const Scenario& scenario) {
  const YamlReader root(ParseYaml(scenario.text, scenario.source), "", scenario.source);
  std::vector<YamlReader> scenario_cells;
  if (root.Has("flight") && root.Child("flight").Has("cells")) scenario_cells = root.Child("flight").Sequence("cells");
  bool two_level = true;
  for (const Factor& f : scenario.factors) two_level = two_level && f.LevelCount() == 2;
  const std::size_t k = two_level ? scenario.factors.size() : 0;

  std::vector<FlightVariant> out;
  std::vector<std::vector<std::string>> settings;
  FlightVariant own{.name = "the scenario's flight", .yaml = "", .scenario = scenario, .same_as = {}};
  const std::vector<int> scenario_entry_of = EntryOfCell(scenario.simulation.cell_flights, k);
  own.cell_settings = CellSettingsLeaves(YAML::Node(YAML::NodeType::Map), scenario_cells, scenario_entry_of);
  out.push_back(std::move(own));
  settings.push_back(CellSettingsText("", scenario_cells, scenario_entry_of));

  const YamlReader search = root.Child("studies").Child("plan").Child("search");
  std::set<std::string> names;
  const std::vector<YamlReader> listed = search.Sequence("flight_variants");
  for (std::size_t index = 0; index < listed.size(); ++index) {
    const YamlReader& v = listed[index];
    const std::string name = v.Require<std::string>("name");
    if (name.empty() || !names.insert(name).second) {
      v.Fail("name", "expected a name no other variant has, e.g. \"6 laps at TAV 0.6\"");
    }
    FlightVariant fv{.name = name, .yaml = "", .scenario = scenario, .same_as = {}};
    fv.key = "studies.plan.search.flight_variants[" + std::to_string(index) + "]";
    fv.own_cells = v.Has("cells");
    const YAML::Node base = Without(v.Node(), {"name", "cells"});
    const YamlReader base_reader(base, v.Path(), v.Source());
    if (base.size() == 0 && !v.Has("cells")) {
      v.Fail("", "expected flight settings over the scenario's, e.g. "
                 "{name: \"6 laps at TAV 0.6\", cells: [{levels: {tav: 0.6}, trajectory: {laps: 6}}]}");
    }
    if (base.size() > 0) fv.scenario.simulation.flight = ParseCellFlight(base_reader, scenario.simulation.flight);
    const std::vector<YamlReader> entries = v.Has("cells") ? v.Sequence("cells") : scenario_cells;
    if (v.Has("cells") && entries.empty()) {
      v.Fail("cells", "expected a list of {levels: {factor: level}, trajectory: {…}, …} entries");
    }
    fv.scenario.simulation.cell_flights.clear();
    for (const YamlReader& c : entries) {
      fv.scenario.simulation.cell_flights.push_back({.levels = ParseCellLevels(c, scenario.factors),
                                                     .flight = ParseCellFlight(c, fv.scenario.simulation.flight)});
    }
    std::string yaml =
        "flight:                      # flight variant \"" + name + "\", over the scenario's flight section\n";
    for (const auto& item : base) yaml += "  " + item.first.Scalar() + ": " + FlowText(item.second) + "\n";
    yaml += entries.empty() ? "" : "  cells:\n";
    for (const YamlReader& c : entries) yaml += "    - " + FlowText(c.Node()) + "\n";
    fv.yaml = yaml;
    const std::vector<int> entry_of = EntryOfCell(fv.scenario.simulation.cell_flights, k);
    settings.push_back(CellSettingsText(base.size() > 0 ? FlowText(base) : "", entries, entry_of));
    fv.cell_settings = CellSettingsLeaves(base, entries, entry_of);
    fv.changes = Changes(base, v.Has("cells") ? entries : std::vector<YamlReader>{}, fv.scenario.simulation.cell_flights,
                         entry_of, scenario.factors, v.Has("cells") && !scenario_cells.empty());
    out.push_back(std::move(fv));
  }
  for (std::size_t v = 0; v < out.size(); ++v) {
    out[v].same_as.assign(settings[v].size(), static_cast<int>(v));
    for (std::size_t c = 0; c < settings[v].size(); ++c) {
      for (std::size_t u = 0; u < v; ++u) {
        if (settings[u][c] == settings[v][c]) {
          out[v].same_as[c] = out[u].same_as[c];
          break;
        }
      }
    }
  }
  return out;
}

}  // namespace vodoe::doe
