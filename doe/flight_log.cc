#include "doe/flight_log.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "doe/delimited_text.h"

namespace vodoe::doe {
namespace {

struct Sample {
  double t = 0.0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  int line = 0;
  // kitti: the rotation block as read (`raw_rotation`); other formats derive it from q.
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  bool raw_rotation = false;
};

struct Samples {
  std::vector<Sample> rows;
  bool has_orientation = false;
};

std::string Trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

std::string Unquote(const std::string& s) {
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') return s.substr(1, s.size() - 2);
  return s;
}

// Every line of a log, blanks and '\r' trimmed, numbered from 1 (index + 1), through the shared
// delimited-text reader (doe/delimited_text.h: block reads, a byte-order mark skipped, a NUL byte
// or an endless line refused naming the line).
std::vector<std::string> Lines(DelimitedReader&& in) {
  std::vector<std::string> lines;
  TextLine line;
  while (in.Next(line)) {
    lines.resize(line.number);
    lines.back().assign(line.text);
  }
  return lines;
}

DelimitedReaderOptions LogReading(const char* what) {
  DelimitedReaderOptions o;
  o.what = what;
  o.keep_every_line = true;
  return o;
}

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(Trim(field));
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

std::vector<std::string> SplitWhite(std::string line) {
  for (char& c : line) {
    if (c == ',' || c == '\t') c = ' ';
  }
  std::vector<std::string> fields;
  std::istringstream in(line);
  std::string field;
  while (in >> field) fields.push_back(field);
  return fields;
}

[[noreturn]] void Fail(const std::string& source, int line, const std::string& message) {
  throw LogFormatError(source + ":" + std::to_string(line) + ": " + message);
}

// The shared reader's number rule (doe/delimited_text.h), with a log's messages.
double ParseNumber(const std::string& field, const std::string& source, int line, const std::string& what) {
  double v = 0.0;
  if (doe::ParseNumber(field, v) != NumberParse::kOk) {
    Fail(source, line, "the " + what + " '" + field + "' is not a number; fix or remove the line.");
  }
  if (!std::isfinite(v)) {
    Fail(source, line, "the " + what + " is " + field +
                           "; a log must hold finite numbers (delete the samples where tracking was lost — "
                           "the association drops VO times in MOCAP gaps longer than max_gap).");
  }
  return v;
}

// How far a logged quaternion's norm may be from 1: logs printed with 4 decimals are off by
// ~1e-4 (the public fixtures by at most 1.5e-4), while a norm of 2 or 0.5 is not a rounded unit
// quaternion but a wrong column, a scaled export or a different convention — normalising it
// silently would make up an orientation.
constexpr double kQuaternionNormTolerance = 0.01;

Eigen::Quaterniond CheckedQuaternion(double w, double x, double y, double z, const std::string& source, int line) {
  const Eigen::Quaterniond q(w, x, y, z);
  if (!(q.squaredNorm() > 1e-12)) {
    Fail(source, line, "the orientation quaternion is zero; a pose needs a unit quaternion (fix or remove the line).");
  }
  if (std::abs(q.norm() - 1.0) > kQuaternionNormTolerance) {
    std::ostringstream norm;
    norm.precision(6);
    norm << q.norm();
    Fail(source, line, "the orientation quaternion (w, x, y, z) has norm " + norm.str() + ", not 1 (within " +
                           "0.01); a pose needs a unit quaternion — check the quaternion columns and their order.");
  }
  return q.normalized();
}

// A header name used for a column must name one column only: with two, which one was meant?
void RefuseRepeatedName(const std::vector<std::string>& names, int used, const std::string& source, int line) {
  if (used < 0) return;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (static_cast<int>(i) != used && names[i] == names[static_cast<std::size_t>(used)]) {
      const std::size_t a = std::min(static_cast<std::size_t>(used), i), b = std::max(static_cast<std::size_t>(used), i);
      Fail(source, line, "header columns " + std::to_string(a + 1) + " and " + std::to_string(b + 1) +
                             " are both named '" + names[i] + "'; rename one of them.");
    }
  }
}

Samples ParseTum(const std::vector<std::string>& lines, const std::string& source) {
  static const char* const kNames[] = {"timestamp", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};
  Samples s;
  s.has_orientation = true;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    const int number = static_cast<int>(i) + 1;
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> fields = SplitWhite(line);
    if (fields.size() != 8) {
      Fail(source, number,
           "a TUM pose line has 8 values (timestamp tx ty tz qx qy qz qw), this one has " +
               std::to_string(fields.size()) + "; check that the file is in TUM format (or set its format: euroc, kitti, csv).");
    }
    double v[8];
    for (int k = 0; k < 8; ++k) v[k] = ParseNumber(fields[static_cast<std::size_t>(k)], source, number, std::string("value ") + kNames[k]);
    Sample r;
    r.t = v[0];
    r.p = {v[1], v[2], v[3]};
    r.q = CheckedQuaternion(v[7], v[4], v[5], v[6], source, number);
    r.line = number;
    s.rows.push_back(r);
  }
  return s;
}

