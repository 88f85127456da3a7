// End-to-end tests of `vodoe run` on a small campaign: 2 Monte Carlo replicates write results.h5,
// report.html and the journal, and the results file holds what the runner computes in-process;
// a second run without --resume fails with one line and touches nothing; --resume on a complete
// journal flies nothing and gives the same results; --resume after a kill (a journal cut short
// with a torn last line) flies only the missing flights and ends equal to the uninterrupted run;
// shards write their own files and hold every flight once; bad options are usage errors.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_test_support.h"
#include "doe/small_campaign.h"
#include "doe/anova_transforms.h"
#include "doe/campaign_runner.h"
#include "doe/scenario.h"
#include "results/campaign_store.h"
#include "results/flight_journal.h"

namespace vodoe {
namespace {

namespace fs = std::filesystem;
using testing::CountLines;
using testing::ReadWholeFile;
using testing::RunVodoe;
using testing::ScratchDir;
using testing::WriteFile;

// Every flight as its full-precision journal line: equal lines = equal flights, bit for bit.
std::vector<std::string> FlightLines(const doe::CampaignResults& r) {
  std::vector<std::string> lines;
  for (const auto& f : r.flights) lines.push_back(results::FlightResultToJsonLine(f));
  return lines;
}

std::vector<double> PValues(const doe::CampaignResults& r) {
  std::vector<double> p;
  for (const auto& c : r.anova) {
    for (const auto& resp : c.responses) {
      for (const auto& s : resp.sources) p.push_back(s.p);
    }
  }
  return p;
}

// Each test has a scratch directory of its own (ctest runs tests in parallel) holding the small
// campaign's scenario (tests/doe/small_campaign.h), and flies only what it checks.
class RunCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ScratchDir(std::string("run_cli_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    WriteFile(dir_ + "/small.yaml", testing::kSmallCampaignYaml);
  }
  std::string Scenario() const { return "'" + dir_ + "/small.yaml'"; }
  // `vodoe run` of the small campaign into DIR/NAME with the extra options.
  testing::CliResult Run(const std::string& name, const std::string& options) const {
    return RunVodoe("run " + Scenario() + " --out '" + dir_ + "/" + name + "' " + options, dir_);
  }
  // One campaign without report into DIR/NAME, which must succeed.
  void RunOneCampaign(const std::string& name) const {
    const auto r = Run(name, "--no-report");
    ASSERT_EQ(r.status, 0) << r.err;
  }
  std::string dir_;
};

TEST_F(RunCli, WritesResultsReportAndJournalWithTheRunnersFlights) {
  const auto run = Run("out", "--replicates 2");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("vodoe run: small, seed 7, 2 campaigns x 4 runs: 8 flights (8 flown now, 0 from the journal)"),
            std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("ANOVA of each campaign: main model, Type III"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("\nN_x "), std::string::npos) << run.out;
  const std::string out = dir_ + "/out";
  EXPECT_TRUE(fs::exists(out + "/results.h5"));
  EXPECT_TRUE(fs::exists(out + "/report.html"));
  EXPECT_EQ(CountLines(ReadWholeFile(out + "/results.journal")), 9);  // header + 8 flights

  const doe::CampaignResults r = results::ReadCampaignHdf5(out + "/results.h5");
  EXPECT_EQ(r.scenario_name, "small");
  EXPECT_EQ(r.seed, 7u);
  EXPECT_EQ(r.campaigns, 2);
  EXPECT_EQ(r.anova_model, "main");
  EXPECT_EQ(r.shard_count, 1);
  ASSERT_EQ(r.anova.size(), 2u);
  // The file holds exactly what the runner computes in-process for this scenario.
  const doe::Scenario s = doe::LoadScenarioText(testing::kSmallCampaignYaml, "small.yaml");
  const doe::Design d = doe::BuildScenarioDesign(s);
  doe::CampaignResults expected;
  expected.flights = doe::RunFlights(s, d, {.campaigns = 2}, {}, nullptr);
  EXPECT_EQ(FlightLines(r), FlightLines(expected));
  expected.anova = doe::AnalyzeCampaigns(s, d, expected.flights);
  EXPECT_EQ(PValues(r), PValues(expected));
}

// The results file is streamed: flights read back from the journal 128 at a time (whole
// campaigns), each batch's campaign ANOVAs computed as it passes. 40 campaigns of 4 runs make two
// batches (128 + 32 flights); the file equals what the runner computes in-process over all.
TEST_F(RunCli, StreamedResultsFileEqualsTheInProcessAnalysisAcrossBatches) {
  const auto run = Run("out", "--replicates 40 --no-report --threads 2");
  ASSERT_EQ(run.status, 0) << run.err;
  const doe::CampaignResults r = results::ReadCampaignHdf5(dir_ + "/out/results.h5");
  const doe::Scenario s = doe::LoadScenarioText(testing::kSmallCampaignYaml, "small.yaml");
  const doe::Design d = doe::BuildScenarioDesign(s);
  doe::CampaignResults expected;
  expected.flights = doe::RunFlights(s, d, {.campaigns = 40, .threads = 1}, {}, nullptr);
  ASSERT_EQ(r.flights.size(), 160u);
  EXPECT_EQ(FlightLines(r), FlightLines(expected));
  expected.anova = doe::AnalyzeCampaigns(s, d, expected.flights);
  ASSERT_EQ(r.anova.size(), 40u);
  EXPECT_EQ(PValues(r), PValues(expected));
  const std::vector<doe::TransformedAnova> transforms = doe::AnalyzeEveryTransform(s, d, expected.flights);
  ASSERT_EQ(r.anova_transforms.size(), transforms.size());
  for (std::size_t t = 0; t < transforms.size(); ++t) {
    doe::CampaignResults a, b;
    a.anova = r.anova_transforms[t].anova;
    b.anova = transforms[t].anova;
    EXPECT_EQ(r.anova_transforms[t].transform, transforms[t].transform);
    EXPECT_EQ(PValues(a), PValues(b)) << transforms[t].transform;
    for (std::size_t c = 0; c < a.anova.size(); ++c) {
      for (std::size_t j = 0; j < a.anova[c].responses.size(); ++j) {
        const double x = a.anova[c].responses[j].lambda, y = b.anova[c].responses[j].lambda;
        EXPECT_TRUE(x == y || (std::isnan(x) && std::isnan(y))) << transforms[t].transform << " lambda " << x << " " << y;
      }
    }
  }
}

TEST_F(RunCli, SecondRunWithoutResumeFailsWithOneLineAndTouchesNothing) {
  RunOneCampaign("out");
  const std::string out = dir_ + "/out";
  const std::string journal = ReadWholeFile(out + "/results.journal"), h5 = ReadWholeFile(out + "/results.h5");
  const auto time = fs::last_write_time(out + "/results.h5");
  const auto r = Run("out", "--no-report");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("results.journal' exists from an earlier run; pass --resume"), std::string::npos) << r.err;
  EXPECT_EQ(ReadWholeFile(out + "/results.journal"), journal);
  EXPECT_EQ(ReadWholeFile(out + "/results.h5"), h5);
  EXPECT_EQ(fs::last_write_time(out + "/results.h5"), time);
  // The results file alone is protected as well.
  fs::remove(out + "/results.journal");
  const auto only_h5 = Run("out", "--no-report");
  EXPECT_EQ(only_h5.status, 1);
  EXPECT_NE(only_h5.err.find("results.h5' exists from an earlier run"), std::string::npos) << only_h5.err;
  EXPECT_EQ(ReadWholeFile(out + "/results.h5"), h5);
}

TEST_F(RunCli, ResumeOnACompleteJournalFliesNothingAndGivesTheSameResults) {
  RunOneCampaign("out");
  const std::string out = dir_ + "/out";
  const doe::CampaignResults before = results::ReadCampaignHdf5(out + "/results.h5");
  const std::string journal = ReadWholeFile(out + "/results.journal");
  const auto r = Run("out", "--resume --no-report --format json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["flown"], 0);
  EXPECT_EQ(j["from_journal"], 4);
  EXPECT_EQ(j["flights"], 4);
  EXPECT_EQ(j["anova"]["model"], "main");
  EXPECT_EQ(j["anova"]["responses"].size(), 17u);
  EXPECT_EQ(j["paths"]["results"], out + "/results.h5");
  EXPECT_TRUE(j["paths"]["report"].is_null());
  const doe::CampaignResults after = results::ReadCampaignHdf5(out + "/results.h5");
  EXPECT_EQ(FlightLines(after), FlightLines(before));
  EXPECT_EQ(PValues(after), PValues(before));
  EXPECT_EQ(ReadWholeFile(out + "/results.journal"), journal);
}

TEST_F(RunCli, ResumeAfterAKillFliesOnlyTheMissingFlights) {
  RunOneCampaign("full");
  const std::string killed = dir_ + "/killed";
  fs::create_directories(killed);
  // The journal as a kill leaves it: header, two flights, half of the third; no results file.
  std::istringstream full(ReadWholeFile(dir_ + "/full/results.journal"));
  std::string line, cut;
  for (int i = 0; i < 4 && std::getline(full, line); ++i) cut += i < 3 ? line + "\n" : line.substr(0, line.size() / 2);
  WriteFile(killed + "/results.journal", cut);
  const auto r = Run("killed", "--resume --no-report");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("4 flights (2 flown now, 2 from the journal)"), std::string::npos) << r.out;
  const doe::CampaignResults resumed = results::ReadCampaignHdf5(killed + "/results.h5");
  const doe::CampaignResults uninterrupted = results::ReadCampaignHdf5(dir_ + "/full/results.h5");
  EXPECT_EQ(FlightLines(resumed), FlightLines(uninterrupted));
  EXPECT_EQ(PValues(resumed), PValues(uninterrupted));
  EXPECT_EQ(CountLines(ReadWholeFile(killed + "/results.journal")), 5);
}

TEST_F(RunCli, ResumeWithAnotherSeedIsRefusedAndTouchesNothing) {
  RunOneCampaign("out");
  const std::string journal = ReadWholeFile(dir_ + "/out/results.journal");
  const auto r = Run("out", "--resume --seed 8 --no-report");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("seed"), std::string::npos) << r.err;
  EXPECT_EQ(ReadWholeFile(dir_ + "/out/results.journal"), journal);
}

