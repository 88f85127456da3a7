#include "doe/scenario.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "doe/cell_levels.h"
#include "doe/design.h"
#include "doe/level_word.h"
#include "doe/resource_limits.h"
#include "doe/unreadable_file.h"
#include "doe/yaml_reader.h"
#include "embedded_scenarios.h"

namespace vodoe::doe {
namespace {

// How one level of a factor's list reads: a quoted scalar is a name whatever it holds; a plain
// one is classified by doe/level_word.h.
LevelWord ReadLevel(const YAML::Node& node) {
  if (node.Tag() == "!") return LevelWord{LevelWordKind::kName, 0.0};  // "!" marks a quoted scalar
  return ClassifyLevelWord(node.Scalar());
}

Factor ParseFactor(const YamlReader& r, std::set<std::string>& seen, int min_levels) {
  r.AllowKeys({"name", "unit", "levels", "kind", "description"});
  Factor f;
  f.name = r.Require<std::string>("name");
  if (f.name.empty()) r.Fail("name", "a factor needs a non-empty name");
  for (char c : f.name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) {
      r.Fail("name", "the factor name '" + f.name +
                         "' may contain only letters, digits and '_' (it is used in model terms such as height*tav)");
    }
  }
  if (!seen.insert(f.name).second) r.Fail("name", "the factor '" + f.name + "' is defined twice");
  f.unit = r.Get<std::string>("unit", "");
  if (!r.Has("levels")) r.Fail("", "the factor '" + f.name + "' has no 'levels' list");
  const YAML::Node levels = r.Node()["levels"];
  if (!levels.IsSequence()) {
    r.Fail("levels", min_levels >= 2 ? "expected a list of two or more levels" : "expected a list of one or more levels");
  }
  if (levels.size() < static_cast<std::size_t>(min_levels)) {
    r.Fail("levels", "the factor '" + f.name + "' has " + std::to_string(levels.size()) + " level" +
                         (levels.size() == 1 ? "" : "s") + "; a factor needs " +
                         (min_levels >= 2 ? "two or more" : "one or more"));
  }
  // Each level is a finite decimal number or a name; a word that reads as a number but is not a
  // usable one is refused (quoting makes it a name), and a list mixing numbers and names must say
  // with `kind:` which it means — a silent qualitative factor with a level "NaN" or "100" flies
  // the wrong campaign.
  const bool kind_given = r.Has("kind");
  const std::string kind = kind_given ? r.Require<std::string>("kind") : "";
  if (kind_given && kind != "quantitative" && kind != "qualitative") {
    r.Fail("kind", "expected 'quantitative' or 'qualitative', found '" + kind + "'");
  }
  std::vector<LevelWord> words;
  std::string first_number, first_name;
  for (const auto& level : levels) {
    if (!level.IsScalar()) r.Fail("levels", "every level must be a number or a name, not a list or mapping");
    LevelWord w = ReadLevel(level);
    const std::string quoted = "'" + level.Scalar() + "'";
    if (w.kind == LevelWordKind::kNonFinite) {
      r.Fail("levels", "the level " + quoted + " of factor '" + f.name +
                           "' is not a finite number; give finite numbers (or quote a name)");
    }
    if (w.kind == LevelWordKind::kOutOfRange) {
      r.Fail("levels", "the level " + quoted + " of factor '" + f.name + "' " + DescribeLevelWordKind(w.kind) +
                           "; give a number from -1.8e308 to 1.8e308 (or quote a name)");
    }
    if (w.kind == LevelWordKind::kOtherNotation) {
      if (kind != "qualitative") {
        r.Fail("levels", "the level " + quoted + " of factor '" + f.name + "' " + DescribeLevelWordKind(w.kind) +
                             "; write it in decimal, or quote it (or set kind: qualitative) if it is a name");
      }
      w.kind = LevelWordKind::kName;
    }
    if (w.kind == LevelWordKind::kNumber && first_number.empty()) first_number = level.Scalar();
    if (w.kind == LevelWordKind::kName && first_name.empty()) first_name = quoted;
    words.push_back(w);
  }
  const bool all_numeric = first_name.empty();
  if (!kind_given && !first_number.empty() && !first_name.empty()) {
    r.Fail("levels", "the levels of factor '" + f.name + "' mix numbers (" + first_number + ") and names (" + first_name +
                         "); set kind: qualitative to take them all as names, or give numbers only");
  }
  if (kind == "quantitative" || (!kind_given && all_numeric)) {
    if (!all_numeric) r.Fail("levels", "a quantitative factor needs numeric levels (or set kind: qualitative)");
    f.kind = FactorKind::kQuantitative;
  } else {
    f.kind = FactorKind::kQualitative;
    if (!f.unit.empty()) r.Fail("unit", "a qualitative factor has no unit");
  }
  std::set<std::string> labels;
  for (std::size_t i = 0; i < levels.size(); ++i) {
    const std::string label = levels[i].Scalar();
    if (!labels.insert(label).second) {
      r.Fail("levels", "the level '" + label + "' of factor '" + f.name + "' is listed twice");
    }
    f.labels.push_back(label);
    f.values.push_back(f.IsQuantitative() ? words[i].value : std::nan(""));
  }
  return f;
}

// The level of `factor` written `text` in design.replicates.cells: its label, or for a quantitative
// factor a number equal to one of its values ("0.60" for 0.6); -1 when none.
int LevelIndex(const Factor& factor, const std::string& text) {
  for (int i = 0; i < factor.LevelCount(); ++i) {
    if (factor.labels[static_cast<std::size_t>(i)] == text) return i;
  }
  if (!factor.IsQuantitative()) return -1;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0') return -1;
  for (int i = 0; i < factor.LevelCount(); ++i) {
    if (factor.values[static_cast<std::size_t>(i)] == v) return i;
  }
  return -1;
}

}  // namespace