// A EuRoC header name without '#', spaces and the unit in brackets: "p_RS_R_x [m]" → "p_RS_R_x".
std::string EurocName(std::string name) {
  name = Trim(name);
  if (!name.empty() && name[0] == '#') name = Trim(name.substr(1));
  const auto bracket = name.find('[');
  if (bracket != std::string::npos) name = Trim(name.substr(0, bracket));
  return name;
}

int FindName(const std::vector<std::string>& names, const std::vector<std::string>& candidates) {
  for (const std::string& c : candidates) {
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == c) return static_cast<int>(i);
    }
  }
  return -1;
}

Samples ParseEuroc(const std::vector<std::string>& lines, const std::string& source) {
  // Column indices of t, px, py, pz, qw, qx, qy, qz (−1: absent); the estimate layout by default.
  std::vector<int> col = {0, 1, 2, 3, 4, 5, 6, 7};
  bool header_seen = false, by_name = false;
  Samples s;
  s.has_orientation = true;
  std::size_t needed = 8;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    const int number = static_cast<int>(i) + 1;
    if (line.empty()) continue;
    if (line[0] == '#') {
      if (header_seen || !s.rows.empty()) continue;
      header_seen = true;
      std::vector<std::string> names;
      for (const std::string& f : SplitCsv(line)) names.push_back(EurocName(f));
      const char* const axes[] = {"x", "y", "z"};
      std::vector<int> named = {0};
      for (const char* a : axes) named.push_back(FindName(names, {std::string("p_RS_R_") + a, std::string("p_WS_") + a}));
      for (const char* a : {"w", "x", "y", "z"}) {
        named.push_back(FindName(names, {std::string("q_RS_") + a, std::string("q_WS_") + a}));
      }
      if (named[1] >= 0 && named[2] >= 0 && named[3] >= 0) {
        for (std::size_t k = 1; k < named.size(); ++k) RefuseRepeatedName(names, named[k], source, number);
        by_name = true;
        col = named;
        s.has_orientation = named[4] >= 0 && named[5] >= 0 && named[6] >= 0 && named[7] >= 0;
        if (!s.has_orientation) col.resize(4);
        needed = static_cast<std::size_t>(*std::max_element(col.begin(), col.end())) + 1;
      } else if (names.size() >= 4) {
        // A header (not a one-field comment) that names no EuRoC position columns: taking its
        // columns by position would read whatever they hold as p_x, p_y, p_z.
        std::string listed;
        for (const std::string& n : names) listed += (listed.empty() ? "'" : ", '") + n + "'";
        Fail(source, number, "the EuRoC header names no position columns (p_RS_R_x, p_RS_R_y, p_RS_R_z or p_WS_x, "
                             "p_WS_y, p_WS_z) among " + listed +
                             "; for other column names set the log's format to csv and name them in ingest.columns.");
      }
      continue;
    }
    const std::vector<std::string> fields = SplitCsv(line);
    if (fields.size() < needed) {
      Fail(source, number,
           "a EuRoC row has " + std::string(by_name ? "the columns its header names" : "at least 8 values (timestamp [ns], px, py, pz, qw, qx, qy, qz)") +
               ", this one has " + std::to_string(fields.size()) + " (need " + std::to_string(needed) +
               "); check that the file is a EuRoC data.csv (or set its format: tum, kitti, csv).");
    }
    const double ns = ParseNumber(fields[0], source, number, "timestamp");
    if (std::floor(ns) != ns) {
      Fail(source, number, "the EuRoC timestamp '" + fields[0] +
                               "' is not an integer number of nanoseconds; for times in seconds set the log's format to tum or csv.");
    }
    Sample r;
    r.t = ns / 1e9;  // as evo: float(ns) / 1e9
    r.line = number;
    static const char* const kNames[] = {"timestamp", "p_x", "p_y", "p_z", "q_w", "q_x", "q_y", "q_z"};
    double v[8] = {};
    for (std::size_t k = 1; k < col.size(); ++k) {
      v[k] = ParseNumber(fields[static_cast<std::size_t>(col[k])], source, number, std::string("value ") + kNames[k]);
    }
    r.p = {v[1], v[2], v[3]};
    if (s.has_orientation) r.q = CheckedQuaternion(v[4], v[5], v[6], v[7], source, number);
    s.rows.push_back(r);
  }
  return s;
}

