// Tests of the external command method (results/external_ident_method.h): the input file holds
// the series with their units, exactly; the answer reader takes arrays of rows and refuses what
// is not a model with the reason; a command's model arrives as written and its folder goes, a
// failing command's reason names its status, the end of its stderr and the folder kept.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "results/external_ident_method.h"
#include "results/flight_file.h"

namespace vodoe::results {
namespace {

namespace fs = std::filesystem;

std::string Scratch(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/external_ident_" + name + "_" + std::to_string(::getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void Write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

struct Series {
  Eigen::MatrixXd u = Eigen::MatrixXd::Random(50, 3), y = Eigen::MatrixXd::Random(50, 3) * 1e-3,
                  p = Eigen::MatrixXd::Random(50, 3);
  doe::IdentificationSeries Get() const {
    return {.flight = "c1-r4", .input = "vo_position", .u = u, .y = y, .reference = p, .rate_hz = 15.0,
            .levels = {{.factor = "height", .value = 2.0, .unit = "m", .label = "2"},
                       {.factor = "light", .value = std::nan(""), .unit = "", .label = "dim"}},
            .order = 3};
  }
};

TEST(ExternalIdentInput, HoldsTheSeriesExactlyWithTheirUnits) {
  const std::string dir = Scratch("input");
  const Series s;
  WriteIdentificationInput(dir + "/in.h5", s.Get(), "mine");
  const Hdf5Dataset u = ReadHdf5Dataset(dir + "/in.h5", "/u");
  ASSERT_EQ(u.dims, (std::vector<unsigned long long>{50, 3}));
  for (int i = 0; i < 50; ++i) {
    for (int j = 0; j < 3; ++j) EXPECT_EQ(u.values[static_cast<std::size_t>(3 * i + j)], s.u(i, j));
  }
  const Hdf5Dataset y = ReadHdf5Dataset(dir + "/in.h5", "/y");
  EXPECT_EQ(y.values[4], s.y(1, 1));
  EXPECT_EQ(ReadHdf5Dataset(dir + "/in.h5", "/t").values[15], 1.0);
  EXPECT_EQ(ReadHdf5Dataset(dir + "/in.h5", "/rate").values.at(0), 15.0);
  EXPECT_EQ(ReadHdf5Dataset(dir + "/in.h5", "/order").values.at(0), 3.0);
  EXPECT_EQ(ReadHdf5Dataset(dir + "/in.h5", "/level_values").values.at(0), 2.0);
  EXPECT_EQ(ReadHdf5StringAttribute(dir + "/in.h5", "/u", "units"), "m");
  EXPECT_EQ(ReadHdf5StringAttribute(dir + "/in.h5", "/u", "frame"), "world");
  EXPECT_EQ(ReadHdf5StringAttribute(dir + "/in.h5", "/t", "units"), "s");
  EXPECT_EQ(ReadHdf5StringAttribute(dir + "/in.h5", "/rate", "units"), "Hz");
  EXPECT_EQ(ReadHdf5StringAttribute(dir + "/in.h5", "/level_values", "units"), "m,1");
  EXPECT_EQ(ReadHdf5StringAttribute(dir + "/in.h5", "/", "flight"), "c1-r4");
  EXPECT_EQ(ReadHdf5StringAttribute(dir + "/in.h5", "/", "format"), "vodoe-ident-input");
}

TEST(ExternalIdentAnswer, ReadsArraysOfRowsAndRefusesWhatIsNotAModel) {
  const std::string dir = Scratch("answer");
  Write(dir + "/ok.json", R"({"A": [[0.5, 0], [0, 0.25]], "B": [[1], [2]], "C": [[1, 0]], "K": [[0.1], [0.2]],
                              "innovation_cov": 4e-6, "x0": [1, 2]})");
  const doe::IdentifiedModel m = ReadIdentificationAnswer(dir + "/ok.json");
  EXPECT_EQ(m.A(1, 1), 0.25);
  EXPECT_EQ(m.B.rows(), 2);
  EXPECT_EQ(m.innovation_cov(0, 0), 4e-6);
  EXPECT_EQ(m.predictor_x0.size(), 2);
  EXPECT_EQ(m.D.size(), 0);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"{\"A\": [[NaN]]}", "is not JSON"},
      {"{\"A\": [[NaN]]}", "NaN and Infinity, which Python's json writes, are not JSON"},
      {"[1, 2]", "is not a JSON object"},
      {"{\"A\": [[1]], \"B\": [[1]], \"C\": [[1]], \"K\": [[1]]}", "the answer has no \"innovation_cov\""},
      {"{\"A\": [[1, 2], [3]]}", "\"A\" row 1 does not have the length of row 0 (2)"},
      {"{\"A\": [[\"x\"]]}", "\"A\" holds \"x\" at row 0, column 0; expected a number"},
      {"{\"error\": \"singular data\"}", "the method reports: singular data"},
  };
  for (const auto& [text, message] : bad) {
    Write(dir + "/bad.json", text);
    try {
      ReadIdentificationAnswer(dir + "/bad.json");
      ADD_FAILURE() << text << " accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(ReadIdentificationAnswer(dir + "/missing.json"), std::runtime_error);
}

TEST(ExternalIdentCommand, ReturnsTheModelWrittenAndRemovesTheFolderOrKeepsItWithTheReason) {
  const std::string dir = Scratch("command");
  const std::string answer =
      R"({"A": [[0.5,0,0],[0,0.4,0],[0,0,0.3]], "B": [[1,0,0],[0,1,0],[0,0,1]], "C": [[1,0,0],[0,1,0],[0,0,1]],
          "K": [[0.2,0,0],[0,0.2,0],[0,0,0.2]], "innovation_cov": [[1e-6,0,0],[0,1e-6,0],[0,0,1e-6]]})";
  Write(dir + "/answer.json", answer);
  // The command checks it was given an existing input file, then writes the fixed answer.
  Write(dir + "/ok.sh", "test -s \"$1\" || exit 9\ncat '" + dir + "/answer.json' > \"$2\"\n");
  Write(dir + "/fail.sh", "echo starting >&2\necho boom >&2\nexit 2\n");
  const Series s;
  doe::IdentMethodSpec spec{.name = "fixed", .command = {"sh", dir + "/ok.sh", "{in}", "{out}"}, .timeout = 10};
  const auto method = MakeExternalCommandMethod(spec, {.work_dir = dir + "/work"});
  const doe::IdentifiedModel m = method->Identify(s.Get());
  EXPECT_EQ(m.A(1, 1), 0.4);
  EXPECT_EQ(m.innovation_cov(2, 2), 1e-6);
  EXPECT_FALSE(fs::exists(dir + "/work/c1-r4.fixed.vo_position")) << "the folder of a flight that succeeded stays";

  spec.name = "failing";
  spec.command = {"sh", dir + "/fail.sh", "{in}", "{out}"};
  const auto failing = MakeExternalCommandMethod(spec, {.work_dir = dir + "/work"});
  try {
    failing->Identify(s.Get());
    ADD_FAILURE() << "a failing command gave a model";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "the command exited with status 2; its stderr ends: boom (files kept in " +
                                         fs::absolute(dir + "/work").string() + "/c1-r4.failing.vo_position)");
  }
  EXPECT_TRUE(fs::exists(dir + "/work/c1-r4.failing.vo_position/in.h5"));
  EXPECT_TRUE(fs::exists(dir + "/work/c1-r4.failing.vo_position/stderr.txt"));
}

}  // namespace
}  // namespace vodoe::results
