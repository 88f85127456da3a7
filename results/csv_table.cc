#include "results/csv_table.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace vodoe::results {
namespace {

std::string Trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

std::string Unquote(const std::string& s) {
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') return s.substr(1, s.size() - 2);
  return s;
}

enum class Separator { kComma, kTab, kWhitespace };

Separator DetectSeparator(const std::string& header_line) {
  if (header_line.find(',') != std::string::npos) return Separator::kComma;
  if (header_line.find('\t') != std::string::npos) return Separator::kTab;
  return Separator::kWhitespace;
}

std::vector<std::string> SplitFields(const std::string& line, Separator separator) {
  std::vector<std::string> fields;
  if (separator == Separator::kWhitespace) {
    std::istringstream in(line);
    std::string field;
    while (in >> field) fields.push_back(Unquote(field));
    return fields;
  }
  const char sep = separator == Separator::kComma ? ',' : '\t';
  std::string field;
  bool in_quotes = false;
  for (char c : line) {
    if (c == '"') {
      in_quotes = !in_quotes;
      field.push_back(c);
    } else if (c == sep && !in_quotes) {
      fields.push_back(Unquote(Trim(field)));
      field.clear();
    } else {
      field.push_back(c);
    }
  }
  fields.push_back(Unquote(Trim(field)));
  return fields;
}

}  // namespace

std::vector<std::string> SplitList(const std::string& text, char separator) {
  std::vector<std::string> items;
  if (Trim(text).empty()) return items;
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, separator)) items.push_back(Trim(item));
  return items;
}

CsvTable CsvTable::Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open CSV file '" + path + "' for reading");
  std::ostringstream text;
  text << in.rdbuf();
  return Parse(text.str(), path);
}

CsvTable CsvTable::Parse(const std::string& text, const std::string& source_name) {
  CsvTable table;
  table.source_name_ = source_name;
  std::istringstream in(text);
  std::string line;
  std::size_t line_number = 0;
  Separator separator = Separator::kComma;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed.front() == '#') continue;
    if (!have_header) {
      separator = DetectSeparator(trimmed);
      table.header_ = SplitFields(trimmed, separator);
      for (std::size_t i = 0; i < table.header_.size(); ++i) {
        if (table.header_[i].empty()) {
          throw std::runtime_error(source_name + ":" + std::to_string(line_number) +
                                   ": header column " + std::to_string(i + 1) + " has no name");
        }
      }
      have_header = true;
      continue;
    }
    std::vector<std::string> fields = SplitFields(trimmed, separator);
    if (fields.size() != table.header_.size()) {
      throw std::runtime_error(source_name + ":" + std::to_string(line_number) + ": row has " +
                               std::to_string(fields.size()) + " fields but the header has " +
                               std::to_string(table.header_.size()));
    }
    table.rows_.push_back(std::move(fields));
    table.row_lines_.push_back(line_number);
  }
  if (!have_header) throw std::runtime_error(source_name + ": the file is empty (no header line)");
  return table;
}

bool CsvTable::HasColumn(const std::string& name) const {
  for (const auto& h : header_) {
    if (h == name) return true;
  }
  return false;
}

std::size_t CsvTable::ColumnIndex(const std::string& name) const {
  for (std::size_t i = 0; i < header_.size(); ++i) {
    if (header_[i] == name) return i;
  }
  std::string known;
  for (const auto& h : header_) known += (known.empty() ? "" : ", ") + h;
  throw std::runtime_error(source_name_ + ": no column named '" + name + "' (columns: " + known +
                           ")");
}

Eigen::VectorXd CsvTable::Numeric(const std::string& name, bool allow_non_finite) const {
  const std::size_t col = ColumnIndex(name);
  Eigen::VectorXd values(static_cast<Eigen::Index>(rows_.size()));
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    const std::string& field = rows_[r][col];
    const std::string where =
        source_name_ + ":" + std::to_string(row_lines_[r]) + ": column '" + name + "'";
    if (field.empty()) throw std::runtime_error(where + " is empty; expected a number");
    std::size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(field, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != field.size()) {
      throw std::runtime_error(where + " holds '" + field + "', which is not a number");
    }
    if (!allow_non_finite && !std::isfinite(value)) {
      throw std::runtime_error(where + " holds the non-finite value '" + field +
                               "'; remove or interpolate the sample");
    }
    values[static_cast<Eigen::Index>(r)] = value;
  }
  return values;
}

Eigen::MatrixXd CsvTable::NumericColumns(const std::vector<std::string>& names) const {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows_.size()), static_cast<Eigen::Index>(names.size()));
  for (std::size_t j = 0; j < names.size(); ++j) m.col(static_cast<Eigen::Index>(j)) = Numeric(names[j]);
  return m;
}

std::vector<std::string> CsvTable::Text(const std::string& name) const {
  const std::size_t col = ColumnIndex(name);
  std::vector<std::string> values;
  values.reserve(rows_.size());
  for (const auto& row : rows_) values.push_back(row[col]);
  return values;
}

}  // namespace vodoe::results
