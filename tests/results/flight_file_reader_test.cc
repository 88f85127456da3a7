// Tests of the flight file reader (results/flight_file_reader.h): a file of every run
// (FlightHdf5Builder, `vodoe simulate --all-runs`) and a one-run file read back give each flight's
// name, labels, series bit for bit and the generator's state-space truth as doe::StateSpaceTruthOf
// gives it from the record; files that are not flight files, unknown flights and damaged groups
// are one sentence naming the file and the place.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <hdf5.h>

#include "cli/cli_test_support.h"
#include "doe/campaign_runner.h"
#include "doe/flight_analysis.h"
#include "doe/scenario.h"
#include "doe/small_state_space_campaign.h"
#include "results/flight_file.h"
#include "results/flight_file_reader.h"

namespace vodoe::results {
namespace {

doe::Scenario StateSpaceScenario() {
  return doe::LoadScenarioText(testing::SmallStateSpaceCampaignYaml("ss", 7, 1, ""), "ss.yaml");
}

FlightFileInfo Info(const std::vector<int>& campaigns) {
  FlightFileInfo info;
  info.scenario_name = "ss";
  info.campaigns = campaigns;
  info.vo_rate_hz = 15.0;
  return info;
}

void ExpectSame(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const std::string& what) {
  ASSERT_EQ(a.rows(), b.rows()) << what;
  ASSERT_EQ(a.cols(), b.cols()) << what;
  EXPECT_TRUE(a == b) << what;
}

class FlightFileReaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::ScratchDir(std::string("flight_file_reader_") +
                               ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  std::string dir_;
};

TEST_F(FlightFileReaderTest, AFileOfEveryRunReadsBackEachFlightsSeriesAndTruth) {
  const doe::Scenario s = StateSpaceScenario();
  const doe::Design d = doe::BuildScenarioDesign(s);
  const std::vector<doe::FlightUnit> units = {{.campaign = 1, .run_index = 2}, {.campaign = 0, .run_index = 0}};
  std::vector<sim::FlightRecord> records;
  FlightHdf5Builder file(Info({}), /*all_runs=*/true);
  for (const doe::FlightUnit& u : units) {
    records.push_back(doe::FlyUnit(s, d, u));
    const doe::DesignRun& run = d.runs[static_cast<std::size_t>(u.run_index)];
    file.Add(records.back(), {.campaign = u.campaign, .run = run.run, .replicate = run.replicate});
  }
  const std::string path = dir_ + "/all.h5";
  file.Write(path);
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
  const FlightFileReader reader(path);
  // In group-name order: campaign_0000_run_0001 before campaign_0001_run_0003.
  EXPECT_EQ(reader.Flights(), (std::vector<std::string>{"c0-r1", "c1-r3"}));
  EXPECT_EQ(ReadHdf5StringAttribute(path, "/" + FlightGroupName(1, 3), "flight"), "c1-r3");
  for (std::size_t i = 0; i < units.size(); ++i) {
    const sim::FlightRecord& r = records[i];
    const doe::DesignRun& run = d.runs[static_cast<std::size_t>(units[i].run_index)];
    const doe::FlightWithTruth f = reader.Read("c" + std::to_string(units[i].campaign) + "-r" + std::to_string(run.run));
    EXPECT_EQ(f.campaign, units[i].campaign);
    EXPECT_EQ(f.run, run.run);
    EXPECT_EQ(f.design_point, run.design_point);
    EXPECT_EQ(f.replicate, run.replicate);
    EXPECT_EQ(f.status, sim::FlightStatusName(r.status));
    EXPECT_EQ(f.rate_hz, 15.0);
    ExpectSame(f.vo_position, r.vo_position, "vo/position");
    ExpectSame(f.true_position, r.vo_truth, "vo/truth");
    ExpectSame(f.vo_error, r.vo_error, "vo/error");
    const doe::StateSpaceTruth t = doe::StateSpaceTruthOf(r.spec.error);
    EXPECT_TRUE(f.truth.alone);
    EXPECT_EQ(f.truth.present, t.present);
    EXPECT_EQ(f.truth.generator_input, t.generator_input);
    EXPECT_EQ(f.truth.tav, t.tav);
    ExpectSame(f.truth.A, t.A, "A");
    ExpectSame(f.truth.B, t.B, "B");
    ExpectSame(f.truth.C, t.C, "C");
    ExpectSame(f.truth.K, t.K, "K");
    ExpectSame(f.truth.innovation_cov, t.innovation_cov, "Σe");
    ExpectSame(f.truth.K_min_phase, t.K_min_phase, "K_min_phase");
    ExpectSame(f.truth.innovation_cov_min_phase, t.innovation_cov_min_phase, "Σe_min_phase");
  }
}

TEST_F(FlightFileReaderTest, AOneRunFileNamesItsFlightsByCampaignAndTheFilesRun) {
  const doe::Scenario s = StateSpaceScenario();
  const doe::Design d = doe::BuildScenarioDesign(s);
  const std::vector<sim::FlightRecord> records = {doe::FlyUnit(s, d, {.campaign = 4, .run_index = 1}),
                                                  doe::FlyUnit(s, d, {.campaign = 5, .run_index = 1})};
  const std::string path = dir_ + "/one.h5";
  FlightFileInfo info = Info({4, 5});
  info.run = 2;
  WriteFlightFile(path, records, info);
  const FlightFileReader reader(path);
  EXPECT_EQ(reader.Flights(), (std::vector<std::string>{"c4-r2", "c5-r2"}));
  EXPECT_TRUE(reader.Read("c5-r2").vo_error == records[1].vo_error);
}

TEST_F(FlightFileReaderTest, WhatIsNotAFlightOfAFlightFileIsOneSentenceNamingThePlace) {
  const std::string text = dir_ + "/text.h5";
  { std::ofstream(text) << "not hdf5\n"; }
  const auto error_of = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of([&] { FlightFileReader r(text); }),
            "The flight file '" + text + "' cannot be opened as an HDF5 file.");
  const std::string other = dir_ + "/other.h5";
  {
    const hid_t f = H5Fcreate(other.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    H5Fclose(f);
  }
  EXPECT_NE(error_of([&] { FlightFileReader r(other); }).find("is not a vodoe flight file"), std::string::npos);

  const doe::Scenario s = StateSpaceScenario();
  const doe::Design d = doe::BuildScenarioDesign(s);
  const std::string path = dir_ + "/one.h5";
  FlightFileInfo info = Info({0});
  info.run = 1;
  WriteFlightFile(path, {doe::FlyUnit(s, d, {.campaign = 0, .run_index = 0})}, info);
  {
    const FlightFileReader reader(path);
    EXPECT_EQ(error_of([&] { reader.Read("c0-r2"); }), "The flight file '" + path + "' has no flight c0-r2.");
  }
  {
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    ASSERT_GE(H5Ldelete(f, "/campaign_0000/vo/error", H5P_DEFAULT), 0);
    H5Fclose(f);
  }
  const FlightFileReader reader(path);
  EXPECT_EQ(error_of([&] { reader.Read("c0-r1"); }),
            "The flight file '" + path + "', group 'campaign_0000'/vo has no dataset 'error'.");
}

}  // namespace
}  // namespace vodoe::results
