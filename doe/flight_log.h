// A logged pose series — a VO estimate or a motion-capture track — read from a file in one of
// the formats the VO/SLAM community writes, with every line checked: the input of
// `vodoe analyze` (doe/logged_campaign.h).
//
//   tum    (TUM RGB-D benchmark; also rpg_trajectory_evaluation's stamped_*.txt):
//            # timestamp tx ty tz qx qy qz qw
//            1305031102.175304 1.3405 0.6266 1.6575 0.6574 0.6126 -0.2949 -0.3248
//          one pose per line, time in seconds, separated by spaces (tabs and commas accepted as
//          the TUM tools accept them); '#' lines and blank lines skipped.
//   euroc  (EuRoC MAV data.csv: state_groundtruth_estimate0/, vicon0/, leica0/, and estimates
//          written in that layout):
//            #timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z [], v_RS_R_x …
//            1403715524907143168,0.515356,1.996773,0.971104,0.161996,0.789985,-0.205376,0.554528,…
//          comma-separated, time in integer nanoseconds (divided by 1e9, as evo does). With the
//          '#timestamp' header the position and orientation columns are found by name
//          (p_RS_R_x … and q_RS_w …, as the ground truth names them; p_WS_… / q_WS_… and the
//          Leica's position-only p_RS_R_x are also taken); without one, or when the header does not
//          name them, the estimate layout "timestamp, px, py, pz, qw, qx, qy, qz[, …]" (evo's
//          read_euroc_csv_trajectory) is read by position.
//   kitti  (KITTI odometry poses, e.g. poses/00.txt): the first three rows of the 4 × 4 pose,
//          row-major, 12 numbers a line, with the times in a separate file (times.txt of the
//          sequence: one time in seconds a line, as many lines as poses; PoseLogOptions::times_path).
//   csv    a header row naming the columns, then one row per sample; time and position columns
//          chosen by name (LogColumns, default t, x, y, z), an orientation when the header also
//          has the quaternion columns (default qx, qy, qz, qw); others ignored; '#' lines skipped.
//
//   PoseLog vo = ReadPoseLog("logs/run01_vo.txt", {.format = LogFormat::kTum});
//   vo.t; vo.position; vo.orientation;   // n, n × 3, n (or empty: the log has no orientation)
//   vo.duplicates;                        // repeated timestamps resolved by duplicate_times
//
// Repeated timestamps (duplicate_times): a public log may hold two poses with the same time (evo's
// V102.txt has 4), and the peer tools treat them differently, so each rule is available:
//   keep_first (default)  the first line of each run of equal times;
//   keep_last             the last line, what the TUM RGB-D tools get (associate.py reads a file
//                         into a dictionary keyed by time, so a later line overwrites an earlier);
//   keep_all              every line, as evo (its readers keep every row, and its association has
//                         no uniqueness rule, so each repeat is a pair of its own) and
//                         rpg_trajectory_evaluation (np.loadtxt) do; the times are then only
//                         non-decreasing, which the evo and nearest associations accept;
//   average               the run replaced by its mean position (and normalised mean orientation);
//   error                 the file refused, naming both lines.
// Every line dropped or merged (keep_all: every repeated line kept) is counted in `duplicates`
// (and the lines in duplicate_lines), which `vodoe analyze` prints and stores.
// A time smaller than the one before is always an error naming both lines: a log that goes
// backwards is two logs concatenated or a clock reset, which sorting (as the TUM tools do) would
// hide.
//
// Errors are LogFormatErrors "file:line: what was wrong; what to do" — a value that is not a
// number, a NaN or infinity, a line with the wrong number of values, a time that goes backwards,
// a header without a chosen column, a KITTI times file of another length, a file with no samples.
// Files are read with the shared delimited-text reader (doe/delimited_text.h): a UTF-8
// byte-order mark is skipped; a directory, a NUL byte or a line over 4 MiB is refused naming it.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vodoe::doe {

class LogFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class LogFormat { kTum, kEuroc, kKitti, kCsv };

// "tum" / "euroc" / "kitti" / "csv" and back; the parser throws std::invalid_argument naming the word.
const char* LogFormatName(LogFormat format);
LogFormat ParseLogFormat(const std::string& name);

enum class DuplicateTimes { kKeepFirst, kKeepLast, kKeepAll, kAverage, kError };

// "keep_first" / "keep_last" / "keep_all" / "average" / "error" and back; the parser throws
// std::invalid_argument.
const char* DuplicateTimesName(DuplicateTimes policy);
DuplicateTimes ParseDuplicateTimes(const std::string& name);

// The CSV header names of the time, position and (optional) orientation columns.
struct LogColumns {
  std::string t = "t";
  std::string x = "x";
  std::string y = "y";
  std::string z = "z";
  // The quaternion: read when the header has all four (with these defaults), required when the
  // manifest names them (quaternion_required).
  std::string qx = "qx", qy = "qy", qz = "qz", qw = "qw";
  bool quaternion_required = false;
};

struct PoseLogOptions {
  LogFormat format = LogFormat::kTum;
  LogColumns columns;                // csv only
  std::string times_path;            // kitti only: the times file
  DuplicateTimes duplicate_times = DuplicateTimes::kKeepFirst;
};

struct PoseLog {
  std::string source;                            // the file name, for messages
  Eigen::VectorXd t;                             // s, strictly increasing (keep_all: non-decreasing)
  Eigen::MatrixX3d position;                     // m, one row per time
  std::vector<Eigen::Quaterniond> orientation;   // unit quaternions, one per time; empty: none logged
  // The same orientations as rotation matrices, as evo builds its poses: from the normalised
  // quaternion, or for kitti the 3 × 3 block as the file prints it (orthonormal only to its
  // digits), so that rotation errors are evo's to the last digits.
  std::vector<Eigen::Matrix3d> rotation;
  std::vector<int> line;                         // the 1-based file line of each sample, for messages
  // Lines removed by duplicate_times (dropped or merged into the first of their run), and the
  // first few of them (at most 10), for the notes.
  Eigen::Index duplicates = 0;
  std::vector<int> duplicate_lines;

  bool HasOrientation() const { return !orientation.empty(); }
};

// Reads a log file (and, for kitti, its times file). Throws LogFormatError naming the path when
// it cannot be opened.
PoseLog ReadPoseLog(const std::string& path, const PoseLogOptions& options);
// The same from text; `source` names it in messages. kitti takes the times file's text and name.
PoseLog ParsePoseLog(const std::string& text, const std::string& source, const PoseLogOptions& options,
                     const std::string& times_text = "", const std::string& times_source = "");

}  // namespace vodoe::doe