std::vector<std::pair<int, int>> ParseCellLevels(const YamlReader& c, const std::vector<Factor>& factors) {
  const YamlReader levels = c.Child("levels");
  if (levels.Node().size() == 0) c.Fail("levels", "expected one or more factor: level pairs, e.g. {tav: 0.6}");
  std::vector<std::pair<int, int>> out;
  for (const auto& item : levels.Node()) {
    const std::string name = item.first.Scalar();
    const auto f = std::find_if(factors.begin(), factors.end(), [&](const Factor& x) { return x.name == name; });
    if (f == factors.end()) {
      std::string known;
      for (const Factor& x : factors) known += (known.empty() ? "" : ", ") + x.name;
      levels.Fail(name, "'" + name + "' is not a factor of the scenario (factors: " + known + ")");
    }
    if (!item.second.IsScalar()) levels.Fail(name, "expected one level of factor '" + name + "'");
    const int level = LevelIndex(*f, item.second.Scalar());
    if (level < 0) {
      std::string known;
      for (const std::string& l : f->labels) known += (known.empty() ? "" : ", ") + l;
      levels.Fail(name, "'" + item.second.Scalar() + "' is not a level of factor '" + name + "' (levels: " + known + ")");
    }
    out.emplace_back(static_cast<int>(f - factors.begin()), level);
  }
  return out;
}

