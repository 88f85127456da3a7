#include "results/csv_table.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "doe/delimited_text.h"
#include "doe/utf8_text.h"
#include "estimation/huge_pages.h"

namespace vodoe::results {
namespace {

std::string Trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

std::string Where(const std::string& source, std::size_t line) { return source + ":" + std::to_string(line); }

// The header's names for a message; past 20 the rest are counted, not listed (a header of
// 300 000 columns would make a 2 MB error line).
std::string KnownColumns(const std::vector<std::string>& header) {
  constexpr std::size_t kListed = 20;
  std::string known;
  for (std::size_t i = 0; i < header.size() && i < kListed; ++i) known += (i ? ", " : "") + header[i];
  if (header.size() > kListed) known += " and " + std::to_string(header.size() - kListed) + " more";
  return known;
}

// The message for a numeric cell `field` that did not parse; `where` is "file:line[:col]: column 'name'".
[[noreturn]] void FailNumber(const std::string& where, std::string_view field, doe::NumberParse status) {
  if (field.empty()) throw std::runtime_error(where + " is empty; expected a number");
  if (status == doe::NumberParse::kOutOfRange) {
    throw std::runtime_error(where + " holds '" + std::string(field) +
                             "', which is beyond the range of a double (magnitudes 2.2e-308 to 1.8e308); "
                             "rescale the column (other units)");
  }
  throw std::runtime_error(where + " holds '" + std::string(field) + "', which is not a number");
}

// A header name or text cell must be UTF-8: it is written to JSON (--format json) and HDF5
// strings later, where a stray Latin-1 byte fails with no place named.
// `what` names the field ("column 'light'", "header column 3"), composed only on failure.
template <typename What>
void RequireUtf8(const std::string& source, const doe::TextLine& line, std::string_view field, What what) {
  const std::size_t bad = doe::FirstNonUtf8Byte(field);
  if (bad == std::string_view::npos) return;
  const std::size_t column = line.column + static_cast<std::size_t>(field.data() - line.text.data()) + bad;
  throw std::runtime_error(Where(source, line.number) + ":" + std::to_string(column) + ": " + what() + ": the byte " +
                           doe::ByteName(field[bad]) + " is not UTF-8 text; save the file as UTF-8");
}

// The header of a table: the first line, split, every field named.
struct HeaderLine {
  std::vector<std::string> names;
  doe::FieldSeparator separator = doe::FieldSeparator::kComma;
  std::size_t line = 0;
};

HeaderLine ReadHeader(doe::DelimitedReader& in, std::vector<std::string_view>& fields) {
  doe::TextLine line;
  if (!in.Next(line)) throw std::runtime_error(in.SourceName() + ": the file is empty (no header line)");
  HeaderLine h;
  h.line = line.number;
  h.separator = doe::DetectSeparator(line.text);
  doe::SplitFields(line.text, h.separator, fields);
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (fields[i].empty()) {
      throw std::runtime_error(Where(in.SourceName(), line.number) + ": header column " + std::to_string(i + 1) +
                               " has no name");
    }
    RequireUtf8(in.SourceName(), line, fields[i], [&] { return "header column " + std::to_string(i + 1); });
    h.names.emplace_back(fields[i]);
  }
  return h;
}

std::size_t HeaderIndex(const HeaderLine& h, const std::string& source, const std::string& name) {
  const auto it = std::find(h.names.begin(), h.names.end(), name);
  if (it == h.names.end()) {
    throw std::runtime_error(Where(source, h.line) + ": no column named '" + name +
                             "' (columns: " + KnownColumns(h.names) + ")");
  }
  // A name given twice would silently mean its first column; which one the user meant is unknown.
  const auto again = std::find(it + 1, h.names.end(), name);
  if (again != h.names.end()) {
    throw std::runtime_error(Where(source, h.line) + ": header columns " + std::to_string(it - h.names.begin() + 1) +
                             " and " + std::to_string(again - h.names.begin() + 1) + " are both named '" + name +
                             "'; rename one of them");
  }
  return static_cast<std::size_t>(it - h.names.begin());
}

[[noreturn]] void FailFieldCount(const std::string& source, std::size_t line, std::size_t fields, std::size_t header) {
  throw std::runtime_error(Where(source, line) + ": row has " + std::to_string(fields) +
                           " fields but the header has " + std::to_string(header));
}

std::string CellWhere(const std::string& source, const doe::TextLine& line, std::string_view field,
                      const std::string& name) {
  const std::size_t column = line.column + static_cast<std::size_t>(field.data() - line.text.data());
  return Where(source, line.number) + ":" + std::to_string(column) + ": column '" + name + "'";
}

std::string NonFinite(double v) { return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf"); }

// Rows to reserve for, from the file size and the bytes per line of the rows read so far.
std::size_t EstimatedRows(const doe::DelimitedReader& in, std::uint64_t data_begin, std::size_t rows_read) {
  const std::uint64_t used = in.BytesConsumed() - data_begin;
  if (in.SizeHint() <= in.BytesConsumed() || used == 0 || rows_read == 0) return rows_read;
  const double per_row = static_cast<double>(used) / static_cast<double>(rows_read);
  const double rest = static_cast<double>(in.SizeHint() - in.BytesConsumed()) / per_row;
  return rows_read + static_cast<std::size_t>(rest * 1.02) + 16;
}

}  // namespace

class CsvTable::Builder {
 public:
  static CsvTable Build(doe::DelimitedReader& in, const CsvColumns& wanted) {
    CsvTable t;
    t.source_name_ = in.SourceName();
    std::vector<std::string_view> fields;
    const HeaderLine h = ReadHeader(in, fields);
    t.header_ = h.names;
    const std::size_t width = h.names.size();
    t.columns_.resize(width);
    if (wanted.numeric.empty() && wanted.text.empty()) {
      for (auto& c : t.columns_) c.text = true;
    } else {
      for (const auto& name : wanted.numeric) t.columns_[HeaderIndex(h, t.source_name_, name)].numeric = true;
      for (const auto& name : wanted.text) t.columns_[HeaderIndex(h, t.source_name_, name)].text = true;
    }
    std::vector<std::size_t> kept;
    for (std::size_t i = 0; i < width; ++i) {
      if (t.columns_[i].numeric || t.columns_[i].text) kept.push_back(i);
    }
    const std::uint64_t data_begin = in.BytesConsumed();
    constexpr std::size_t kEstimateAfter = 1024;
    doe::TextLine line;
    std::size_t previous_line = h.line;
    std::size_t rows = 0;
    while (in.Next(line)) {
      doe::SplitFields(line.text, h.separator, fields);
      if (fields.size() != width) FailFieldCount(t.source_name_, line.number, fields.size(), width);
      for (const std::size_t i : kept) {
        Column& c = t.columns_[i];
        const std::string_view field = fields[i];
        if (c.numeric) {
          double v = 0.0;
          const doe::NumberParse status = doe::ParseNumber(field, v);
          if (status != doe::NumberParse::kOk) FailNumber(CellWhere(t.source_name_, line, field, h.names[i]), field, status);
          c.numbers.push_back(v);
        }
        if (c.text) {
          RequireUtf8(t.source_name_, line, field, [&] { return "column '" + h.names[i] + "'"; });
          // RFC 4180: a quote inside a quoted field is written twice ("n,o""x" is n,o"x), as
          // WriteTableCsv writes it.
          if (field.find("\"\"") == std::string_view::npos) {
            c.chars.append(field);
          } else {
            for (std::size_t k = 0; k < field.size(); ++k) {
              c.chars += field[k];
              if (field[k] == '"' && k + 1 < field.size() && field[k + 1] == '"') ++k;
            }
          }
          c.ends.push_back(c.chars.size());
        }
      }
      if (rows == 0 || line.number != previous_line + 1) t.line_jumps_.emplace_back(rows, line.number);
      previous_line = line.number;
      ++rows;
      if (rows == kEstimateAfter) Reserve(t, EstimatedRows(in, data_begin, rows));
    }
    // Every command reads a table to compute on its rows; a header alone would fail later with a
    // message about levels or samples that does not name the file.
    if (rows == 0) {
      throw std::runtime_error(Where(t.source_name_, h.line) + ": the header is followed by no data row; the table is empty");
    }
    t.rows_ = rows;
    return t;
  }