TEST_F(RunCli, ShardsWriteTheirOwnFilesAndTogetherHoldEveryFlightOnce) {
  RunOneCampaign("full");
  const std::string out = dir_ + "/shards";
  std::set<std::string> lines;
  std::size_t total = 0;
  for (int i = 1; i <= 2; ++i) {
    const std::string tag = std::to_string(i) + "-of-2";
    const auto r = Run("shards", "--shard " + std::to_string(i) + "/2");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("shard " + std::to_string(i) + "/2: 2 flights"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("no ANOVA in a shard"), std::string::npos) << r.out;
    EXPECT_TRUE(fs::exists(out + "/results.shard-" + tag + ".journal"));
    const doe::CampaignResults shard = results::ReadCampaignHdf5(out + "/results.shard-" + tag + ".h5");
    EXPECT_EQ(shard.shard_index, i - 1);
    EXPECT_EQ(shard.shard_count, 2);
    EXPECT_TRUE(shard.anova.empty());
    for (const std::string& l : FlightLines(shard)) lines.insert(l);
    total += shard.flights.size();
  }
  EXPECT_FALSE(fs::exists(out + "/report.html"));
  EXPECT_FALSE(fs::exists(out + "/results.h5"));
  EXPECT_EQ(total, 4u);
  const std::vector<std::string> all = FlightLines(results::ReadCampaignHdf5(dir_ + "/full/results.h5"));
  EXPECT_EQ(lines, std::set<std::string>(all.begin(), all.end()));
}

TEST(RunCliErrors, BadShardsAndReplicatesAreUsageErrorsOfOneLine) {
  for (const char* shard : {"0/2", "3/2", "1/0", "a/b", "2", "1/2/3", "-1/2", "/2"}) {
    const auto r = RunVodoe(std::string("run --shard ") + shard + " --out /nonexistent/never");
    EXPECT_EQ(r.status, 2) << shard;
    EXPECT_EQ(CountLines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("--shard '" + std::string(shard) + "' is not I/N with 1 <= I <= N"), std::string::npos) << r.err;
  }
  for (const char* n : {"0", "-3"}) {
    const auto r = RunVodoe(std::string("run --replicates ") + n + " --out /nonexistent/never");
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(CountLines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("--replicates must be at least 1, not " + std::string(n)), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists("/nonexistent/never"));
}

TEST(RunCliErrors, ResumeWithoutAJournalSaysSo) {
  const std::string dir = ScratchDir("run_cli_nojournal");
  const auto r = RunVodoe("run --out '" + dir + "/none' --resume");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("no journal"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace vodoe
