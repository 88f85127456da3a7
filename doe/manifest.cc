#include "doe/manifest.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "doe/scenario.h"
#include "doe/unreadable_file.h"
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

// The preset's values of the keys it sets (IngestPreset in doe/manifest.h).
void ApplyPreset(IngestSpec& s) {
  switch (s.preset) {
    case IngestPreset::kThesis:
      break;  // the member defaults
    case IngestPreset::kEvo:
      s.association.method = estimation::AssociationMethod::kEvo;
      s.association.max_difference = 0.01;
      s.duplicate_times = DuplicateTimes::kKeepAll;
      s.alignment = estimation::AlignmentKind::kRigid;
      s.refuse_interpolated_fraction = 1.0;  // see IngestPreset: evo's figures never resample
      break;
    case IngestPreset::kRpg:
      s.association.method = estimation::AssociationMethod::kNearest;
      s.association.max_difference = 0.02;
      s.duplicate_times = DuplicateTimes::kKeepAll;
      s.alignment = estimation::AlignmentKind::kSimilarity;
      s.refuse_interpolated_fraction = 1.0;
      break;
  }
}

IngestPreset ParsePreset(const std::string& name) {
  for (IngestPreset p : {IngestPreset::kThesis, IngestPreset::kEvo, IngestPreset::kRpg}) {
    if (name == IngestPresetName(p)) return p;
  }
  throw std::invalid_argument("unknown preset '" + name + "'; expected thesis, evo or rpg");
}

int ParseGravity(const std::string& name) {
  static const char* const kAxes[] = {"x", "y", "z"};
  if (name == "auto") return -1;
  for (int a = 0; a < 3; ++a) {
    if (name == kAxes[a] || name == std::string("-") + kAxes[a] || name == std::string("+") + kAxes[a]) return a;
  }
  throw std::invalid_argument("unknown gravity axis '" + name + "'; expected auto, x, y, z, -x, -y or -z");
}

// One entry of ingest.evo_rpe (doe/manifest.h).
IngestSpec::EvoRpe ParseEvoRpeEntry(const YamlReader& e) {
  e.AllowKeys({"delta", "delta_unit", "relations", "all_pairs", "delta_tol", "pairs_from_reference"});
  IngestSpec::EvoRpe entry;
  estimation::RelativePoseErrorOptions& o = entry.options;
  o.delta = e.Get<double>("delta", o.delta);
  try {
    o.unit = estimation::ParseDeltaUnit(e.Get<std::string>("delta_unit", "f"));
  } catch (const std::invalid_argument& x) {
    e.Fail("delta_unit", x.what());
  }
  o.all_pairs = e.Get<bool>("all_pairs", false);
  o.pairs_from_reference = e.Get<bool>("pairs_from_reference", false);
  o.relative_tolerance = e.Get<double>("delta_tol", o.relative_tolerance);
  try {
    o.Validate();
  } catch (const std::invalid_argument& x) {
    e.Fail(o.unit == estimation::DeltaUnit::kFrames || o.delta <= 0.0 ? "delta" : "delta_tol", x.what());
  }
  if (e.Has("relations")) {
    entry.relations.clear();
    for (const std::string& word : e.List<std::string>("relations")) {
      try {
        entry.relations.push_back(estimation::ParsePoseRelation(word));
      } catch (const std::invalid_argument& x) {
        e.Fail("relations", x.what());
      }
    }
    if (entry.relations.empty()) e.Fail("relations", "expected one or more of evo's pose relations, e.g. [trans_part, angle_deg]");
  }
  return entry;
}

std::vector<IngestSpec::EvoRpe> ParseEvoRpe(const YamlReader& r) {
  std::vector<IngestSpec::EvoRpe> entries;
  if (r.Node()["evo_rpe"].IsMap()) {
    entries.push_back(ParseEvoRpeEntry(r.Child("evo_rpe")));
  } else {
    for (const YamlReader& e : r.Sequence("evo_rpe")) entries.push_back(ParseEvoRpeEntry(e));
    if (entries.empty()) r.Fail("evo_rpe", "expected a mapping {delta, delta_unit, …} or a list of them");
  }
  return entries;
}

