// Pose logs (doe/flight_log.h): TUM lines with comments, tabs and commas are read; CSV columns
// are found by name in any order; every malformed line is an error naming file:line and what was
// wrong — a non-number, a NaN, too few columns, a time that goes backwards (both lines named), a
// missing column, an empty file, a path that does not exist; repeated timestamps are kept first,
// averaged or refused and counted; EuRoC (both layouts, ns times), KITTI (with its times file)
// and CSV orientations are read.
#include <cmath>
#include <numbers>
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
  PoseLogOptions strict = kTum;
  strict.duplicate_times = DuplicateTimes::kError;
  const std::string repeat = ErrorOf(good + "# c\n0.2 1 2 3 0 0 0 1\n0.2 1 2 3 0 0 0 1\n", strict);
  EXPECT_NE(repeat.find("run01_vo.txt:4: the time 0.2"), std::string::npos) << repeat;
  EXPECT_NE(repeat.find("repeats the time of line 3"), std::string::npos) << repeat;
  const std::string back = ErrorOf(good + "# c\n0.2 1 2 3 0 0 0 1\n0.1 1 2 3 0 0 0 1\n", kTum);
  EXPECT_NE(back.find("run01_vo.txt:4: the time 0.10000000000000001 s goes backwards from the 0.20000000000000001 s of line 3"),
            std::string::npos)
      << back;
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
  EXPECT_EQ(ParseLogFormat("kitti"), LogFormat::kKitti);
  EXPECT_EQ(ParseLogFormat("euroc"), LogFormat::kEuroc);
  EXPECT_THROW(ParseLogFormat("rosbag"), std::invalid_argument);
  EXPECT_EQ(ParseDuplicateTimes("average"), DuplicateTimes::kAverage);
  EXPECT_THROW(ParseDuplicateTimes("keep_middle"), std::invalid_argument);
  EXPECT_EQ(ParseDuplicateTimes("keep_last"), DuplicateTimes::kKeepLast);
  EXPECT_EQ(ParseDuplicateTimes("keep_all"), DuplicateTimes::kKeepAll);
}

TEST(FlightLog, RepeatedTimestampsAreKeptFirstOrAveragedAndCounted) {
  const std::string text =
      "0.0 0 0 0 0 0 0 1\n0.1 1 0 0 0 0 0 1\n0.1 3 0 0 0 0 0 1\n0.1 5 0 0 0 0 0 1\n0.2 6 0 0 0 0 0 1\n0.2 8 0 0 0 0 0 1\n";
  const PoseLog first = ParsePoseLog(text, "gt.txt", kTum);
  ASSERT_EQ(first.t.size(), 3);
  EXPECT_EQ(first.duplicates, 3);
  EXPECT_EQ(first.duplicate_lines, (std::vector<int>{3, 4, 6}));
  EXPECT_EQ(first.position(1, 0), 1.0);
  EXPECT_EQ(first.line[2], 5);
  PoseLogOptions o = kTum;
  o.duplicate_times = DuplicateTimes::kAverage;
  const PoseLog mean = ParsePoseLog(text, "gt.txt", o);
  ASSERT_EQ(mean.t.size(), 3);
  EXPECT_EQ(mean.duplicates, 3);
  EXPECT_DOUBLE_EQ(mean.position(1, 0), 3.0);
  EXPECT_DOUBLE_EQ(mean.position(2, 0), 7.0);
  EXPECT_NEAR(mean.orientation[1].w(), 1.0, 1e-15);
}