namespace {

// flight.cells: [{levels: {factor: level, …}, trajectory: {…}, …}, …] (doe/scenario_sections.h).
void ParseFlightCells(const YamlReader& root, const std::vector<Factor>& factors, SimulationSections& s) {
  if (!root.Has("flight")) return;
  const YamlReader flight = root.Child("flight");
  if (!flight.Has("cells")) return;
  const std::vector<YamlReader> cells = flight.Sequence("cells");
  if (cells.empty()) flight.Fail("cells", "expected a list of {levels: {factor: level}, trajectory: {…}, …} entries");
  for (const YamlReader& c : cells) {
    if (!c.Node().IsMap()) c.Fail("", "expected a mapping {levels: {factor: level}, trajectory: {…}, …}");
    CellFlightSettings entry;
    entry.levels = ParseCellLevels(c, factors);
    entry.flight = ParseCellFlight(c, s.flight);
    s.cell_flights.push_back(std::move(entry));
  }
}

// design.replicates: a count, or {default: N, cells: [{levels: {factor: level, …}, replicates: M}, …]}.
void ParseReplicates(const YamlReader& r, const std::vector<Factor>& factors, DesignSpec& d) {
  if (!r.Has("replicates") || !r.Node()["replicates"].IsMap()) {
    d.replicates = r.Get<int>("replicates", 1);
    return;
  }
  const YamlReader rr = r.Child("replicates");
  rr.AllowKeys({"default", "cells"});
  d.replicates = rr.Get<int>("default", 1);
  if (d.replicates < 1) rr.Fail("default", "must be 1 or more, found " + std::to_string(d.replicates));
  const std::vector<YamlReader> cells = rr.Sequence("cells");
  if (cells.empty()) rr.Fail("cells", "expected a list of {levels: {factor: level}, replicates: N} entries");
  for (const YamlReader& c : cells) {
    c.AllowKeys({"levels", "replicates"});
    CellReplicates entry;
    entry.replicates = c.Require<int>("replicates");
    if (entry.replicates < 1) c.Fail("replicates", "must be 1 or more, found " + std::to_string(entry.replicates));
    entry.levels = ParseCellLevels(c, factors);
    d.cell_replicates.push_back(entry);
  }
}

DesignSpec ParseDesign(const YamlReader& r, const std::vector<Factor>& factors) {
  const std::size_t factor_count = factors.size();
  r.AllowKeys({"type", "fraction", "generators", "replicates", "center_points", "blocks",
               "block_generators", "randomize", "order_seed"});
  DesignSpec d;
  const std::string type = r.Get<std::string>("type", "full");
  if (type == "full") {
    d.type = DesignType::kFull;
  } else if (type == "fractional") {
    d.type = DesignType::kFractional;
  } else {
    r.Fail("type", "expected 'full' or 'fractional', found '" + type + "'");
  }
  d.fraction = r.Get<int>("fraction", 0);
  d.generators = r.List<std::string>("generators");
  ParseReplicates(r, factors, d);
  d.center_points = r.Get<int>("center_points", 0);
  d.blocks = r.Get<int>("blocks", 1);
  d.block_generators = r.List<std::string>("block_generators");
  d.randomize = r.Get<bool>("randomize", true);
  if (r.Has("order_seed")) d.order_seed = r.Require<std::uint64_t>("order_seed");

  if (d.replicates < 1) r.Fail("replicates", "must be 1 or more, found " + std::to_string(d.replicates));
  if (d.center_points < 0) r.Fail("center_points", "must be 0 or more, found " + std::to_string(d.center_points));
  if (d.blocks < 1) r.Fail("blocks", "must be 1 or more, found " + std::to_string(d.blocks));
  if (d.fraction < 0) r.Fail("fraction", "must be 0 or more, found " + std::to_string(d.fraction));
  if (d.type == DesignType::kFull) {
    if (d.fraction != 0) r.Fail("fraction", "a full design has fraction 0; set type: fractional for a 2^(k-p) design");
    if (!d.generators.empty()) r.Fail("generators", "a full design has no generators; set type: fractional");
  } else {
    if (d.fraction == 0) r.Fail("fraction", "a fractional design needs fraction p >= 1 (a 2^(k-p) design)");
    if (!d.generators.empty() && d.generators.size() != static_cast<std::size_t>(d.fraction)) {
      r.Fail("generators", "a 2^(k-" + std::to_string(d.fraction) + ") design needs " +
                               std::to_string(d.fraction) + " generators, found " +
                               std::to_string(d.generators.size()));
    }
    if (static_cast<std::size_t>(d.fraction) >= factor_count) {
      r.Fail("fraction", "p = " + std::to_string(d.fraction) + " must be smaller than the number of factors (" +
                             std::to_string(factor_count) + ")");
    }
  }
  return d;
}

}  // namespace

std::vector<Factor> ParseFactorList(const YamlReader& parent, int min_levels) {
  const std::vector<YamlReader> items = parent.Sequence("factors");
  if (items.empty()) parent.Fail("factors", "a list of one or more factors is needed");
  std::set<std::string> seen;
  std::vector<Factor> factors;
  for (const auto& f : items) factors.push_back(ParseFactor(f, seen, min_levels));
  if (factors.size() > 52) parent.Fail("factors", "at most 52 factors are supported");
  return factors;
}

