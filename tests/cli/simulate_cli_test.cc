// End-to-end tests of `vodoe simulate`: the summary line, the CSV columns of issue 6 with
// err = vo − true, the HDF5 file's VO table, MOCAP series and true generator parameters (read
// back with the HDF5 library), identical files on 1 and 2 threads, and clear errors for bad
// runs, trajectories leaving the arena and coefficients without a policy.
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_test_support.h"
#include "doe/small_campaign.h"
#include "doe/design.h"
#include "doe/flight_setup.h"
#include "doe/scenario.h"
#include "results/csv_table.h"
#include "results/flight_file.h"

namespace vodoe {
namespace {

using testing::ReadWholeFile;
using testing::RunVodoe;
using testing::ScratchDir;
using testing::WriteFile;

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  std::string cell;
  while (std::getline(s, cell, ',')) out.push_back(cell);
  return out;
}

TEST(SimulateCli, PrintsOneSummaryLinePerFlight) {
  const auto r = RunVodoe("simulate --run 3");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("run 3 (height=1, tav=0.6, yf=no, light=100) campaign 0: 53.9 s, 810 VO samples"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("tracking RMS"), std::string::npos);
  EXPECT_NE(r.out.find("status completed"), std::string::npos);
}

TEST(SimulateCli, CsvHasTheIssueColumnsAndErrIsVoMinusTrue) {
  const std::string dir = ScratchDir("simulate_csv");
  const auto r = RunVodoe("simulate --run 7 --out '" + dir + "/f.csv'");
  ASSERT_EQ(r.status, 0) << r.err;
  std::stringstream in(ReadWholeFile(dir + "/f.csv"));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "campaign,t,ref_x,ref_y,ref_z,true_x,true_y,true_z,yaw,vo_x,vo_y,vo_z,err_x,err_y,err_z");
  int rows = 0;
  while (std::getline(in, line)) {
    const auto c = Split(line);
    ASSERT_EQ(c.size(), 15u);
    for (int a = 0; a < 3; ++a) {
      const double vo = std::stod(c[9 + a]), truth = std::stod(c[5 + a]), err = std::stod(c[12 + a]);
      EXPECT_NEAR(vo - truth, err, 1e-12);
    }
    ++rows;
  }
  EXPECT_NE(r.out.find(std::to_string(rows) + " VO samples"), std::string::npos) << r.out;
}

TEST(SimulateCli, Hdf5HoldsVoMocapAndTheTrueGeneratorParameters) {
  const std::string dir = ScratchDir("simulate_h5");
  const std::string path = dir + "/f.h5";
  const auto r = RunVodoe("simulate --run 5 --replicates 2 --out '" + path + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(results::FlightGroupName(1), "campaign_0001");
  for (const char* rep : {"/campaign_0000", "/campaign_0001"}) {
    const std::string g = rep;
    const auto t = results::ReadHdf5Dataset(path, g + "/vo/t");
    const auto err = results::ReadHdf5Dataset(path, g + "/vo/error");
    ASSERT_EQ(err.dims.size(), 2u);
    EXPECT_EQ(err.dims[0], t.dims[0]);
    EXPECT_EQ(err.dims[1], 3u);
    const auto mt = results::ReadHdf5Dataset(path, g + "/mocap/t");
    EXPECT_NEAR(static_cast<double>(mt.dims[0]) / t.dims[0], 240.0 / 15.0, 0.1);
    EXPECT_EQ(results::ReadHdf5StringAttribute(path, g, "status"), "completed");
  }
  // The stored coefficients are those of the thesis models at run 5 after the policy.
  const doe::Scenario s = doe::LoadEmbeddedScenario("thesis");
  const doe::Design d = doe::BuildDesign(s.factors, s.design, s.seed);
  const sim::FlightSpec spec = doe::MakeFlightSpec(s, d, d.runs[4]);
  const auto c = results::ReadHdf5Dataset(path, "/campaign_0000/generator/noise_coefficients");
  ASSERT_EQ(c.values.size(), 15u);
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(c.values[a * 5 + 0], spec.error.noise[a].N);
    EXPECT_EQ(c.values[a * 5 + 1], spec.error.noise[a].K);
    EXPECT_EQ(c.values[a * 5 + 2], spec.error.noise[a].T_B);
    EXPECT_EQ(c.values[a * 5 + 3], spec.error.noise[a].Q_B);
  }
  // Replicates differ.
  EXPECT_NE(results::ReadHdf5Dataset(path, "/campaign_0000/vo/error").values,
            results::ReadHdf5Dataset(path, "/campaign_0001/vo/error").values);
  // Units on the datasets (every one: tests/cli/file_conventions_check.py).
  EXPECT_EQ(results::ReadHdf5StringAttribute(path, "/campaign_0000/vo/position", "units"), "m");
  EXPECT_EQ(results::ReadHdf5StringAttribute(path, "/campaign_0000/vo/position", "frame"), "world");
  EXPECT_EQ(results::ReadHdf5StringAttribute(path, "/campaign_0000/mocap/t", "units"), "s");
}

