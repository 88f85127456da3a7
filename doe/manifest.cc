#include "doe/manifest.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "doe/scenario.h"
#include "doe/yaml_reader.h"

namespace vodoe::doe {
namespace {

bool IsFileNameSafe(const std::string& s) {
  if (s.empty() || s == "." || s == "..") return false;
  for (char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  }
  return true;
}

IngestSpec ParseIngest(const YamlReader& r) {
  r.AllowKeys({"format", "columns", "time_offset", "alignment", "association", "max_difference", "max_gap",
               "resample", "resample_tolerance"});
  IngestSpec s;
  try {
    s.format = ParseLogFormat(r.Get<std::string>("format", "tum"));
  } catch (const std::invalid_argument& e) {
    r.Fail("format", e.what());
  }
  if (r.Has("columns")) {
    const YamlReader c = r.Child("columns");
    c.AllowKeys({"t", "x", "y", "z"});
    s.columns.t = c.Get<std::string>("t", s.columns.t);
    s.columns.x = c.Get<std::string>("x", s.columns.x);
    s.columns.y = c.Get<std::string>("y", s.columns.y);
    s.columns.z = c.Get<std::string>("z", s.columns.z);
  }
  s.association.time_offset = r.Get<double>("time_offset", 0.0);
  try {
    s.alignment = estimation::ParseAlignmentKind(r.Get<std::string>("alignment", "none"));
  } catch (const std::invalid_argument& e) {
    r.Fail("alignment", e.what());
  }
  try {
    s.association.method = estimation::ParseAssociationMethod(r.Get<std::string>("association", "interpolate"));
  } catch (const std::invalid_argument& e) {
    r.Fail("association", e.what());
  }
  s.association.max_difference = r.Get<double>("max_difference", s.association.max_difference);
  s.association.max_gap = r.Get<double>("max_gap", s.association.max_gap);
  try {
    s.resample = estimation::ParseResamplePolicy(r.Get<std::string>("resample", "auto"));
  } catch (const std::invalid_argument& e) {
    r.Fail("resample", e.what());
  }
  s.resample_tolerance = r.Get<double>("resample_tolerance", s.resample_tolerance);
  if (!std::isfinite(s.association.time_offset)) r.Fail("time_offset", "expected a finite number of seconds");
  if (!(s.association.max_difference > 0.0) || !std::isfinite(s.association.max_difference)) {
    r.Fail("max_difference", "expected a positive number of seconds");
  }
  if (!(s.association.max_gap > 0.0) || !std::isfinite(s.association.max_gap)) {
    r.Fail("max_gap", "expected a positive number of seconds");
  }
  if (!(s.resample_tolerance >= 0.0) || !std::isfinite(s.resample_tolerance)) {
    r.Fail("resample_tolerance", "expected a non-negative number (a relative deviation of the sample intervals)");
  }
  return s;
}

// The level of `factor` a flight names: its label, or for a quantitative factor a number equal
// to one of its values (so 1.0 names the level written 1).
int LevelIndex(const YamlReader& levels, const Factor& factor, const std::string& flight) {
  const YAML::Node value = levels.Node()[factor.name];
  if (!value.IsScalar()) levels.Fail(factor.name, "expected one level of factor '" + factor.name + "', not a list or mapping");
  const std::string text = value.Scalar();
  for (int i = 0; i < factor.LevelCount(); ++i) {
    if (factor.labels[static_cast<std::size_t>(i)] == text) return i;
  }
  if (factor.IsQuantitative() && value.Tag() != "!") {
    try {
      const double v = value.as<double>();
      for (int i = 0; i < factor.LevelCount(); ++i) {
        if (factor.values[static_cast<std::size_t>(i)] == v) return i;
      }
    } catch (const YAML::Exception&) {
      // Not a number: reported below with the levels.
    }
  }
  std::string list;
  for (const auto& l : factor.labels) list += (list.empty() ? "" : ", ") + l;
  levels.Fail(factor.name, "flight '" + flight + "' names the level '" + text + "' of factor '" + factor.name +
                               "', which is not one of its levels (" + list + ")");
}

std::string Resolve(const std::string& directory, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute() || directory.empty()) return p.lexically_normal().string();
  return (std::filesystem::path(directory) / p).lexically_normal().string();
}

ManifestFlight ParseFlight(const YamlReader& r, const std::vector<Factor>& factors, const IngestSpec& ingest,
                           const std::string& directory, std::set<std::string>& names) {
  r.AllowKeys({"name", "vo", "mocap", "levels", "time_offset", "description"});
  ManifestFlight f;
  f.where = r.Where("");
  f.name = r.Require<std::string>("name");
  if (!IsFileNameSafe(f.name)) {
    r.Fail("name", "the flight name '" + f.name +
                       "' may contain only letters, digits, '_', '-' and '.' (it names the flight's error file)");
  }
  if (!names.insert(f.name).second) r.Fail("name", "the flight '" + f.name + "' is listed twice");
  const std::string vo = r.Require<std::string>("vo");
  const std::string mocap = r.Require<std::string>("mocap");
  if (vo.empty()) r.Fail("vo", "expected the path of the flight's VO log");
  if (mocap.empty()) r.Fail("mocap", "expected the path of the flight's MOCAP log");
  f.vo_path = Resolve(directory, vo);
  f.mocap_path = Resolve(directory, mocap);
  f.time_offset = r.Get<double>("time_offset", ingest.association.time_offset);
  if (!std::isfinite(f.time_offset)) r.Fail("time_offset", "expected a finite number of seconds");
  if (!r.Has("levels")) {
    r.Fail("", "flight '" + f.name + "' has no 'levels' mapping; name the level of every factor");
  }
  const YamlReader levels = r.Child("levels");
  std::vector<std::string> known;
  for (const Factor& factor : factors) known.push_back(factor.name);
  levels.AllowKeys(known);
  for (const Factor& factor : factors) {
    if (!levels.Has(factor.name)) {
      levels.Fail("", "flight '" + f.name + "' does not name its level of factor '" + factor.name + "'");
    }
    f.level_index.push_back(LevelIndex(levels, factor, f.name));
  }
  return f;
}

std::string DirectoryOf(const std::string& path) {
  return std::filesystem::path(path).parent_path().string();
}

}  // namespace