namespace {

// A flight input that no factor sets flies its fixed value (flight.factors.fixed_height,
// fixed_tav, fixed_yaw_following). When the file itself maps the input to a factor by name
// (thesis.yaml's `factors: {tav: tav, …}`) and that factor is not there — removed from a copy of
// the thesis scenario, or misspelt — the fixed value would apply silently where the user asked
// for a factor; that contradiction is refused, naming the key and the way out.
void CheckNamedFlightFactors(const YamlReader& root, const Scenario& s) {
  if (!root.Has("flight") || !root.Child("flight").Has("factors")) return;
  const YamlReader m = root.Child("flight").Child("factors");
  const FlightFactorNames& n = s.simulation.factors;
  std::ostringstream tav, height;
  tav << n.fixed_tav;
  height << n.fixed_height;
  const struct {
    const char* key;
    const std::string& name;
    std::string fixed;
  } inputs[] = {{"height", n.height, "fixed_height (now " + height.str() + " m)"},
                {"tav", n.tav, "fixed_tav (now " + tav.str() + " rad/s)"},
                {"yaw_following", n.yaw_following,
                 std::string("fixed_yaw_following (now ") + (n.fixed_yaw_following ? "true" : "false") + ")"}};
  std::string known;
  for (const Factor& f : s.factors) known += (known.empty() ? "" : ", ") + f.name;
  for (const auto& input : inputs) {
    if (!m.Has(input.key) || input.name.empty()) continue;  // '' says: no factor, the fixed value
    const bool found = std::any_of(s.factors.begin(), s.factors.end(), [&](const Factor& f) { return f.name == input.name; });
    if (!found) {
      m.Fail(input.key, "the flight's " + std::string(input.key) + " is set by the factor '" + input.name +
                            "', which is not among the factors (" + known + "); add the factor, or remove this key to fly "
                            "every flight at flight.factors." + input.fixed);
    }
  }
}

}  // namespace

Scenario LoadScenarioText(const std::string& text, const std::string& source) {
  const YAML::Node root_node = ParseYaml(text, source);
  if (!root_node.IsMap()) {
    throw ScenarioError(source + ": a scenario file must be a YAML mapping (seed:, factors:, design:, …)");
  }
  const YamlReader root(root_node, "", source);
  root.AllowKeys({"name", "description", "seed", "factors", "design", "flight", "error_model",
                  "analysis", "studies", "limits", "sweep", "provenance"});
  // provenance: what a written scenario was made from (vodoe fit: the logs, the model, its fit),
  // free-form for the reader; it travels with the scenario text into every results file.
  if (root.Has("provenance") && !root_node["provenance"].IsMap()) {
    root.Fail("provenance", "expected a mapping (what the scenario was made from)");
  }
  Scenario s;
  s.source = source;
  s.text = text;
  s.name = root.Get<std::string>("name", "");
  s.description = root.Get<std::string>("description", "");
  s.seed = root.Get<std::uint64_t>("seed", 1);

  s.factors = ParseFactorList(root);

  if (root.Has("design")) {
    const YamlReader design = root.Child("design");
    s.design = ParseDesign(design, s.factors);
    // Build the design once now, so that a generator on an unknown factor or a fraction that
    // does not exist is reported against the file and line of the design section.
    try {
      BuildDesign(s.factors, s.design, s.seed);
    } catch (const std::invalid_argument& e) {
      const std::string message = e.what();
      const std::string prefix = "design.";
      std::string key = message.rfind(prefix, 0) == 0 ? message.substr(prefix.size(), message.find(':') - prefix.size()) : "";
      std::string detail = message.rfind(prefix, 0) == 0 ? message.substr(message.find(':') + 2) : message;
      design.Fail(key, detail);
    }
  }
  ParseSimulationSections(root, s.simulation);
  ParseFlightCells(root, s.factors, s.simulation);
  CheckNamedFlightFactors(root, s);
  if (root.Has("analysis")) {
    s.analysis = ParseAnalysisSpec(root.Child("analysis"));
    // The factors of tobit's scale model must be the scenario's (the model's main effects).
    for (const std::string& name : s.analysis.anova.scale_factors) {
      const bool known = std::any_of(s.factors.begin(), s.factors.end(), [&](const Factor& f) { return f.name == name; });
      if (!known) {
        std::string names;
        for (const Factor& f : s.factors) names += (names.empty() ? "" : ", ") + f.name;
        root.Child("analysis").Child("anova").Fail("scale", "'" + name + "' is not a factor of the scenario; its factors are " + names);
      }
    }
  }
  if (root.Has("studies")) s.studies = ParseStudySpec(root.Child("studies"));
  // Read here for its checks (file and line); doe/campaign_checks.h ScenarioLimits gives it.
  if (root.Has("limits")) ParseResourceLimits(root.Child("limits"));
  // `sweep:` is read by the sweep study (doe/sweep.h, ExpandSweep), which checks every variant;
  // the scenario itself is the sweep's base.
  return s;
}