 private:
  static void Reserve(CsvTable& t, std::size_t rows) {
    for (auto& c : t.columns_) {
      if (c.numeric) {
        c.numbers.reserve(rows);
        // The rows read so far sit in the first page; the rest of the buffer is still untouched.
        estimation::AdviseHugePages(c.numbers.data(), rows * sizeof(double));
      }
      if (c.text) {
        c.ends.reserve(rows);
        const double per_row = static_cast<double>(c.chars.size()) / static_cast<double>(c.ends.size());
        c.chars.reserve(static_cast<std::size_t>(per_row * static_cast<double>(rows) * 1.02) + 64);
      }
    }
  }
};

std::vector<std::string> SplitList(const std::string& text, char separator) {
  std::vector<std::string> items;
  if (Trim(text).empty()) return items;
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, separator)) items.push_back(Trim(item));
  return items;
}

CsvTable CsvTable::Read(const std::string& path, const CsvColumns& columns) {
  doe::DelimitedReader in = doe::DelimitedReader::Open(path);
  return Builder::Build(in, columns);
}

CsvTable CsvTable::Parse(const std::string& text, const std::string& source_name, const CsvColumns& columns) {
  doe::DelimitedReader in = doe::DelimitedReader::FromText(text, source_name);
  return Builder::Build(in, columns);
}

std::size_t CsvTable::LineOfRow(std::size_t row) const {
  // The last jump at or before `row`; the first row is always one.
  const auto it = std::upper_bound(line_jumps_.begin(), line_jumps_.end(), row,
                                   [](std::size_t r, const std::pair<std::size_t, std::size_t>& j) { return r < j.first; });
  if (it == line_jumps_.begin()) return 0;
  const auto& jump = *(it - 1);
  return jump.second + (row - jump.first);
}