Samples ParseKitti(const std::vector<std::string>& lines, const std::string& source,
                   const std::vector<std::string>& times, const std::string& times_source) {
  if (times_source.empty()) {
    throw LogFormatError(source + ": a KITTI pose file has no times; name the times file of the log (times: …, the "
                                  "sequence's times.txt with one time in seconds a line).");
  }
  std::vector<std::pair<double, int>> t;
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (times[i].empty() || times[i][0] == '#') continue;
    const std::vector<std::string> f = SplitWhite(times[i]);
    if (f.size() != 1) {
      Fail(times_source, static_cast<int>(i) + 1, "a KITTI times file has one time a line, this line has " +
                                                       std::to_string(f.size()) + " values.");
    }
    t.emplace_back(ParseNumber(f[0], times_source, static_cast<int>(i) + 1, "time"), static_cast<int>(i) + 1);
  }
  Samples s;
  s.has_orientation = true;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    const int number = static_cast<int>(i) + 1;
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> fields = SplitWhite(line);
    if (fields.size() != 12) {
      Fail(source, number, "a KITTI pose line has 12 values (the 3 × 4 matrix [R | t], row-major), this one has " +
                               std::to_string(fields.size()) + "; check the format of the log.");
    }
    Eigen::Matrix<double, 3, 4> m;
    for (int k = 0; k < 12; ++k) {
      m(k / 4, k % 4) = ParseNumber(fields[static_cast<std::size_t>(k)], source, number,
                                    "matrix entry (" + std::to_string(k / 4 + 1) + ", " + std::to_string(k % 4 + 1) + ")");
    }
    const std::size_t k = s.rows.size();
    if (k >= t.size()) {
      Fail(source, number, "pose " + std::to_string(k + 1) + " has no time: the times file " + times_source +
                               " has only " + std::to_string(t.size()) + " times; a KITTI log needs one time per pose.");
    }
    Eigen::Quaterniond q(Eigen::Matrix3d(m.leftCols<3>()));
    q.normalize();
    s.rows.push_back({t[k].first, m.col(3), q, number, Eigen::Matrix3d(m.leftCols<3>()), true});
  }
  if (s.rows.size() < t.size()) {
    Fail(times_source, t[s.rows.size()].second,
         "the times file has " + std::to_string(t.size()) + " times but the pose file " + source + " has " +
             std::to_string(s.rows.size()) + " poses; a KITTI log needs one time per pose.");
  }
  return s;
}

int ColumnIndex(const std::vector<std::string>& header, const std::string& name, const std::string& role,
                const std::string& source, int line, bool required) {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (Unquote(header[i]) == name) return static_cast<int>(i);
  }
  if (!required) return -1;
  std::string names;
  for (const auto& h : header) names += (names.empty() ? "" : ", ") + Unquote(h);
  Fail(source, line, "the CSV header has no column '" + name + "' for " + role + " (columns: " + names +
                         "); name the column in the manifest's ingest.columns." + role + ", or check the format.");
}

