// End-to-end test of what vodoe's files say they hold: on one small campaign whose VO error is
// the state-space component alone (a replicated 2^2 design, so that a run's cell replicate is not
// 0), `vodoe run`, `vodoe export`, and `vodoe simulate` of one run into HDF5 and CSV; then
// tests/cli/file_conventions_check.py reads them with h5py, json and pandas and checks units and
// frames on every dataset, the MOCAP rate, Σe in every truth group, the truth sidecar's
// provenance, one labelling of each flight in all five files (and that it is the same flight), and
// the identification rows of the bias table against numpy.
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "cli_test_support.h"

namespace vodoe {
namespace {

using testing::ReadWholeFile;
using testing::RunVodoe;
using testing::ScratchDir;
using testing::WriteFile;

// Debian's interpreter, which python3-pandas and python3-h5py (scripts/install-deps.sh) serve.
constexpr const char* kPython = "/usr/bin/python3";

// Run 6 of the run sheet: design point 1 (height 2, tav 0.4), the cell's second replicate.
constexpr int kRun = 6;

constexpr const char* kScenario =
    "name: conventions\n"
    "seed: 5\n"
    "factors:\n"
    "  - {name: height, unit: m, levels: [1, 2]}\n"
    "  - {name: tav, unit: rad/s, levels: [0.4, 0.6]}\n"
    "design: {type: full, replicates: 2}\n"
    "flight:\n"
    "  physics_rate: 250\n"
    "  trajectory: {laps: 1, hover_time: 0.5, ground_time: 0.5, line_length: 0.5, climb_speed: 1.0,\n"
    "               cruise_speed: 1.0, ramp_time: 1.5}\n"
    "error_model:\n"
    "  components: [state_space]\n"
    "  state_space: {source: thesis, variable: tav, input: vo_position, innovation_std: [0.002, 0.002, 0.002]}\n"
    "analysis:\n"
    "  ident: {methods: [po-moesp], inputs: [vo_position, true_position]}\n";

TEST(FileConventions, EveryFileLabelsAFlightAlikeAndSaysItsUnits) {
  const std::string dir = ScratchDir("file_conventions");
  WriteFile(dir + "/s.yaml", kScenario);
  const auto design = RunVodoe("design '" + dir + "/s.yaml' --format csv", dir);
  ASSERT_EQ(design.status, 0) << design.err;
  const auto run = RunVodoe("run '" + dir + "/s.yaml' --replicates 2 --no-report --out '" + dir + "/out'", dir);
  ASSERT_EQ(run.status, 0) << run.err;
  for (const std::string table : {"runs", "bias"}) {
    const auto r = RunVodoe("export '" + dir + "/out/results.h5' --table " + table + " --out '" + dir + "/" + table + ".csv'", dir);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  for (const std::string out : {"f.h5", "f.csv"}) {
    const auto r = RunVodoe("simulate '" + dir + "/s.yaml' --run " + std::to_string(kRun) + " --replicates 2 --out '" + dir +
                                "/" + out + "'",
                            dir);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  const std::string log = dir + "/check.log";
  const std::string cmd = std::string(kPython) + " '" + VODOE_SOURCE_DIR + "/tests/cli/file_conventions_check.py' '" + dir +
                          "/out/results.h5' '" + dir + "/runs.csv' '" + dir + "/bias.csv' '" + dir + "/f.h5' '" + dir +
                          "/f.csv' " + std::to_string(kRun) + " >'" + log + "' 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << ReadWholeFile(log);
  EXPECT_NE(ReadWholeFile(log).find("ok: "), std::string::npos) << ReadWholeFile(log);
}

TEST(FileConventions, SimulateCampaignIsZeroBasedAndTheOldReplicateOptionSaysSo) {
  const std::string dir = ScratchDir("file_conventions_options");
  WriteFile(dir + "/s.yaml", kScenario);
  const auto old = RunVodoe("simulate '" + dir + "/s.yaml' --run 1 --replicate 3", dir);
  EXPECT_EQ(old.status, 2);
  EXPECT_EQ(testing::CountLines(old.err), 1) << old.err;
  EXPECT_NE(old.err.find("--replicate 3 is --campaign 2"), std::string::npos) << old.err;
  const auto negative = RunVodoe("simulate '" + dir + "/s.yaml' --run 1 --campaign -1", dir);
  EXPECT_EQ(negative.status, 2);
  EXPECT_NE(negative.err.find("--campaign must be at least 0, not -1"), std::string::npos) << negative.err;
  const auto r = RunVodoe("simulate '" + dir + "/s.yaml' --run 2 --campaign 3", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("campaign 3: "), std::string::npos) << r.out;
}

}  // namespace
}  // namespace vodoe
