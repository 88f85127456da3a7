// End-to-end tests of users' own identification code in `vodoe run` (issue 23): an external
// numpy PO-MOESP (examples/ident/numpy_pomoesp.py) is scored like the built-in methods and leaves
// the built-in rows of the bias table unchanged; external results are bit-identical on 1 and 2
// threads and after a kill -9 and --resume; commands that exit non-zero, hang past their timeout,
// print malformed JSON, wrong matrix sizes or NaN fail their flight with one note line and the run
// finishes; the Octave adapter (examples/ident/octave_n4sid.m, SLICOT's N4SID) runs; the C++
// example (examples/ident/cpp_method.cc) registers a method the runner scores.
// Tests that need python3-numpy/scipy/h5py or octave-control are skipped with a message when absent.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "cli_test_support.h"
#include "results/campaign_store.h"
#include "results/flight_journal.h"

namespace vodoe {
namespace {

namespace fs = std::filesystem;

constexpr const char* kPython = "/usr/bin/python3";

bool HavePythonNumerics() {
  return std::system("/usr/bin/python3 -c 'import numpy, scipy, h5py' >/dev/null 2>&1") == 0;
}

bool HaveOctaveControl() {
  return std::system("octave --no-gui -q --eval 'pkg load control; exit(!exist(\"n4sid\"))' >/dev/null 2>&1") == 0;
}

std::string Example(const std::string& name) { return std::string(testing::SourceDir()) + "/examples/ident/" + name; }

// A 2 × 2 campaign of short flights whose VO error is the thesis' state-space model alone.
std::string Scenario(const std::string& methods, const std::string& inputs = "[vo_position]") {
  return "name: ext\n"
         "seed: 23\n"
         "factors:\n"
         "  - {name: height, unit: m, levels: [1, 2]}\n"
         "  - {name: tav, unit: rad/s, levels: [0.4, 0.6]}\n"
         "design: {type: full}\n"
         "flight:\n"
         "  physics_rate: 250\n"
         "  trajectory: {laps: 2, hover_time: 0.5, ground_time: 0.5, line_length: 0.5, climb_speed: 1.0,\n"
         "               cruise_speed: 1.0, ramp_time: 1.5}\n"
         "error_model:\n"
         "  components: [state_space]\n"
         "  state_space: {source: thesis, variable: tav, input: vo_position, innovation_std: [0.002, 0.002, 0.002]}\n"
         "analysis:\n"
         "  ident: {methods: " + methods + ", inputs: " + inputs + "}\n";
}

std::string NumpyMethod(double timeout = 300) {
  return "{name: numpy-po-moesp, order: 3, timeout: " + std::to_string(timeout) + ", command: [" + kPython + ", '" +
         Example("numpy_pomoesp.py") + "', '{in}', '{out}']}";
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The bias table's rows of one method (CSV lines).
std::vector<std::string> RowsOf(const std::string& csv, const std::string& method) {
  std::vector<std::string> rows;
  for (const std::string& line : Lines(csv)) {
    if (line.find("," + method + ",") != std::string::npos) rows.push_back(line);
  }
  return rows;
}

std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream s(line);
  for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

std::vector<std::string> FlightLines(const std::string& results) {
  std::vector<std::string> lines;
  for (const auto& f : results::ReadCampaignHdf5(results).flights) lines.push_back(results::FlightResultToJsonLine(f));
  return lines;
}

class ExternalIdent : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::ScratchDir(std::string("external_ident_") +
                               ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  std::string Write(const std::string& name, const std::string& text) const {
    const std::string path = dir_ + "/" + name;
    testing::WriteFile(path, text);
    return path;
  }
  testing::CliResult Run(const std::string& scenario, const std::string& out, const std::string& extra) const {
    return testing::RunVodoe("run '" + scenario + "' --out '" + dir_ + "/" + out + "' --no-report " + extra, dir_);
  }
  std::string Bias(const std::string& out) const {
    const testing::CliResult r = testing::RunVodoe("export '" + dir_ + "/" + out + "/results.h5' --table bias", dir_);
    EXPECT_EQ(r.status, 0) << r.err;
    return r.out;
  }
  std::string dir_;
};

TEST_F(ExternalIdent, NumpyPoMoespIsScoredLikeTheBuiltInAndLeavesTheBuiltInRowsUnchanged) {
  if (!HavePythonNumerics()) GTEST_SKIP() << "needs /usr/bin/python3 with numpy, scipy and h5py (apt-get install python3-scipy python3-h5py)";
  const std::string alone = Write("alone.yaml", Scenario("[po-moesp]"));
  const std::string both = Write("both.yaml", Scenario("[po-moesp, " + NumpyMethod() + "]"));
  ASSERT_EQ(Run(alone, "alone", "--replicates 2 --threads 2").status, 0);
  const testing::CliResult r = Run(both, "both", "--replicates 2 --threads 2");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string a = Bias("alone"), b = Bias("both");
  const std::vector<std::string> builtin = RowsOf(a, "po-moesp");
  ASSERT_FALSE(builtin.empty());
  EXPECT_EQ(RowsOf(b, "po-moesp"), builtin) << "the external method changed the built-in rows";
  // The numpy method's rows: every one of the 8 flights scored (n = 8 in the pooled rows).
  const std::vector<std::string> numpy = RowsOf(b, "numpy-po-moesp");
  ASSERT_EQ(numpy.size(), builtin.size());
  std::map<std::string, std::vector<std::string>> pooled;
  for (const std::string& line : numpy) {
    const std::vector<std::string> cells = Cells(line);
    if (cells.size() > 3 && cells[3].empty()) pooled[cells[0]] = cells;  // the pooled row: no cell
  }
  ASSERT_TRUE(pooled.count("rel_h2_error"));
  const std::vector<std::string>& h2 = pooled["rel_h2_error"];
  ASSERT_EQ(h2.size(), 17u);
  // n + dropped_unstable = the 8 flights; none failed.
  EXPECT_EQ(std::stoi(h2[9]) + std::stoi(h2[15]), 8) << "the pooled rel_h2_error row";
  EXPECT_EQ(h2[16], "0") << "the pooled rel_h2_error row";
  // The same method in numpy and in vodoe's C++: the relative H2 error of the input channel and
  // |eig A| agree flight by flight (measured: 3e-6 relative and 5e-9), stable or not alike.
  const doe::CampaignResults res = results::ReadCampaignHdf5(dir_ + "/both/results.h5");
  ASSERT_EQ(res.flights.size(), 8u);
  for (const doe::FlightResult& f : res.flights) {
    ASSERT_EQ(f.ident_variants.size(), 2u);
    const doe::IdentVariant& c = f.ident_variants[0];
    const doe::IdentVariant& p = f.ident_variants[1];
    EXPECT_EQ(p.method, "numpy-po-moesp");
    EXPECT_EQ(p.ident.ok, c.ident.ok) << doe::FlightName(f) << ": " << p.ident.error << " / " << c.ident.error;
    if (!p.ident.ok || !c.ident.ok) continue;
    EXPECT_EQ(std::isnan(p.rel_h2_error), std::isnan(c.rel_h2_error)) << doe::FlightName(f);
    if (!std::isnan(c.rel_h2_error)) {
      EXPECT_NEAR(p.rel_h2_error, c.rel_h2_error, 1e-3 * c.rel_h2_error) << doe::FlightName(f);
    }
    ASSERT_EQ(p.eig_abs.size(), c.eig_abs.size());
    for (std::size_t i = 0; i < p.eig_abs.size(); ++i) EXPECT_NEAR(p.eig_abs[i], c.eig_abs[i], 1e-5) << doe::FlightName(f);
  }
  EXPECT_FALSE(fs::exists(dir_ + "/both/external_ident") && !fs::is_empty(dir_ + "/both/external_ident"))
      << "the files of flights that succeeded are kept";
}

TEST_F(ExternalIdent, ExternalResultsAreIdenticalOnOneAndTwoThreadsAndAfterAKillAndResume) {
  if (!HavePythonNumerics()) GTEST_SKIP() << "needs /usr/bin/python3 with numpy, scipy and h5py (apt-get install python3-scipy python3-h5py)";
  const std::string scenario = Write("s.yaml", Scenario("[" + NumpyMethod() + ", po-moesp]"));
  ASSERT_EQ(Run(scenario, "one", "--replicates 1 --threads 1").status, 0);
  ASSERT_EQ(Run(scenario, "two", "--replicates 1 --threads 2").status, 0);
  const std::vector<std::string> one = FlightLines(dir_ + "/one/results.h5");
  EXPECT_EQ(FlightLines(dir_ + "/two/results.h5"), one);

  // Killed (SIGKILL) once the journal holds a flight, then resumed.
  const std::string out = dir_ + "/killed";
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    ::execl(testing::VodoeBinary(), testing::VodoeBinary(), "run", scenario.c_str(), "--out", out.c_str(),
            "--replicates", "1", "--threads", "2", "--no-report", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  bool killed = false;
  for (int i = 0; i < 6000; ++i) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) break;  // ended before the kill: resume is a no-op
    if (testing::CountLines(testing::ReadWholeFile(out + "/results.journal")) >= 2) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      killed = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(killed) << "the run ended before a flight was journaled";
  const testing::CliResult resumed = Run(scenario, "killed", "--replicates 1 --threads 2 --resume");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(FlightLines(out + "/results.h5"), one);
}

TEST_F(ExternalIdent, FailingCommandsFailTheirFlightWithOneNoteLineAndTheRunFinishes) {
  const std::string good = R"({"A": [[0.5,0,0],[0,0.4,0],[0,0,0.3]], "B": [[0.01,0,0],[0,0.01,0],[0,0,0.01]],)"
                           R"( "C": [[1,0,0],[0,1,0],[0,0,1]], "K": [[0.2,0,0],[0,0.2,0],[0,0,0.2]],)"
                           R"( "innovation_cov": [[1e-6,0,0],[0,1e-6,0],[0,0,1e-6]]})";
  const std::string wrong = R"({"A": [[0.5,0],[0,0.4]], "B": [[1,0,0],[0,1,0]], "C": [[1,0],[0,1],[0,0]],)"
                            R"( "K": [[0.2,0,0],[0,0.2,0]], "innovation_cov": [[1e-6,0,0],[0,1e-6,0],[0,0,1e-6]]})";
  const std::string nan = R"({"A": [[0.5,0,0],[0,"nan",0],[0,0,0.3]], "B": [[0.01,0,0],[0,0.01,0],[0,0,0.01]],)"
                          R"( "C": [[1,0,0],[0,1,0],[0,0,1]], "K": [[0.2,0,0],[0,0.2,0],[0,0,0.2]],)"
                          R"( "innovation_cov": [[1e-6,0,0],[0,1e-6,0],[0,0,1e-6]]})";
  Write("good.json", good);
  Write("wrong.json", wrong);
  Write("nan.json", nan);
  Write("exits.sh", "echo 'Traceback: no convergence' >&2\nexit 3\n");
  Write("hangs.sh", "sleep 30\n");
  Write("garbage.sh", "printf '{\"A\": [[0.5' > \"$2\"\n");
  Write("copy.sh", "cat \"$3\" > \"$2\"\n");
  const auto method = [&](const std::string& name, const std::string& script, const std::string& extra,
                          const std::string& timeout) {
    return "{name: " + name + ", timeout: " + timeout + ", command: [sh, '" + dir_ + "/" + script + "', '{in}', '{out}'" +
           extra + "]}";
  };
  const std::string methods = "[po-moesp, " + method("ok", "copy.sh", ", '" + dir_ + "/good.json'", "30") + ", " +
                              method("exits", "exits.sh", "", "30") + ", " + method("hangs", "hangs.sh", "", "1") +
                              ", " + method("garbage", "garbage.sh", "", "30") + ", " +
                              method("wrong", "copy.sh", ", '" + dir_ + "/wrong.json'", "30") + ", " +
                              method("nan", "copy.sh", ", '" + dir_ + "/nan.json'", "30") + "]";
  const std::string scenario = Write("s.yaml", Scenario(methods));
  const auto start = std::chrono::steady_clock::now();
  const testing::CliResult r = Run(scenario, "out", "--replicates 1 --threads 2");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_LT(seconds, 30.0) << "the hanging command was not cut at its 1 s timeout";
  const doe::CampaignResults res = results::ReadCampaignHdf5(dir_ + "/out/results.h5");
  ASSERT_EQ(res.flights.size(), 4u);
  const std::string kept = fs::absolute(dir_ + "/out/external_ident").string();
  for (const doe::FlightResult& f : res.flights) {
    const std::string name = doe::FlightName(f);
    ASSERT_EQ(f.ident_variants.size(), 7u);
    EXPECT_TRUE(f.ident_variants[0].ident.ok);
    EXPECT_TRUE(f.ident_variants[1].ident.ok) << f.ident_variants[1].ident.error;
    const std::vector<std::string> notes = Lines(f.notes);
    ASSERT_EQ(notes.size(), 5u) << f.notes;
    const std::vector<std::pair<std::string, std::string>> expected = {
        {"exits", "the command exited with status 3; its stderr ends: Traceback: no convergence"},
        {"hangs", "the command was still running after 1"},
        {"garbage", "is not JSON"},
        {"wrong", "the identified model has order 2 (A is 2 x 2); the analysis asks for order 3"},
        {"nan", "the identified A holds nan at row 1, column 1 (0-based); every value must be finite"}};
    for (std::size_t k = 0; k < expected.size(); ++k) {
      const std::string& line = notes[k];
      EXPECT_EQ(line.rfind(name + ": the identification " + expected[k].first + ".vo_position failed: ", 0), 0u) << line;
      EXPECT_NE(line.find(expected[k].second), std::string::npos) << line;
      const std::string folder = kept + "/" + name + "." + expected[k].first + ".vo_position";
      EXPECT_NE(line.find("(files kept in " + folder + ")"), std::string::npos) << line;
      EXPECT_TRUE(fs::exists(folder + "/in.h5")) << folder;
      EXPECT_FALSE(f.ident_variants[2 + k].ident.ok);
    }
  }
  // The failures are the bias table's dropped_failed, the working method's rows are whole.
  const std::string bias = Bias("out");
  bool saw_failed = false;
  for (const std::string& row : RowsOf(bias, "exits")) {
    if (row.rfind("rel_h2_error,exits,vo_position,,", 0) == 0) {
      saw_failed = true;
      const std::vector<std::string> cells = Cells(row);
      ASSERT_EQ(cells.size(), 17u) << row;
      EXPECT_EQ(cells[9], "0") << row;   // n
      EXPECT_EQ(cells[15], "0") << row;  // dropped_unstable
      EXPECT_EQ(cells[16], "4") << row;  // dropped_failed
    }
  }
  EXPECT_TRUE(saw_failed) << bias;
}

TEST_F(ExternalIdent, OctaveN4sidAdapterIsScored) {
  if (!HaveOctaveControl()) GTEST_SKIP() << "needs octave with the control package (apt-get install octave octave-control)";
  const std::string method = "{name: octave-n4sid, order: 3, timeout: 120, command: [octave, --no-gui, -q, '" +
                             Example("octave_n4sid.m") + "', '{in}', '{out}']}";
  const std::string scenario = Write("s.yaml", Scenario("[po-moesp, " + method + "]", "[true_position]"));
  const testing::CliResult r = Run(scenario, "out", "--replicates 1 --threads 2");
  ASSERT_EQ(r.status, 0) << r.err;
  const doe::CampaignResults res = results::ReadCampaignHdf5(dir_ + "/out/results.h5");
  ASSERT_EQ(res.flights.size(), 4u);
  int scored = 0;
  for (const doe::FlightResult& f : res.flights) {
    const doe::IdentVariant& n4sid = f.ident_variants.at(1);
    EXPECT_EQ(n4sid.method, "octave-n4sid");
    // A flight whose n4sid predictor is unstable fails as a built-in one would; the adapter's
    // Σe is its predictor's residual covariance, so the invariant holds on the others.
    if (!n4sid.ident.ok) {
      EXPECT_NE(n4sid.ident.error.find("stable"), std::string::npos) << n4sid.ident.error;
      continue;
    }
    ++scored;
    EXPECT_TRUE(n4sid.truth_known) << doe::FlightName(f);
    EXPECT_TRUE(n4sid.ident.noise_consistent) << doe::FlightName(f);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(n4sid.ident.innovation_cov_ratio[k], 1.0, 1e-9) << doe::FlightName(f);
  }
  EXPECT_GE(scored, 2);
  EXPECT_FALSE(RowsOf(Bias("out"), "octave-n4sid").empty());
}

TEST_F(ExternalIdent, TheCppExampleRegistersAMethodThatTheRunnerScores) {
  const std::string scenario = Write("s.yaml", Scenario("[po-moesp, twice-block-rows]"));
  const std::string binary = std::string(testing::BuildDir()) + "/tests/cpp_ident_method";
  const std::string out = dir_ + "/bias.csv";
  ASSERT_EQ(std::system(("'" + binary + "' '" + scenario + "' 1 > '" + out + "'").c_str()), 0);
  const std::string csv = testing::ReadWholeFile(out);
  bool pooled = false;
  for (const std::string& row : RowsOf(csv, "twice-block-rows")) {
    if (row.rfind("rel_h2_error,twice-block-rows,vo_position,-1,", 0) == 0) {
      pooled = true;
      const std::vector<std::string> cells = Cells(row);
      ASSERT_EQ(cells.size(), 11u) << row;
      EXPECT_EQ(std::stoi(cells[8]) + std::stoi(cells[9]), 4) << row;  // n + dropped_unstable: every flight
      EXPECT_EQ(cells[10], "0") << row;                                 // none failed
    }
  }
  EXPECT_TRUE(pooled) << csv;
  // The built-in method's rows sit beside it.
  EXPECT_FALSE(RowsOf(csv, "po-moesp").empty());
}

}  // namespace
}  // namespace vodoe