Samples ParseCsv(const std::vector<std::string>& lines, const std::string& source, const LogColumns& c) {
  static const char* const kRoles[] = {"t", "x", "y", "z", "qw", "qx", "qy", "qz"};
  const std::string* names[] = {&c.t, &c.x, &c.y, &c.z, &c.qw, &c.qx, &c.qy, &c.qz};
  std::vector<int> columns;
  int header_line = 0;
  Samples s;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    const int number = static_cast<int>(i) + 1;
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> fields = SplitCsv(line);
    if (columns.empty()) {
      header_line = number;
      std::vector<std::string> unquoted;
      for (const std::string& f : fields) unquoted.push_back(Unquote(f));
      for (int k = 0; k < 8; ++k) {
        columns.push_back(ColumnIndex(fields, *names[k], kRoles[k], source, number, k < 4 || c.quaternion_required));
        RefuseRepeatedName(unquoted, columns.back(), source, number);
      }
      s.has_orientation = columns[4] >= 0 && columns[5] >= 0 && columns[6] >= 0 && columns[7] >= 0;
      continue;
    }
    double v[8] = {};
    for (int k = 0; k < (s.has_orientation ? 8 : 4); ++k) {
      const auto index = static_cast<std::size_t>(columns[static_cast<std::size_t>(k)]);
      if (index >= fields.size()) {
        Fail(source, number,
             "the row has " + std::to_string(fields.size()) + " columns, too few for column " +
                 std::to_string(index + 1) + " ('" + kRoles[k] + "') of the header on line " +
                 std::to_string(header_line) + "; complete or remove the row.");
      }
      v[k] = ParseNumber(fields[index], source, number, std::string("value of column '") + kRoles[k] + "'");
    }
    Sample r;
    r.t = v[0];
    r.p = {v[1], v[2], v[3]};
    r.line = number;
    if (s.has_orientation) r.q = CheckedQuaternion(v[4], v[5], v[6], v[7], source, number);
    s.rows.push_back(r);
  }
  if (columns.empty()) s.has_orientation = false;
  return s;
}

std::string Time(double t) {
  std::ostringstream m;
  m.precision(17);
  m << t;
  return m.str();
}

// Orders check, duplicate policy, and the PoseLog.
PoseLog Finish(Samples s, const std::string& source, const PoseLogOptions& options, bool header_read) {
  PoseLog log;
  log.source = source;
  std::vector<Sample> kept;
  kept.reserve(s.rows.size());
  std::size_t run_start = 0;  // index in `kept` of the first sample of the current run of equal times
  int run_size = 1;
  auto close_run = [&]() {
    if (options.duplicate_times == DuplicateTimes::kAverage && run_size > 1) {
      Sample& first = kept[run_start];
      first.p /= static_cast<double>(run_size);
      first.q.coeffs() /= static_cast<double>(run_size);
      first.q.normalize();
    }
  };
  for (const Sample& r : s.rows) {
    if (!kept.empty()) {
      const Sample& previous = s.rows[static_cast<std::size_t>(&r - s.rows.data()) - 1];
      if (r.t < previous.t) {
        Fail(source, r.line,
             "the time " + Time(r.t) + " s goes backwards from the " + Time(previous.t) + " s of line " +
                 std::to_string(previous.line) + "; the samples of a log must be in increasing time order "
                 "(two logs concatenated, or a clock reset?).");
      }
      if (r.t == previous.t) {
        if (options.duplicate_times == DuplicateTimes::kError) {
          Fail(source, r.line,
               "the time " + Time(r.t) + " s repeats the time of line " + std::to_string(previous.line) +
                   "; remove one of the lines, or set ingest.duplicate_times to keep_first or average.");
        }
        ++log.duplicates;
        if (log.duplicate_lines.size() < 10) log.duplicate_lines.push_back(r.line);
        if (options.duplicate_times == DuplicateTimes::kKeepAll) {
          kept.push_back(r);
          continue;
        }
        if (options.duplicate_times == DuplicateTimes::kKeepLast) {
          kept.back() = r;
          continue;
        }
        if (options.duplicate_times == DuplicateTimes::kAverage) {
          Sample& first = kept[run_start];
          first.raw_rotation = false;  // the mean orientation's matrix comes from its quaternion
          first.p += r.p;
          // Sum of quaternions on the first's hemisphere (q and −q are one rotation).
          first.q.coeffs() += (first.q.coeffs().dot(r.q.coeffs()) < 0.0 ? -1.0 : 1.0) * r.q.coeffs();
          ++run_size;
        }
        continue;
      }
      close_run();
    }
    run_start = kept.size();
    run_size = 1;
    kept.push_back(r);
  }
  if (!kept.empty()) close_run();
  if (kept.empty()) {
    throw LogFormatError(source + ": the log holds no samples" + (header_read ? " after its header" : "") +
                         "; check the path and the format (" + LogFormatName(options.format) + ").");
  }
  const auto n = static_cast<Eigen::Index>(kept.size());
  log.t.resize(n);
  log.position.resize(n, 3);
  if (s.has_orientation) {
    log.orientation.reserve(kept.size());
    log.rotation.reserve(kept.size());
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    const Sample& r = kept[static_cast<std::size_t>(i)];
    log.t[i] = r.t;
    log.position.row(i) = r.p.transpose();
    if (s.has_orientation) {
      log.orientation.push_back(r.q);
      log.rotation.push_back(r.raw_rotation ? r.rotation : r.q.toRotationMatrix());
    }
    log.line.push_back(r.line);
  }
  return log;
}