IngestSpec ParseIngest(const YamlReader& r) {
  r.AllowKeys({"preset", "format", "columns", "duplicate_times", "time_offset", "alignment", "align_seconds",
               "association", "max_difference", "max_gap", "gravity", "resample", "resample_tolerance",
               "max_interpolated_fraction", "refuse_interpolated_fraction", "rpe_lengths", "rpe_max_length_difference", "align_frames", "evo_rpe"});
  IngestSpec s;
  try {
    s.preset = ParsePreset(r.Get<std::string>("preset", "thesis"));
  } catch (const std::invalid_argument& e) {
    r.Fail("preset", e.what());
  }
  ApplyPreset(s);
  try {
    s.gravity_axis = ParseGravity(r.Get<std::string>("gravity", "auto"));
  } catch (const std::invalid_argument& e) {
    r.Fail("gravity", e.what());
  }
  s.max_interpolated_fraction = r.Get<double>("max_interpolated_fraction", s.max_interpolated_fraction);
  if (!(s.max_interpolated_fraction >= 0.0 && s.max_interpolated_fraction <= 1.0)) {
    r.Fail("max_interpolated_fraction", "expected a fraction in [0, 1] of the analysed samples, e.g. 0.25");
  }
  s.refuse_interpolated_fraction = r.Get<double>("refuse_interpolated_fraction", s.refuse_interpolated_fraction);
  if (!(s.refuse_interpolated_fraction >= 0.0 && s.refuse_interpolated_fraction <= 1.0)) {
    r.Fail("refuse_interpolated_fraction", "expected a fraction in [0, 1] of the analysed samples (1 = never refuse), e.g. 0.5");
  }
  try {
    s.format = ParseLogFormat(r.Get<std::string>("format", "tum"));
  } catch (const std::invalid_argument& e) {
    r.Fail("format", e.what());
  }
  if (r.Has("columns")) {
    const YamlReader c = r.Child("columns");
    c.AllowKeys({"t", "x", "y", "z", "qx", "qy", "qz", "qw"});
    s.columns.t = c.Get<std::string>("t", s.columns.t);
    s.columns.x = c.Get<std::string>("x", s.columns.x);
    s.columns.y = c.Get<std::string>("y", s.columns.y);
    s.columns.z = c.Get<std::string>("z", s.columns.z);
    const int named = c.Has("qx") + c.Has("qy") + c.Has("qz") + c.Has("qw");
    if (named != 0 && named != 4) c.Fail("", "name all four quaternion columns (qx, qy, qz, qw) or none");
    s.columns.quaternion_required = named == 4;
    s.columns.qx = c.Get<std::string>("qx", s.columns.qx);
    s.columns.qy = c.Get<std::string>("qy", s.columns.qy);
    s.columns.qz = c.Get<std::string>("qz", s.columns.qz);
    s.columns.qw = c.Get<std::string>("qw", s.columns.qw);
  }
  try {
    s.duplicate_times = ParseDuplicateTimes(r.Get<std::string>("duplicate_times", DuplicateTimesName(s.duplicate_times)));
  } catch (const std::invalid_argument& e) {
    r.Fail("duplicate_times", e.what());
  }
  s.align_seconds = r.Get<double>("align_seconds", 0.0);
  if (!(s.align_seconds >= 0.0) || !std::isfinite(s.align_seconds)) {
    r.Fail("align_seconds", "expected a non-negative number of seconds (0 = align on the whole flight)");
  }
  s.align_frames = r.Get<int>("align_frames", 0);
  if (s.align_frames < 0) r.Fail("align_frames", "expected a number of pairs, 1 or more (0 = align on the whole flight)");
  if (s.align_frames > 0 && s.align_seconds > 0.0) {
    r.Fail("align_frames", "give align_frames or align_seconds, not both: they choose the same pairs two ways");
  }
  if (r.Has("evo_rpe")) s.evo_rpe = ParseEvoRpe(r);
  if (r.Has("rpe_lengths")) {
    const YAML::Node lengths = r.Node()["rpe_lengths"];
    if (!(lengths.IsScalar() && lengths.Scalar() == "auto")) {
      s.rpe_lengths = r.List<double>("rpe_lengths");
      if (s.rpe_lengths.empty()) r.Fail("rpe_lengths", "expected auto or a list of one or more lengths in metres");
      for (double l : s.rpe_lengths) {
        if (!(l > 0.0) || !std::isfinite(l)) r.Fail("rpe_lengths", "expected positive lengths in metres");
      }
    }
  }
  s.rpe_max_length_difference = r.Get<double>("rpe_max_length_difference", s.rpe_max_length_difference);
  if (!(s.rpe_max_length_difference > 0.0 && s.rpe_max_length_difference < 1.0)) {
    r.Fail("rpe_max_length_difference", "expected a fraction of the sub-trajectory length in (0, 1), e.g. 0.2");
  }
  s.association.time_offset = r.Get<double>("time_offset", 0.0);
  try {
    s.alignment = estimation::ParseAlignmentKind(r.Get<std::string>("alignment", estimation::AlignmentKindName(s.alignment)));
  } catch (const std::invalid_argument& e) {
    r.Fail("alignment", e.what());
  }
  try {
    s.association.method = estimation::ParseAssociationMethod(
        r.Get<std::string>("association", estimation::AssociationMethodName(s.association.method)));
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

LogSpec ParseLog(const YamlReader& r, const std::string& key, const IngestSpec& ingest, const std::string& directory) {
  LogSpec log;
  log.format = ingest.format;
  const YAML::Node node = r.Node()[key];
  std::string path;
  if (node.IsMap()) {
    const YamlReader m = r.Child(key);
    m.AllowKeys({"path", "format", "times"});
    path = m.Require<std::string>("path");
    if (m.Has("format")) {
      try {
        log.format = ParseLogFormat(m.Require<std::string>("format"));
      } catch (const std::invalid_argument& e) {
        m.Fail("format", e.what());
      }
    }
    if (m.Has("times")) {
      if (log.format != LogFormat::kKitti) m.Fail("times", "a times file belongs to a kitti log only (this log is " + std::string(LogFormatName(log.format)) + ")");
      const std::string times = m.Require<std::string>("times");
      if (times.empty()) m.Fail("times", "expected the path of the KITTI times file");
      log.times_path = Resolve(directory, times);
    }
    if (log.format == LogFormat::kKitti && log.times_path.empty()) {
      m.Fail("", "a kitti log needs its times file: add times: PATH (the sequence's times.txt)");
    }
    if (path.empty()) m.Fail("path", "expected the path of the flight's " + std::string(key == "vo" ? "VO" : "MOCAP") + " log");
  } else {
    path = r.Require<std::string>(key);
    if (path.empty()) r.Fail(key, "expected the path of the flight's " + std::string(key == "vo" ? "VO" : "MOCAP") + " log");
    if (log.format == LogFormat::kKitti) {
      r.Fail(key, "a kitti log needs its times file: write the log as {path: …, format: kitti, times: PATH}");
    }
  }
  log.path = Resolve(directory, path);
  return log;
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
  if (!r.Has("vo")) r.Fail("", "the required key 'vo' is missing");
  if (!r.Has("mocap")) r.Fail("", "the required key 'mocap' is missing");
  f.vo = ParseLog(r, "vo", ingest, directory);
  f.mocap = ParseLog(r, "mocap", ingest, directory);
  if (f.vo.path == f.mocap.path) {
    r.Fail("vo", "flight '" + f.name + "' names the same file for its VO and its MOCAP log (" + f.vo.path +
                     "); the VO error would be zero — name the VO estimate and the motion-capture track");
  }
  f.vo_path = f.vo.path;
  f.mocap_path = f.mocap.path;
  f.time_offset = r.Get<double>("time_offset", ingest.association.time_offset);
  if (!std::isfinite(f.time_offset)) r.Fail("time_offset", "expected a finite number of seconds");
  if (factors.empty()) {
    // Trials of one condition: a level names a factor the manifest does not have.
    if (r.Has("levels")) {
      const YamlReader levels = r.Child("levels");
      for (const auto& item : levels.Node()) {
        levels.Fail(item.first.Scalar(), "flight '" + f.name + "' names a level of factor '" + item.first.Scalar() +
                                             "', but the manifest has no factors; list the factor under factors: "
                                             "or remove the flight's levels");
      }
    }
    return f;
  }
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
  // Without factors (or `factors: []`) the flights are trials of one condition; a factor may
  // have a single level for the same reason (the scenario's syntax and checks otherwise).
  if (root.Has("factors")) {
    const YAML::Node factors = root.Node()["factors"];
    if (!(factors.IsSequence() && factors.size() == 0)) m.factors = ParseFactorList(root, 1);
  }
  if (root.Has("ingest")) m.ingest = ParseIngest(root.Child("ingest"));
  if (root.Has("analysis")) {
    m.analysis = ParseAnalysisSpec(root.Child("analysis"));
    // Logged flights are identified with the primary built-in method alone (no truth to score
    // the user's methods against): a method of the user's would be silently skipped.
    for (const IdentMethodSpec& method : m.analysis.ident.methods) {
      if (!BuiltinSubspaceMethod(method.name) || method.external()) {
        root.Child("analysis").Child("ident").Fail(
            "methods", "the method '" + method.name + "' is not built in; logged flights are identified with "
                       "moesp, po-moesp or indirect-po-moesp (score your own method against simulated flights with "
                       "`vodoe run`)");
      }
    }
  }
  const std::vector<YamlReader> flights = root.Sequence("flights");
  if (flights.empty()) root.Fail("flights", "a manifest needs a list of one or more flights");
  std::set<std::string> names;
  for (const YamlReader& f : flights) m.flights.push_back(ParseFlight(f, m.factors, m.ingest, directory, names));
  return m;
}

const char* IngestPresetName(IngestPreset preset) {
  switch (preset) {
    case IngestPreset::kThesis: return "thesis";
    case IngestPreset::kEvo: return "evo";
    case IngestPreset::kRpg: return "rpg";
  }
  return "thesis";
}

Manifest LoadManifestFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ScenarioError("'" + path + "' is a directory, not a manifest file; give the YAML file in it");
  }
  if (const std::string why = WhyUnreadable(path); !why.empty()) {
    throw ScenarioError("cannot open manifest file '" + path + "' for reading: " + why);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError("cannot open manifest file '" + path + "' for reading");
  std::ostringstream text;
  text << in.rdbuf();
  return LoadManifestText(text.str(), path, DirectoryOf(path));
}

}  // namespace vodoe::doe