bool CsvTable::HasColumn(const std::string& name) const {
  return std::find(header_.begin(), header_.end(), name) != header_.end();
}

std::size_t CsvTable::ColumnIndex(const std::string& name) const {
  const auto it = std::find(header_.begin(), header_.end(), name);
  if (it != header_.end()) return static_cast<std::size_t>(it - header_.begin());
  throw std::runtime_error(source_name_ + ": no column named '" + name + "' (columns: " + KnownColumns(header_) + ")");
}

Eigen::Map<const Eigen::VectorXd> CsvTable::NumericView(const std::string& name, bool allow_non_finite) const {
  const Column& c = columns_[ColumnIndex(name)];
  if (!c.numeric) throw std::logic_error("CsvTable: column '" + name + "' of " + source_name_ + " was not kept as numbers");
  const Eigen::Map<const Eigen::VectorXd> values(c.numbers.data(), static_cast<Eigen::Index>(rows_));
  if (!allow_non_finite && !values.allFinite()) {
    for (std::size_t r = 0; r < rows_; ++r) {
      if (!std::isfinite(c.numbers[r])) {
        throw std::runtime_error(Where(source_name_, LineOfRow(r)) + ": column '" + name +
                                 "' holds the non-finite value '" + NonFinite(c.numbers[r]) +
                                 "'; remove or interpolate the sample");
      }
    }
  }
  return values;
}

Eigen::VectorXd CsvTable::Numeric(const std::string& name, bool allow_non_finite) const {
  const Column& c = columns_[ColumnIndex(name)];
  if (c.numeric) return NumericView(name, allow_non_finite);
  Eigen::VectorXd values(static_cast<Eigen::Index>(rows_));
  if (!c.text) throw std::logic_error("CsvTable: column '" + name + "' of " + source_name_ + " was not kept when read");
  std::uint64_t begin = 0;
  for (std::size_t r = 0; r < rows_; ++r) {
    const std::string_view field(c.chars.data() + begin, c.ends[r] - begin);
    begin = c.ends[r];
    const std::string where = Where(source_name_, LineOfRow(r)) + ": column '" + name + "'";
    double value = 0.0;
    const doe::NumberParse status = doe::ParseNumber(field, value);
    if (status != doe::NumberParse::kOk) FailNumber(where, field, status);
    if (!allow_non_finite && !std::isfinite(value)) {
      throw std::runtime_error(where + " holds the non-finite value '" + std::string(field) +
                               "'; remove or interpolate the sample");
    }
    values[static_cast<Eigen::Index>(r)] = value;
  }
  return values;
}

Eigen::MatrixXd CsvTable::NumericColumns(const std::vector<std::string>& names) const {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows_), static_cast<Eigen::Index>(names.size()));
  for (std::size_t j = 0; j < names.size(); ++j) m.col(static_cast<Eigen::Index>(j)) = Numeric(names[j]);
  return m;
}

std::vector<std::string> CsvTable::Text(const std::string& name) const {
  const Column& c = columns_[ColumnIndex(name)];
  if (!c.text) throw std::logic_error("CsvTable: column '" + name + "' of " + source_name_ + " was not kept as text");
  std::vector<std::string> values;
  values.reserve(rows_);
  std::uint64_t begin = 0;
  for (std::size_t r = 0; r < rows_; ++r) {
    values.emplace_back(c.chars.data() + begin, c.ends[r] - begin);
    begin = c.ends[r];
  }
  return values;
}

std::int64_t StreamCsvColumn(const std::string& path, const std::string& column, std::size_t block,
                             const std::function<void(const double*, std::size_t)>& sink) {
  doe::DelimitedReader in = doe::DelimitedReader::Open(path);
  std::vector<std::string_view> fields;
  const HeaderLine h = ReadHeader(in, fields);
  const std::size_t index = HeaderIndex(h, path, column);
  std::vector<double> values;
  values.reserve(std::max<std::size_t>(block, 1));
  std::int64_t count = 0;
  doe::TextLine line;
  while (in.Next(line)) {
    doe::SplitFields(line.text, h.separator, fields);
    if (fields.size() != h.names.size()) FailFieldCount(path, line.number, fields.size(), h.names.size());
    const std::string_view field = fields[index];
    double v = 0.0;
    const doe::NumberParse status = doe::ParseNumber(field, v);
    if (status != doe::NumberParse::kOk) FailNumber(CellWhere(path, line, field, column), field, status);
    if (!std::isfinite(v)) {
      throw std::runtime_error(CellWhere(path, line, field, column) + " holds the non-finite value '" +
                               std::string(field) + "'; remove or interpolate the sample");
    }
    values.push_back(v);
    ++count;
    if (values.size() >= block) {
      sink(values.data(), values.size());
      values.clear();
    }
  }
  if (!values.empty()) sink(values.data(), values.size());
  return count;
}

}  // namespace vodoe::results