TEST(SimulateCli, OneAndTwoThreadsWriteIdenticalFiles) {
  const std::string dir = ScratchDir("simulate_threads");
  ASSERT_EQ(RunVodoe("simulate --run 4 --replicates 3 --threads 1 --out '" + dir + "/a.csv'").status, 0);
  ASSERT_EQ(RunVodoe("simulate --run 4 --replicates 3 --threads 2 --out '" + dir + "/b.csv'").status, 0);
  const std::string a = ReadWholeFile(dir + "/a.csv");
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, ReadWholeFile(dir + "/b.csv"));
}

TEST(SimulateCli, BadInputGivesOneClearLine) {
  const std::string dir = ScratchDir("simulate_bad");
  auto r = RunVodoe("simulate --run 99");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--run must lie in 1..16"), std::string::npos) << r.err;

  const std::string base =
      "factors:\n"
      "  - {name: height, unit: m, levels: [1, 2]}\n"
      "  - {name: tav, unit: rad/s, levels: [0.2, 0.6]}\n"
      "  - {name: yf, levels: [\"no\", \"yes\"]}\n"
      "  - {name: light, unit: lx, levels: [100, 250]}\n"
      "design: {type: full}\n";
  WriteFile(dir + "/wide.yaml", base + "flight: {trajectory: {circle_radius: 3}}\n"
                                       "error_model: {noise: {non_positive_policy: thesis}}\n");
  r = RunVodoe("simulate '" + dir + "/wide.yaml' --run 1");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("leaves the arena"), std::string::npos) << r.err;

  WriteFile(dir + "/nopolicy.yaml", base);
  r = RunVodoe("simulate '" + dir + "/nopolicy.yaml' --run 2");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("At run 2 (height=2, tav=0.2, yf=no, light=100) the VO error coefficient N on axis x"),
            std::string::npos)
      << r.err;

  // TAV fixed at 3 rad/s instead of the factor: 9 m/s² on the 1 m circle.
  WriteFile(dir + "/fast.yaml", base + "flight: {factors: {tav: '', fixed_tav: 3}}\n"
                                       "error_model: {noise: {non_positive_policy: thesis}}\n");
  r = RunVodoe("simulate '" + dir + "/fast.yaml' --run 1");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("unreachable: a TAV of 3 rad/s on a circle of radius 1 m"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace vodoe

namespace vodoe {
namespace {

// The memory `vodoe simulate` estimates before it flies prices each flight with its own cell's
// settings: a flight.cells entry of 6 laps at 2 m is estimated as the flight of a 6-lap scenario,
// the other cells as the 1-lap flights (the base flight section's duration was used for every
// cell, so a 6-lap cell was priced at a third of its rows). --max-memory 1 refuses every estimate,
// so the message quotes it without flying.
TEST(SimulateCli, MemoryEstimateUsesEachCellsOwnFlightSettings) {
  const std::string dir = ScratchDir("simulate_cell_estimate");
  const std::string base = testing::kSmallCampaignYaml;
  const std::string trajectory_end = "ramp_time: 1.5}\n";
  const std::size_t at = base.find(trajectory_end);
  ASSERT_NE(at, std::string::npos);
  std::string cells = base, six = base;
  cells.insert(at + trajectory_end.size(), "  cells:\n    - {levels: {height: 2}, trajectory: {laps: 6}}\n");
  six.replace(six.find("laps: 1,"), 8, "laps: 6,");
  WriteFile(dir + "/cells.yaml", cells);
  WriteFile(dir + "/six.yaml", six);
  WriteFile(dir + "/one.yaml", base);
  const auto estimate = [&](const std::string& file, const std::string& what) {
    const auto r = RunVodoe("simulate '" + dir + "/" + file + "' " + what + " --replicates 2 --max-memory 1 --out '" + dir +
                            "/f.h5'", dir);
    EXPECT_EQ(r.status, 1) << r.out;
    EXPECT_EQ(testing::CountLines(r.err), 1) << r.err;
    const std::size_t from = r.err.find("an estimated ");
    return from == std::string::npos ? r.err : r.err.substr(from, r.err.find(", beyond") - from);
  };
  // Run 2 is at 2 m (height first), run 1 at 1 m.
  const std::string cell = estimate("cells.yaml", "--run 2"), six_lap = estimate("six.yaml", "--run 2");
  EXPECT_EQ(cell, six_lap);
  EXPECT_NE(cell, estimate("one.yaml", "--run 2"));
  EXPECT_EQ(estimate("cells.yaml", "--run 1"), estimate("one.yaml", "--run 1"));
  // --all-runs: the longest flight is the 6-lap one.
  const std::string all = estimate("cells.yaml", "--all-runs");
  EXPECT_NE(all.find(six_lap.substr(six_lap.find("a flight of"))), std::string::npos) << all << " / " << six_lap;
}

}  // namespace
}  // namespace vodoe