// The lines of the file `path`; a directory or a file that cannot be opened or is not text is a
// LogFormatError naming it.
std::vector<std::string> ReadLines(const std::string& path, const char* what) {
  try {
    return Lines(DelimitedReader::Open(path, LogReading(what)));
  } catch (const TextInputError& e) {
    throw LogFormatError(e.what());
  }
}

std::vector<std::string> TextLines(const std::string& text, const std::string& source, const char* what) {
  try {
    return Lines(DelimitedReader::FromText(text, source, LogReading(what)));
  } catch (const TextInputError& e) {
    throw LogFormatError(e.what());
  }
}

}  // namespace

const char* LogFormatName(LogFormat format) {
  switch (format) {
    case LogFormat::kTum: return "tum";
    case LogFormat::kEuroc: return "euroc";
    case LogFormat::kKitti: return "kitti";
    case LogFormat::kCsv: return "csv";
  }
  return "tum";
}

LogFormat ParseLogFormat(const std::string& name) {
  for (LogFormat f : {LogFormat::kTum, LogFormat::kEuroc, LogFormat::kKitti, LogFormat::kCsv}) {
    if (name == LogFormatName(f)) return f;
  }
  throw std::invalid_argument("Unknown log format '" + name + "'; expected tum, euroc, kitti or csv.");
}

const char* DuplicateTimesName(DuplicateTimes policy) {
  switch (policy) {
    case DuplicateTimes::kKeepFirst: return "keep_first";
    case DuplicateTimes::kKeepLast: return "keep_last";
    case DuplicateTimes::kKeepAll: return "keep_all";
    case DuplicateTimes::kAverage: return "average";
    case DuplicateTimes::kError: return "error";
  }
  return "keep_first";
}

DuplicateTimes ParseDuplicateTimes(const std::string& name) {
  for (DuplicateTimes d : {DuplicateTimes::kKeepFirst, DuplicateTimes::kKeepLast, DuplicateTimes::kKeepAll,
                           DuplicateTimes::kAverage, DuplicateTimes::kError}) {
    if (name == DuplicateTimesName(d)) return d;
  }
  throw std::invalid_argument("Unknown duplicate_times policy '" + name +
                              "'; expected keep_first, keep_last, keep_all, average or error.");
}

namespace {

PoseLog ParseLines(const std::vector<std::string>& lines, const std::string& source, const PoseLogOptions& options,
                   const std::vector<std::string>& times_lines, const std::string& times_source) {
  switch (options.format) {
    case LogFormat::kTum: return Finish(ParseTum(lines, source), source, options, false);
    case LogFormat::kEuroc: return Finish(ParseEuroc(lines, source), source, options, false);
    case LogFormat::kKitti:
      return Finish(ParseKitti(lines, source, times_lines, times_source), source, options, false);
    case LogFormat::kCsv: {
      const bool header = std::any_of(lines.begin(), lines.end(), [](const std::string& l) { return !l.empty() && l[0] != '#'; });
      return Finish(ParseCsv(lines, source, options.columns), source, options, header);
    }
  }
  throw LogFormatError(source + ": unknown log format.");
}

}  // namespace

PoseLog ParsePoseLog(const std::string& text, const std::string& source, const PoseLogOptions& options,
                     const std::string& times_text, const std::string& times_source) {
  return ParseLines(TextLines(text, source, "log file"), source, options,
                    TextLines(times_text, times_source, "KITTI times file"), times_source);
}

PoseLog ReadPoseLog(const std::string& path, const PoseLogOptions& options) {
  const std::vector<std::string> lines = ReadLines(path, "log file");
  if (options.format == LogFormat::kKitti && !options.times_path.empty()) {
    return ParseLines(lines, path, options, ReadLines(options.times_path, "KITTI times file"), options.times_path);
  }
  return ParseLines(lines, path, options, {}, "");  // KITTI without times: names the missing times file
}

}  // namespace vodoe::doe
