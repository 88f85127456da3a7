// Pose logs (doe/flight_log.h): TUM lines with comments, tabs and commas are read; CSV columns
// are found by name in any order; every malformed line is an error naming file:line and what was
// wrong — a non-number, a NaN, too few columns, a time that does not increase, a missing column,
// an empty file, a path that does not exist.
#include <string>

#include <gtest/gtest.h>

#include "doe/flight_log.h"

namespace vodoe::doe {
namespace {

const PoseLogOptions kTum{.format = LogFormat::kTum, .columns = {}};
const PoseLogOptions kCsv{.format = LogFormat::kCsv, .columns = {}};

std::string ErrorOf(const std::string& text, const PoseLogOptions& options) {
  try {
    ParsePoseLog(text, "run01_vo.txt", options);
  } catch (const LogFormatError& e) {
    return e.what();
  }
  return "";
}

TEST(FlightLog, ReadsTumWithCommentsTabsAndCommas) {
  const PoseLog log = ParsePoseLog(
      "# timestamp tx ty tz qx qy qz qw\n"
      "\n"
      "1305031102.175304 1.3405 0.6266 1.6575 0.6574 0.6126 -0.2949 -0.3248\r\n"
      "1305031102.211214\t1.3303\t0.6256\t1.6464\t0.6579\t0.6161\t-0.2932\t-0.3189\n"
      "  1305031102.243211,1.3160,0.6254,1.6382,0.6583,0.6183,-0.2927,-0.3151\n",
      "gt.txt", kTum);
  ASSERT_EQ(log.t.size(), 3);
  EXPECT_DOUBLE_EQ(log.t[0], 1305031102.175304);
  EXPECT_DOUBLE_EQ(log.position(1, 0), 1.3303);
  EXPECT_DOUBLE_EQ(log.position(2, 2), 1.6382);
  EXPECT_EQ(log.line[0], 3);
  EXPECT_EQ(log.line[2], 5);
}

TEST(FlightLog, ReadsCsvColumnsByName) {
  PoseLogOptions o = kCsv;
  o.columns = {.t = "time", .x = "px", .y = "py", .z = "pz"};
  const PoseLog log = ParsePoseLog("# Motive export\npz, time ,py,px,\"extra\"\n3,0.0,2,1,9\n6, 0.5 ,5,4,9\n", "m.csv", o);
  ASSERT_EQ(log.t.size(), 2);
  EXPECT_EQ(log.t[1], 0.5);
  EXPECT_EQ(log.position(0, 0), 1.0);
  EXPECT_EQ(log.position(1, 2), 6.0);
  EXPECT_EQ(log.line[1], 4);
}

TEST(FlightLog, MalformedTumLinesNameFileLineAndProblem) {
  const std::string good = "0.0 1 2 3 0 0 0 1\n";
  EXPECT_EQ(ErrorOf(good + "0.1 1 2 abc 0 0 0 1\n", kTum),
            "run01_vo.txt:2: the value tz 'abc' is not a number; fix or remove the line.");
  EXPECT_NE(ErrorOf(good + "0.1 1 nan 3 0 0 0 1\n", kTum).find("run01_vo.txt:2: the value ty is nan; a log must hold finite"),
            std::string::npos)
      << ErrorOf(good + "0.1 1 nan 3 0 0 0 1\n", kTum);
  EXPECT_NE(ErrorOf(good + "0.1 1 2 3\n", kTum).find("run01_vo.txt:2: a TUM pose line has 8 values"), std::string::npos);
  EXPECT_NE(ErrorOf(good + "0.1 1 2 3\n", kTum).find("this one has 4"), std::string::npos);
  const std::string back = ErrorOf(good + "# c\n0.2 1 2 3 0 0 0 1\n0.2 1 2 3 0 0 0 1\n", kTum);
  EXPECT_NE(back.find("run01_vo.txt:4: the time 0.2"), std::string::npos) << back;
  EXPECT_NE(back.find("(line 3)"), std::string::npos) << back;
  EXPECT_NE(back.find("strictly increasing"), std::string::npos) << back;
  EXPECT_NE(ErrorOf("# only a comment\n", kTum).find("run01_vo.txt: the log holds no samples"), std::string::npos);
}

TEST(FlightLog, MalformedCsvRowsNameFileLineAndProblem) {
  const std::string missing = ErrorOf("t,x,y\n0,1,2\n", kCsv);
  EXPECT_NE(missing.find("run01_vo.txt:1: the CSV header has no column 'z' for z (columns: t, x, y)"), std::string::npos)
      << missing;
  const std::string short_row = ErrorOf("t,x,y,z\n0,1,2,3\n1,2,3\n", kCsv);
  EXPECT_NE(short_row.find("run01_vo.txt:3: the row has 3 columns, too few for column 4 ('z') of the header on line 1"),
            std::string::npos)
      << short_row;
  EXPECT_NE(ErrorOf("t,x,y,z\n0,1,,3\n", kCsv).find("run01_vo.txt:2: the value of column 'y' '' is not a number"),
            std::string::npos);
  EXPECT_NE(ErrorOf("t,x,y,z\n0,1,2,inf\n", kCsv).find("run01_vo.txt:2: the value of column 'z' is inf"),
            std::string::npos);
  EXPECT_NE(ErrorOf("t,x,y,z\n", kCsv).find("no samples after its header"), std::string::npos);
}

TEST(FlightLog, MissingFileNamesThePath) {
  try {
    ReadPoseLog("/nonexistent/run07_mocap.txt", kTum);
    FAIL() << "a missing file was read";
  } catch (const LogFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/run07_mocap.txt: cannot open the log file"), std::string::npos);
  }
  EXPECT_EQ(ParseLogFormat("csv"), LogFormat::kCsv);
  EXPECT_THROW(ParseLogFormat("kitti"), std::invalid_argument);
}

}  // namespace
}  // namespace vodoe::doe
