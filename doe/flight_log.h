// A logged position series — a VO estimate or a motion-capture track — read from a TUM
// trajectory file or a CSV file with a header row, with every line checked: the input of
// `vodoe analyze` (doe/logged_campaign.h).
//
//   TUM (the TUM RGB-D benchmark format):   # comment
//                                            1305031102.175304 1.3405 0.6266 1.6575 0.6574 0.6126 -0.2949 -0.3248
//     one pose per line, "timestamp tx ty tz qx qy qz qw", separated by spaces (tabs and commas
//     are accepted as the TUM tools accept them); lines starting with '#' and blank lines skipped.
//   CSV:  t,x,y,z,qw            a header row naming the columns, then one row per sample; the
//         0.0,1.2,0.3,1.0,1     columns for time and position are chosen by name (LogColumns,
//                               default t, x, y, z), others are ignored; '#' lines and blank
//                               lines skipped.
//
//   PoseLog vo = ReadPoseLog("logs/run01_vo.txt", {.format = LogFormat::kTum});
//   vo.t; vo.position;                     // n and n × 3, times strictly increasing
//
// Errors are LogFormatErrors "file:line: what was wrong; what to do" — a value that is not a
// number, a NaN or infinity, a line with too few (TUM: a number other than 8) columns,
// a time that does not increase, a CSV header without a chosen column, a file with no samples.
// Differences from the TUM tools (associate.py read_file_list): they ignore the column count
// and sort the lines by time, keeping the last of duplicate timestamps; here a pose line must
// have exactly 8 values and times must increase strictly, because a log that is out of order
// or carries a repeated time is two logs concatenated or a clock reset, which sorting would hide.
// Timestamps are in seconds in both formats.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace vodoe::doe {

class LogFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class LogFormat { kTum, kCsv };

// "tum" / "csv" and back; the parser throws std::invalid_argument naming the word.
const char* LogFormatName(LogFormat format);
LogFormat ParseLogFormat(const std::string& name);

// The CSV header names of the time and position columns.
struct LogColumns {
  std::string t = "t";
  std::string x = "x";
  std::string y = "y";
  std::string z = "z";
};

struct PoseLogOptions {
  LogFormat format = LogFormat::kTum;
  LogColumns columns;  // CSV only
};

struct PoseLog {
  std::string source;            // the file name, for messages
  Eigen::VectorXd t;             // s, strictly increasing
  Eigen::MatrixX3d position;     // m, one row per time
  std::vector<int> line;         // the 1-based file line of each sample, for messages
};

// Reads a log file. Throws LogFormatError naming the path when it cannot be opened.
PoseLog ReadPoseLog(const std::string& path, const PoseLogOptions& options);
// The same from text; `source` names it in messages.
PoseLog ParsePoseLog(const std::string& text, const std::string& source, const PoseLogOptions& options);

}  // namespace vodoe::doe
