#include "doe/flight_log.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace vodoe::doe {
namespace {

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

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(Trim(field));
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

std::vector<std::string> SplitTum(std::string line) {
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

double ParseNumber(const std::string& field, const std::string& source, int line, const std::string& what) {
  const char* begin = field.data();
  const char* end = field.data() + field.size();
  if (begin != end && *begin == '+') ++begin;
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(begin, end, v);
  if (field.empty() || ec != std::errc() || ptr != end) {
    Fail(source, line, "the " + what + " '" + field + "' is not a number; fix or remove the line.");
  }
  if (!std::isfinite(v)) {
    Fail(source, line, "the " + what + " is " + field +
                           "; a log must hold finite numbers (delete the samples where tracking was lost — "
                           "the association drops VO times in MOCAP gaps longer than max_gap).");
  }
  return v;
}

int ColumnIndex(const std::vector<std::string>& header, const std::string& name, const char* role,
                const std::string& source, int line) {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (Unquote(header[i]) == name) return static_cast<int>(i);
  }
  std::string names;
  for (const auto& h : header) names += (names.empty() ? "" : ", ") + Unquote(h);
  Fail(source, line, std::string("the CSV header has no column '") + name + "' for " + role + " (columns: " + names +
                         "); name the column in the manifest's ingest.columns." + role + ", or check the format.");
}

}  // namespace

const char* LogFormatName(LogFormat format) { return format == LogFormat::kCsv ? "csv" : "tum"; }

LogFormat ParseLogFormat(const std::string& name) {
  if (name == "tum") return LogFormat::kTum;
  if (name == "csv") return LogFormat::kCsv;
  throw std::invalid_argument("Unknown log format '" + name + "'; expected tum or csv.");
}

PoseLog ParsePoseLog(const std::string& text, const std::string& source, const PoseLogOptions& options) {
  PoseLog log;
  log.source = source;
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p;
  std::vector<int> columns;  // CSV: indices of t, x, y, z
  int header_line = 0;
  std::istringstream in(text);
  std::string raw;
  int number = 0;
  static const char* const kRoles[] = {"t", "x", "y", "z"};
  static const char* const kTumNames[] = {"timestamp", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};
  while (std::getline(in, raw)) {
    ++number;
    const std::string line = Trim(raw);
    if (line.empty() || line[0] == '#') continue;
    double values[4];
    if (options.format == LogFormat::kTum) {
      const std::vector<std::string> fields = SplitTum(line);
      if (fields.size() != 8) {
        Fail(source, number,
             "a TUM pose line has 8 values (timestamp tx ty tz qx qy qz qw), this one has " +
                 std::to_string(fields.size()) + "; check that the file is in TUM format (or use format: csv).");
      }
      for (int k = 0; k < 8; ++k) {
        const double v = ParseNumber(fields[static_cast<std::size_t>(k)], source, number,
                                     std::string("value ") + kTumNames[k]);
        if (k < 4) values[k] = v;
      }
    } else {
      const std::vector<std::string> fields = SplitCsv(line);
      if (columns.empty()) {
        header_line = number;
        const LogColumns& c = options.columns;
        for (int k = 0; k < 4; ++k) {
          const std::string& name = k == 0 ? c.t : k == 1 ? c.x : k == 2 ? c.y : c.z;
          columns.push_back(ColumnIndex(fields, name, kRoles[k], source, number));
        }
        continue;
      }
      for (int k = 0; k < 4; ++k) {
        const auto index = static_cast<std::size_t>(columns[static_cast<std::size_t>(k)]);
        if (index >= fields.size()) {
          Fail(source, number,
               "the row has " + std::to_string(fields.size()) + " columns, too few for column " +
                   std::to_string(index + 1) + " ('" + kRoles[k] + "') of the header on line " +
                   std::to_string(header_line) + "; complete or remove the row.");
        }
        values[k] = ParseNumber(fields[index], source, number, std::string("value of column '") + kRoles[k] + "'");
      }
    }
    if (!t.empty() && !(values[0] > t.back())) {
      std::ostringstream m;
      m.precision(17);
      m << "the time " << values[0] << " s does not increase on the previous sample's " << t.back()
        << " s (line " << log.line.back() << "); the samples of a log must be in strictly increasing time order "
        << "(two logs concatenated, a clock reset, or a repeated line?).";
      Fail(source, number, m.str());
    }
    t.push_back(values[0]);
    p.emplace_back(values[1], values[2], values[3]);
    log.line.push_back(number);
  }
  if (t.empty()) {
    throw LogFormatError(source + ": the log holds no samples" +
                         (options.format == LogFormat::kCsv && !columns.empty() ? " after its header" : "") +
                         "; check the path and the format (" + LogFormatName(options.format) + ").");
  }
  log.t = Eigen::Map<const Eigen::VectorXd>(t.data(), static_cast<Eigen::Index>(t.size()));
  log.position.resize(static_cast<Eigen::Index>(p.size()), 3);
  for (std::size_t i = 0; i < p.size(); ++i) log.position.row(static_cast<Eigen::Index>(i)) = p[i].transpose();
  return log;
}

PoseLog ReadPoseLog(const std::string& path, const PoseLogOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw LogFormatError(path + ": cannot open the log file for reading; check the path.");
  std::ostringstream text;
  text << in.rdbuf();
  return ParsePoseLog(text.str(), path, options);
}

}  // namespace vodoe::doe