Scenario LoadScenarioFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ScenarioError("'" + path + "' is a directory, not a scenario file; give the YAML file in it");
  }
  if (const std::string why = WhyUnreadable(path); !why.empty()) {
    throw ScenarioError("cannot open scenario file '" + path + "' for reading: " + why);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError("cannot open scenario file '" + path + "' for reading");
  std::ostringstream text;
  text << in.rdbuf();
  return LoadScenarioText(text.str(), path);
}

Scenario LoadEmbeddedScenario(const std::string& name) {
  const auto& files = scenarios::Embedded();
  const auto it = files.find(name);
  if (it == files.end()) {
    std::string known;
    for (const auto& [n, _] : files) known += (known.empty() ? "" : ", ") + n;
    throw ScenarioError("there is no embedded scenario '" + name + "' (embedded: " + known + ")");
  }
  return LoadScenarioText(std::string(it->second), "<embedded " + name + ">");
}

std::string DisplayName(const Scenario& scenario) {
  if (!scenario.name.empty()) return scenario.name;
  const std::string stem = std::filesystem::path(scenario.source).stem().string();
  return stem.empty() ? "scenario" : stem;
}

std::string OutputFolderName(const Scenario& scenario) {
  const std::string name = DisplayName(scenario);
  bool safe = name != "." && name != "..";
  for (char c : name) {
    safe = safe && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.');
  }
  if (safe) return name;
  if (scenario.name.empty()) {
    throw ScenarioError(scenario.source + ": the file name stem '" + name +
                        "' names the output directory (vodoe-out/" + name +
                        ") but may contain only letters, digits, '_', '-' and '.'; set name: in the scenario or give --out DIR");
  }
  std::string where = scenario.source;
  try {
    for (const auto& item : YAML::Load(scenario.text)) {
      if (item.first.Scalar() == "name" && item.first.Mark().line >= 0) {
        where += ":" + std::to_string(item.first.Mark().line + 1) + ":" + std::to_string(item.first.Mark().column + 1);
        break;
      }
    }
  } catch (const YAML::Exception&) {
  }
  throw ScenarioError(where + ": name: the scenario name '" + name +
                      "' names the output directory (vodoe-out/NAME) and may contain only letters, digits, '_', '-' and "
                      "'.'; rename it or give --out DIR");
}

Design BuildScenarioDesign(const Scenario& scenario) {
  try {
    return BuildDesign(scenario.factors, scenario.design, scenario.seed);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(scenario.source + ": " + e.what());
  }
}

Scenario LoadScenario(const std::string& path_or_name) {
  // An empty word is a script's unset variable (`vodoe run "$SCENARIO"`), not a request for the
  // default: flying the thesis campaign in its place would be a silent wrong answer.
  if (path_or_name.empty()) {
    throw ScenarioError("the scenario path is empty (''); give a YAML file or embedded:NAME, or leave the argument out "
                        "for the embedded thesis scenario");
  }
  const std::string prefix = "embedded:";
  if (path_or_name.rfind(prefix, 0) == 0) return LoadEmbeddedScenario(path_or_name.substr(prefix.size()));
  return LoadScenarioFile(path_or_name);
}

}  // namespace vodoe::doe