Manifest LoadManifestText(const std::string& text, const std::string& source, const std::string& directory) {
  const YAML::Node root_node = ParseYaml(text, source);
  if (!root_node.IsMap()) {
    throw ScenarioError(source + ": a manifest must be a YAML mapping (name:, factors:, ingest:, flights:, …)");
  }
  const YamlReader root(root_node, "", source);
  root.AllowKeys({"name", "description", "factors", "ingest", "analysis", "flights"});
  Manifest m;
  m.source = source;
  m.text = text;
  m.directory = directory;
  m.name = root.Get<std::string>("name", std::filesystem::path(source).stem().string());
  if (!IsFileNameSafe(m.name)) {
    root.Fail("name", "the campaign name '" + m.name +
                          "' may contain only letters, digits, '_', '-' and '.' (it names the output directory)");
  }
  m.description = root.Get<std::string>("description", "");
  if (!root.Has("factors")) root.Fail("", "the required key 'factors' is missing (the factors of the campaign)");
  m.factors = ParseFactorList(root);  // the scenario's syntax and checks
  if (root.Has("ingest")) m.ingest = ParseIngest(root.Child("ingest"));
  if (root.Has("analysis")) m.analysis = ParseAnalysisSpec(root.Child("analysis"));
  const std::vector<YamlReader> flights = root.Sequence("flights");
  if (flights.empty()) root.Fail("flights", "a manifest needs a list of one or more flights");
  std::set<std::string> names;
  for (const YamlReader& f : flights) m.flights.push_back(ParseFlight(f, m.factors, m.ingest, directory, names));
  return m;
}

Manifest LoadManifestFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError("cannot open manifest file '" + path + "' for reading");
  std::ostringstream text;
  text << in.rdbuf();
  return LoadManifestText(text.str(), path, DirectoryOf(path));
}

}  // namespace vodoe::doe