TEST(FlightLog, ReadsEurocGroundTruthAndEstimateLayouts) {
  const PoseLogOptions o{.format = LogFormat::kEuroc};
  const PoseLog gt = ParsePoseLog(
      "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z [], v_RS_R_x [m s^-1]\n"
      "1403715524907143168,0.515356,1.996773,0.971104,0.161996,0.789985,-0.205376,0.554528,-0.002276\n"
      "1403715524912143104,0.515342,1.996723,0.971077,0.161904,0.790015,-0.205283,0.554546,-0.003425\n",
      "data.csv", o);
  ASSERT_EQ(gt.t.size(), 2);
  EXPECT_EQ(gt.t[0], 1403715524907143168.0 / 1e9);
  EXPECT_EQ(gt.position(1, 2), 0.971077);
  ASSERT_TRUE(gt.HasOrientation());
  const Eigen::Quaterniond q = Eigen::Quaterniond(0.161996, 0.789985, -0.205376, 0.554528).normalized();
  EXPECT_NEAR(gt.orientation[0].angularDistance(q), 0.0, 1e-12);
  // The columns are found by name: a header in another order.
  const PoseLog shuffled = ParsePoseLog("#timestamp [ns],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z [],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m]\n"
                                        "1000000000,1,0,0,0,7,8,9\n",
                                        "vicon.csv", o);
  EXPECT_EQ(shuffled.t[0], 1.0);
  EXPECT_EQ(shuffled.position(0, 0), 7.0);
  // Leica: position only.
  const PoseLog leica = ParsePoseLog("#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m]\n5,1,2,3\n", "leica.csv", o);
  EXPECT_FALSE(leica.HasOrientation());
  // Estimate layout without a header: timestamp, p, q (w first), more columns ignored.
  const PoseLog est = ParsePoseLog("2000000000,1,2,3,1,0,0,0,0.1,0.2,0.3\n3000000000,1,2,4,1,0,0,0,0.1,0.2,0.3\n", "est.csv", o);
  ASSERT_EQ(est.t.size(), 2);
  EXPECT_EQ(est.t[1], 3.0);
  EXPECT_EQ(est.position(1, 2), 4.0);
  EXPECT_NE(ErrorOf("1403715524.907,1,2,3,1,0,0,0\n", o).find("run01_vo.txt:1: the EuRoC timestamp '1403715524.907' is not an integer number of nanoseconds"),
            std::string::npos);
  EXPECT_NE(ErrorOf("1,2,3\n", o).find("run01_vo.txt:1: a EuRoC row has at least 8 values"), std::string::npos);
}

TEST(FlightLog, ReadsKittiPosesWithTheirTimesFile) {
  const PoseLogOptions o{.format = LogFormat::kKitti};
  const std::string poses =
      "1 0 0 0.5 0 1 0 0.25 0 0 1 2\n"
      "0 -1 0 1.5 1 0 0 0.75 0 0 1 3\n";
  const PoseLog log = ParsePoseLog(poses, "00.txt", o, "0.000000e+00\n1.037359e-01\n", "times.txt");
  ASSERT_EQ(log.t.size(), 2);
  EXPECT_EQ(log.t[1], 0.1037359);
  EXPECT_EQ(log.position(0, 1), 0.25);
  EXPECT_EQ(log.position(1, 2), 3.0);
  EXPECT_NEAR(log.orientation[1].angularDistance(Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()))), 0.0, 1e-12);
  std::string e;
  try {
    ParsePoseLog(poses, "00.txt", o, "0\n0.1\n0.2\n", "times.txt");
  } catch (const LogFormatError& x) {
    e = x.what();
  }
  EXPECT_NE(e.find("times.txt:3: the times file has 3 times but the pose file 00.txt has 2 poses"), std::string::npos) << e;
  try {
    ParsePoseLog(poses, "00.txt", o, "0\n", "times.txt");
  } catch (const LogFormatError& x) {
    e = x.what();
  }
  EXPECT_NE(e.find("00.txt:2: pose 2 has no time"), std::string::npos) << e;
  EXPECT_NE(ErrorOf("1 0 0 0.5\n", o).find("has no times"), std::string::npos);
}

TEST(FlightLog, ReadsCsvOrientationWhenTheHeaderHasIt) {
  const PoseLog log = ParsePoseLog("t,x,y,z,qw,qx,qy,qz\n0,1,2,3,0,0,0,1.004\n", "q.csv", kCsv);
  ASSERT_TRUE(log.HasOrientation());
  EXPECT_NEAR(log.orientation[0].z(), 1.0, 1e-15);  // normalised (a rounded unit quaternion)
  // Far from unit norm it is no rounded unit quaternion: refused naming the line (issue 25).
  EXPECT_NE(ErrorOf("t,x,y,z,qw,qx,qy,qz\n0,1,2,3,0,0,0,2\n", kCsv).find("run01_vo.txt:2: the orientation quaternion (w, x, y, z) has norm 2"),
            std::string::npos);
  EXPECT_FALSE(ParsePoseLog("t,x,y,z\n0,1,2,3\n", "p.csv", kCsv).HasOrientation());
  PoseLogOptions o = kCsv;
  o.columns.quaternion_required = true;
  EXPECT_NE(ErrorOf("t,x,y,z\n0,1,2,3\n", o).find("no column 'qw'"), std::string::npos);
  EXPECT_NE(ErrorOf("t,x,y,z,qw,qx,qy,qz\n0,1,2,3,0,0,0,0\n", kCsv).find("run01_vo.txt:2: the orientation quaternion is zero"),
            std::string::npos);
}

}  // namespace
}  // namespace vodoe::doe
