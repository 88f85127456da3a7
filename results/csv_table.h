// A CSV file read into named columns: the input format of `vodoe allan`, `anova`, `regress`,
// `ident` and of real flight logs.
//
//   CsvTable table = CsvTable::Read("runs.csv");
//   Eigen::VectorXd e = table.Numeric("e_max");            // throws with file:line on "abc"
//   std::vector<std::string> yf = table.Text("yf");
//
// The first non-comment line is the header. Fields are separated by commas (or by tabs, or by
// whitespace when the header has neither); `#` starts a comment line; CRLF line endings are
// accepted; fields may be double-quoted. Every error names the file, the line and the column.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace vodoe::results {

class CsvTable {
 public:
  // Reads `path`; throws std::runtime_error naming the file and line on a malformed file
  // (no header, a row with the wrong number of fields, an empty file).
  static CsvTable Read(const std::string& path);
  // Parses CSV text; `source_name` is used in error messages in place of a file name.
  static CsvTable Parse(const std::string& text, const std::string& source_name);

  const std::vector<std::string>& Header() const { return header_; }
  std::size_t Rows() const { return rows_.size(); }
  bool HasColumn(const std::string& name) const;
  // Index of a column; throws naming the columns that exist when `name` is not one of them.
  std::size_t ColumnIndex(const std::string& name) const;

  // A column as numbers. Throws on a field that is not a number, and on NaN or ±Inf unless
  // `allow_non_finite`, naming the file, line and column.
  Eigen::VectorXd Numeric(const std::string& name, bool allow_non_finite = false) const;
  // Several numeric columns as a matrix, one column per name, in the order given.
  Eigen::MatrixXd NumericColumns(const std::vector<std::string>& names) const;
  // A column as text, surrounding quotes removed.
  std::vector<std::string> Text(const std::string& name) const;

  const std::string& SourceName() const { return source_name_; }
  // The line of the file on which data row `row` stands, for error messages.
  std::size_t LineOfRow(std::size_t row) const { return row_lines_[row]; }

 private:
  std::string source_name_;
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
  std::vector<std::size_t> row_lines_;
};

// Splits "a,b,c" into {"a","b","c"}, trimming blanks; empty input gives an empty list.
std::vector<std::string> SplitList(const std::string& text, char separator = ',');

}  // namespace vodoe::results
