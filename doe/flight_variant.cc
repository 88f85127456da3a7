#include "doe/flight_variant.h"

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

// What sets each full-design cell's flight, as text: the variant's own flight-section keys and
// the text (without levels) of the last entry matching the cell. Equal text, equal flight.
std::vector<std::string> CellSettingsText(const std::string& base, const std::vector<YamlReader>& entries,
                                          const std::vector<CellFlightSettings>& parsed, std::size_t k) {
  std::vector<std::string> out(std::size_t{1} << k, base + "\x1f");
  for (std::size_t c = 0; c < out.size(); ++c) {
    for (std::size_t i = entries.size(); i-- > 0;) {
      bool match = true;
      for (const auto& [f, l] : parsed[i].levels) match = match && static_cast<int>((c >> f) & 1U) == l;
      if (match) {
        out[c] += FlowText(Without(entries[i].Node(), {"levels"}));
        break;
      }
    }
  }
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
  out.push_back({.name = "the scenario's flight", .yaml = "", .scenario = scenario, .same_as = {}});
  settings.push_back(CellSettingsText("", scenario_cells, scenario.simulation.cell_flights, k));

  const YamlReader search = root.Child("studies").Child("plan").Child("search");
  std::set<std::string> names;
  for (const YamlReader& v : search.Sequence("flight_variants")) {
    const std::string name = v.Require<std::string>("name");
    if (name.empty() || !names.insert(name).second) {
      v.Fail("name", "expected a name no other variant has, e.g. \"6 laps at TAV 0.6\"");
    }
    FlightVariant fv{.name = name, .yaml = "", .scenario = scenario, .same_as = {}};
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
    settings.push_back(CellSettingsText(base.size() > 0 ? FlowText(base) : "", entries,
                                        fv.scenario.simulation.cell_flights, k));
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
