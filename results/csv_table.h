// A CSV file read into named columns: the input format of `vodoe allan`, `anova`, `regress` and
// `ident`, read by the shared delimited-text reader (doe/delimited_text.h) at disk speed.
//
//   CsvTable table = CsvTable::Read("runs.csv", {.numeric = {"e_max"}, .text = {"yf"}});
//   Eigen::VectorXd e = table.Numeric("e_max");     // parsed while reading: "abc" failed there
//   std::vector<std::string> yf = table.Text("yf");
//
//   CsvTable all = CsvTable::Read("runs.csv");      // no columns named: every column kept as text
//
// The first non-comment line is the header (a UTF-8 byte-order mark before it is dropped).
// Fields are separated by commas (or by tabs, or by whitespace when the header has neither);
// `#` starts a comment line; CRLF line endings are accepted; fields may be double-quoted.
// Every error names the file, the line and the column, and comes at the first bad line: a
// named column missing from the header fails there, a numeric column's cell that is not a
// number fails on its line while reading, so a large file of garbage is refused after one block.
//
// Memory: the columns named are kept — 8 bytes per cell of a numeric column, the characters plus
// 8 bytes per cell of a text column; the other columns are skipped. The columns are reserved from
// the file size and the lines of the first block, so the peak is about the data kept (at most
// twice it when the first block under-estimates the row count) plus the reader's 1 MiB buffer.
// A directory, a NUL byte, or a line longer than 4 MiB is an error (doe::TextInputError).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace vodoe::results {

// The columns a CsvTable keeps. With both lists empty, every column is kept as text (and parsed
// on Numeric); otherwise only the columns named, each checked against the header. A column may
// be named in both lists.
struct CsvColumns {
  std::vector<std::string> numeric;  // parsed as numbers while reading (NaN and ±Inf are kept)
  std::vector<std::string> text;     // kept as text
};

class CsvTable {
 public:
  // Reads `path`; throws std::runtime_error naming the file and line on a malformed file (no
  // header, a row with the wrong number of fields, an empty file, a named column missing, a
  // numeric column's cell that is not a number), a directory, or a file that is not text.
  static CsvTable Read(const std::string& path, const CsvColumns& columns = {});
  // Parses CSV text; `source_name` is used in error messages in place of a file name.
  static CsvTable Parse(const std::string& text, const std::string& source_name, const CsvColumns& columns = {});

  const std::vector<std::string>& Header() const { return header_; }
  std::size_t Rows() const { return rows_; }
  bool HasColumn(const std::string& name) const;
  // Index of a column; throws naming the columns that exist when `name` is not one of them.
  std::size_t ColumnIndex(const std::string& name) const;

  // A column as numbers. Throws on a field that is not a number, and on NaN or ±Inf unless
  // `allow_non_finite`, naming the file, line and column; std::logic_error for a column that
  // was not kept.
  Eigen::VectorXd Numeric(const std::string& name, bool allow_non_finite = false) const;
  // The same numbers without a copy (a 10^6-row column is 8 MB), valid while the table lives,
  // for a column kept as numbers (CsvColumns::numeric); std::logic_error for any other.
  Eigen::Map<const Eigen::VectorXd> NumericView(const std::string& name, bool allow_non_finite = false) const;
  // Several numeric columns as a matrix, one column per name, in the order given.
  Eigen::MatrixXd NumericColumns(const std::vector<std::string>& names) const;
  // A column as text, surrounding quotes removed; std::logic_error for a column not kept as text.
  std::vector<std::string> Text(const std::string& name) const;

  const std::string& SourceName() const { return source_name_; }
  // The line of the file on which data row `row` stands, for error messages.
  std::size_t LineOfRow(std::size_t row) const;

 private:
  struct Column {
    bool numeric = false;               // numbers kept
    bool text = false;                  // text kept
    std::vector<double> numbers;        // one per row
    std::string chars;                  // the text of every cell, back to back
    std::vector<std::uint64_t> ends;    // end of each cell in chars
  };
  class Builder;

  std::string source_name_;
  std::vector<std::string> header_;
  std::vector<Column> columns_;  // one per header field
  std::size_t rows_ = 0;
  // (row, line) where the line of a row is not the previous row's + 1 (after a comment or
  // blank line, and for the first row): LineOfRow interpolates between them.
  std::vector<std::pair<std::size_t, std::size_t>> line_jumps_;
};

// Reads the numeric column `column` of the CSV file `path` in blocks of at most `block` values
// handed to `sink`, in memory independent of the file's length (the reader's buffer and one
// block): the input of `vodoe allan --stream`. Errors as CsvTable::Read, and a NaN or ±Inf is an
// error naming its line. Returns the number of values read.
std::int64_t StreamCsvColumn(const std::string& path, const std::string& column, std::size_t block,
                             const std::function<void(const double*, std::size_t)>& sink);

// Splits "a,b,c" into {"a","b","c"}, trimming blanks; empty input gives an empty list.
std::vector<std::string> SplitList(const std::string& text, char separator = ',');

}  // namespace vodoe::results
