// The one reader of delimited text in vodoe — CSV, tab- or blank-separated tables and TUM
// trajectory files — at disk speed: a file is read in large blocks (read(2) into one buffer),
// split into lines and fields that are views into that buffer (no string per line or field),
// and numbers are parsed with std::from_chars. results/csv_table.h (the tables of `vodoe allan`,
// `anova`, `regress`, `ident`) and doe/flight_log.h (the logs of `vodoe analyze`) are built on it.
//
//   DelimitedReader in = DelimitedReader::Open("runs.csv", {.what = "CSV file"});
//   TextLine line;
//   std::vector<std::string_view> fields;
//   while (in.Next(line)) {                         // blank and '#' lines skipped, CRLF trimmed
//     SplitFields(line.text, FieldSeparator::kComma, fields);
//     double v;
//     if (ParseNumber(fields[0], v) != NumberParse::kOk) …  // name in.SourceName():line.number
//   }
//
// What a file may hold, and what is refused (TextInputError, one sentence naming the file and
// the line): a UTF-8 byte-order mark at the start is skipped; a directory, a file that cannot be
// opened, a NUL byte anywhere (binary data, not text) and a line longer than
// DelimitedReaderOptions::max_line_bytes are errors. The NUL and line-length checks make a file
// of garbage fail on its first bad line after reading at most one block past it, so the memory
// of a reader is its buffer — block_bytes, growing to the longest line — whatever the file's size.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace vodoe::doe {

// A file that cannot be read as text, or a line that is not text (see the header).
class TextInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DelimitedReaderOptions {
  // Bytes requested per read(2). 1 MiB keeps the buffer in L2/L3 and the system calls rare; the
  // buffer grows beyond it only to hold a longer line.
  std::size_t block_bytes = std::size_t{1} << 20;
  // A line longer than this is refused as not being text (a CSV line of 4 MiB is ~200 000
  // fields); it bounds the reader's memory on a file without line ends.
  std::size_t max_line_bytes = std::size_t{4} << 20;
  // The kind of file, in messages: "CSV file", "log file".
  std::string what = "CSV file";
  // Return blank and '#' lines too (for formats whose header is a comment, e.g. EuRoC's).
  bool keep_every_line = false;
};

// One line of text: blanks (space, tab) and the CR of a CRLF ending trimmed off both ends.
struct TextLine {
  std::string_view text;    // valid until the next call of DelimitedReader::Next
  std::size_t number = 0;   // 1-based line number in the file
  std::size_t column = 1;   // 1-based byte column of text[0] in that line (after leading blanks)
};

class DelimitedReader {
 public:
  // Opens `path` for reading in blocks. Throws TextInputError when it does not exist, cannot be
  // opened, or is a directory.
  static DelimitedReader Open(const std::string& path, const DelimitedReaderOptions& options = {});
  // Reads `text` in memory (not copied: it must outlive the reader); `source_name` stands for the
  // file name in messages.
  static DelimitedReader FromText(std::string_view text, std::string source_name,
                                  const DelimitedReaderOptions& options = {});

  DelimitedReader(DelimitedReader&&) noexcept;
  DelimitedReader& operator=(DelimitedReader&&) noexcept;
  ~DelimitedReader();

  // The next line that is neither blank nor a '#' comment (any line with keep_every_line); false
  // at the end of the input.
  // Throws TextInputError on a NUL byte, a line longer than max_line_bytes or a read error.
  bool Next(TextLine& line);

  const std::string& SourceName() const { return source_name_; }
  // The size of the input in bytes when known up front (a regular file or text), else 0.
  std::uint64_t SizeHint() const { return size_hint_; }
  // Bytes of the input consumed by the lines returned so far.
  std::uint64_t BytesConsumed() const { return consumed_; }

 private:
  DelimitedReader() = default;
  bool Fill();  // reads one more block; false at the end of the file
  [[noreturn]] void FailNul(const char* line_begin, std::size_t line_number) const;

  std::string source_name_;
  DelimitedReaderOptions options_;
  int fd_ = -1;                       // -1 for text in memory
  std::unique_ptr<char[]> buffer_;    // file mode: the block buffer
  std::size_t capacity_ = 0;
  const char* begin_ = nullptr;       // unread bytes: [begin_, end_)
  const char* end_ = nullptr;
  bool eof_ = false;
  bool at_start_ = true;              // the byte-order mark is looked for at the first byte only
  const char* nul_ = nullptr;         // the first NUL byte in [begin_, end_), or nullptr
  std::size_t line_number_ = 0;
  std::uint64_t size_hint_ = 0;
  std::uint64_t consumed_ = 0;
};

enum class FieldSeparator {
  kComma,          // ',' (separators between double quotes do not split)
  kTab,            // '\t' (likewise)
  kBlanks,         // runs of spaces and tabs
  kBlanksOrComma,  // runs of spaces, tabs and commas (TUM files, as the TUM tools read them)
};

// The separator of a table from its header line: ',' if it holds one, else a tab, else blanks.
FieldSeparator DetectSeparator(std::string_view header_line);

// Splits `line` into `fields` (cleared first; its capacity is reused, so a loop over lines does
// not allocate): each field trimmed of blanks and of one surrounding pair of double quotes.
// An empty line gives no field with kBlanks and kBlanksOrComma, one empty field otherwise.
void SplitFields(std::string_view line, FieldSeparator separator, std::vector<std::string_view>& fields);

enum class NumberParse {
  kOk,
  kNotANumber,  // empty, or not wholly a decimal number
  kOutOfRange,  // a decimal number whose magnitude a double cannot hold (e.g. 1e309, 1e-400)
};

// A decimal number as std::from_chars reads it (general format: 1, -2.5, 3e-7, nan, inf,
// infinity in any case), a leading '+' also accepted, the whole field consumed.
NumberParse ParseNumber(std::string_view field, double& value);

}  // namespace vodoe::doe
