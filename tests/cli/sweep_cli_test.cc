// End-to-end tests of `vodoe sweep` on the small sweep (tests/doe/small_sweep.h: laps 1, 2 ×
// replicates per cell 1, 2 of a 2^2 design of short flights): --list prints every variant as a
// complete scenario that `vodoe run` flies to the same numbers; a sweep writes every variant's
// results, the summary (one row per variant × response × source, rates equal to the variants'
// ANOVAs) and the report page; shards merged with `vodoe merge DIR` equal the one-process sweep
// bit for bit; a sweep killed with SIGKILL and resumed equals the uninterrupted one; an earlier
// sweep is not overwritten; a bad sweep section fails in one line before any flight.
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include "cli/cli_test_support.h"
#include "cli/sweep_test_support.h"
#include "doe/small_sweep.h"
#include "doe/sweep.h"
#include "results/campaign_store.h"
#include "results/csv_table.h"
#include "results/flight_journal.h"
#include "results/run_directory_lock.h"

namespace vodoe {
namespace {

namespace fs = std::filesystem;
using testing::ReadWholeFile;
using testing::RunVodoe;
using testing::ScratchDir;
using testing::WriteFile;

const char* const kVariants[] = {"laps-1_replicates-1", "laps-1_replicates-2", "laps-2_replicates-1", "laps-2_replicates-2"};

class SweepCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ScratchDir(std::string("sweep_cli_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    scenario_ = dir_ + "/small_sweep.yaml";
    WriteFile(scenario_, testing::SmallSweepYaml());
  }
  testing::CliResult Sweep(const std::string& out, const std::string& options) const {
    return RunVodoe("sweep '" + scenario_ + "' --out '" + dir_ + "/" + out + "' " + options, dir_);
  }
  std::string dir_, scenario_;
};

int JournalLines(const std::string& path) { return testing::CountLines(ReadWholeFile(path)); }

TEST_F(SweepCli, ListPrintsEveryVariantAsACompleteScenarioThatRunFliesTheSame) {
  const auto list = RunVodoe("sweep '" + scenario_ + "' --list --format json", dir_);
  ASSERT_EQ(list.status, 0) << list.err;
  const nlohmann::json j = nlohmann::json::parse(list.out);
  ASSERT_EQ(j["variants"].size(), 4u);
  EXPECT_EQ(j["axes"][0]["key"], "flight.trajectory.laps");
  for (std::size_t v = 0; v < 4; ++v) {
    EXPECT_EQ(j["variants"][v]["name"], kVariants[v]);
    EXPECT_EQ(j["variants"][v]["runs"], v % 2 == 0 ? 4 : 8);
  }
  const auto table = RunVodoe("sweep '" + scenario_ + "' --list", dir_);
  ASSERT_EQ(table.status, 0) << table.err;
  EXPECT_NE(table.out.find("# ---- variant 3/4: laps-2_replicates-1 (flight.trajectory.laps = 2, design.replicates = 1)"),
            std::string::npos)
      << table.out;
  EXPECT_FALSE(fs::exists(dir_ + "/vodoe-out"));

  // The third variant's text, run on its own, flies what the sweep flies for it.
  WriteFile(dir_ + "/variant.yaml", j["variants"][2]["text"].get<std::string>());
  const auto run = RunVodoe("run '" + dir_ + "/variant.yaml' --out '" + dir_ + "/run' --no-report", dir_);
  ASSERT_EQ(run.status, 0) << run.err;
  const auto sweep = Sweep("sweep", "--no-report");
  ASSERT_EQ(sweep.status, 0) << sweep.err;
  const doe::CampaignResults alone = results::ReadCampaignHdf5(dir_ + "/run/results.h5");
  const doe::CampaignResults in_sweep = results::ReadCampaignHdf5(dir_ + "/sweep/" + kVariants[2] + "/results.h5");
  ASSERT_EQ(alone.flights.size(), 4u);
  ASSERT_EQ(in_sweep.flights.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(results::FlightResultToJsonLine(alone.flights[i]), results::FlightResultToJsonLine(in_sweep.flights[i]));
  }
}

TEST_F(SweepCli, WritesEveryVariantTheSummaryAndTheReportPage) {
  const auto r = Sweep("out", "--replicates 2");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("vodoe sweep: small, 4 variants (grid of flight.trajectory.laps x design.replicates), 2 campaigns "
                       "each: 48 flights (48 flown now, 0 from the journals)"),
            std::string::npos)
      << r.out;
  const std::string out = dir_ + "/out";
  for (const char* v : kVariants) {
    EXPECT_TRUE(fs::exists(out + "/" + v + "/results.h5")) << v;
    EXPECT_TRUE(fs::exists(out + "/" + v + "/results.journal")) << v;
    EXPECT_TRUE(fs::exists(out + "/" + v + "/report.html")) << v;
  }
  EXPECT_TRUE(fs::exists(out + "/summary.h5"));
  EXPECT_TRUE(fs::exists(out + "/sweep.json"));
  const std::string page = ReadWholeFile(out + "/report.html");
  EXPECT_NE(page.find("<a href=\"laps-2_replicates-2/report.html\">"), std::string::npos);
  EXPECT_NE(page.find("Rejection rate against flight.trajectory.laps"), std::string::npos);
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    EXPECT_TRUE(fs::exists(out + "/figures/sweep_power_1.png"));
    EXPECT_TRUE(fs::exists(out + "/figures/sweep_error_2.png"));
  }

  // summary.csv: the columns, and every row's rate is the variant's own rejection count.
  const results::CsvTable csv = results::CsvTable::Read(out + "/summary.csv");
  const std::vector<std::string> want = {"variant", "laps", "replicates", "response", "source", "truth", "analysed",
                                         "rejected", "power", "mc_se", "power_low", "power_high", "flights", "mean",
                                         "sd", "bias", "rmse", "rel_bias", "rel_rmse", "null_cause", "calibration",
                                         "artefact_z"};
  EXPECT_EQ(csv.Header(), want);
  // A null source's row says what its rate means ("none" when within Monte Carlo error of alpha);
  // other rows leave the cause empty.
  {
    const std::vector<std::string> cause = csv.Text("null_cause"), row_truth = csv.Text("truth");
    bool any_null = false;
    for (std::size_t i = 0; i < cause.size(); ++i) {
      if (row_truth[i] == "null") {
        any_null = true;
        EXPECT_FALSE(cause[i].empty()) << "row " << i;
      } else {
        EXPECT_TRUE(cause[i].empty()) << "row " << i;
      }
    }
    EXPECT_TRUE(any_null);
  }
  const std::vector<std::string> variant = csv.Text("variant"), response = csv.Text("response"), source = csv.Text("source");
  const std::vector<std::string> truth = csv.Text("truth"), laps = csv.Text("laps");
  std::size_t expected_rows = 0, checked = 0;
  for (std::size_t v = 0; v < 4; ++v) {
    const doe::CampaignResults res = results::ReadCampaignHdf5(out + "/" + kVariants[v] + "/results.h5");
    ASSERT_EQ(res.anova.size(), 2u);
    for (std::size_t j = 0; j < res.anova[0].responses.size(); ++j) {
      const doe::ResponseAnova& ra = res.anova[0].responses[j];
      // One row per source analysed in at least one campaign; one row when no campaign's ANOVA of
      // this response could be computed (campaign 0's alone may fail where others do not).
      std::set<std::string> analysed_sources;
      for (const doe::CampaignAnova& c : res.anova) {
        if (!c.responses[j].ok) continue;
        for (const auto& source : c.responses[j].sources) analysed_sources.insert(source.name);
      }
      expected_rows += std::max<std::size_t>(analysed_sources.size(), 1);
      for (std::size_t k = 0; ra.ok && k < ra.sources.size(); ++k) {
        int rejected = 0, analysed = 0;
        for (const doe::CampaignAnova& c : res.anova) {
          if (!c.responses[j].ok) continue;
          ++analysed;
          rejected += c.responses[j].sources[k].p < 0.05;
        }
        for (std::size_t row = 0; row < csv.Rows(); ++row) {
          if (variant[row] != kVariants[v] || response[row] != ra.response || source[row] != ra.sources[k].name) continue;
          EXPECT_EQ(csv.Numeric("rejected")[static_cast<Eigen::Index>(row)], rejected);
          EXPECT_EQ(csv.Numeric("analysed")[static_cast<Eigen::Index>(row)], analysed);
          EXPECT_EQ(laps[row], v < 2 ? "1" : "2");
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(csv.Rows(), expected_rows);
  EXPECT_GT(checked, 40u);
  // The small campaign's truth: N doubles with height (active on N_x), does not depend on TAV.
  bool height_active = false, tav_null = false;
  for (std::size_t row = 0; row < csv.Rows(); ++row) {
    if (response[row] != "N_x") continue;
    height_active = height_active || (source[row] == "height" && truth[row] == "active");
    tav_null = tav_null || (source[row] == "tav" && truth[row] == "null");
  }
  EXPECT_TRUE(height_active);
  EXPECT_TRUE(tav_null);
  // Bias and RMSE of a fitted term with known truth are numbers; of e_max there is no truth.
  const std::vector<std::string> rmse = csv.Text("rmse");
  for (std::size_t row = 0; row < csv.Rows(); ++row) {
    if (response[row] == "N_x") {
      EXPECT_FALSE(rmse[row].empty()) << row;
    }
    if (response[row] == "e_max") {
      EXPECT_TRUE(rmse[row].empty()) << row;
    }
  }
}

TEST_F(SweepCli, ShardsMergedEqualTheOneProcessSweepBitForBit) {
  const auto whole = Sweep("whole", "--no-report --threads 2");
  ASSERT_EQ(whole.status, 0) << whole.err;
  for (int i = 1; i <= 3; ++i) {
    const auto part = Sweep("shards", "--no-report --threads 1 --shard " + std::to_string(i) + "/3");
    ASSERT_EQ(part.status, 0) << part.err;
    EXPECT_NE(part.out.find("shard " + std::to_string(i) + "/3: 8 flights"), std::string::npos) << part.out;
  }
  EXPECT_TRUE(fs::exists(dir_ + "/shards/laps-1_replicates-2/results.shard-2-of-3.h5"));
  EXPECT_FALSE(fs::exists(dir_ + "/shards/summary.csv"));
  // Merging with a shard missing names the flights that are not there.
  fs::rename(dir_ + "/shards/laps-2_replicates-2/results.shard-3-of-3.h5", dir_ + "/shard3.h5");
  const auto missing = RunVodoe("merge '" + dir_ + "/shards' --out '" + dir_ + "/merged' --no-report", dir_);
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("flights are missing"), std::string::npos) << missing.err;
  // Named by the sweep shard that flies them (3/3), not by the variant's own campaign shard index
  // (flight g of a variant starting at global flight o is in sweep shard (o + g) mod 3 + 1).
  EXPECT_NE(missing.err.find("of sweep shard 3/3"), std::string::npos) << missing.err;
  EXPECT_EQ(missing.err.find("of sweep shard 1/3"), std::string::npos) << missing.err;
  EXPECT_EQ(missing.err.find("of sweep shard 2/3"), std::string::npos) << missing.err;
  EXPECT_NE(missing.err.find("`vodoe sweep --shard I/N --resume`"), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(dir_ + "/merged")) << "a failed merge wrote the variants before the missing one";
  fs::rename(dir_ + "/shard3.h5", dir_ + "/shards/laps-2_replicates-2/results.shard-3-of-3.h5");
  const auto merge = RunVodoe("merge '" + dir_ + "/shards' --out '" + dir_ + "/merged' --no-report", dir_);
  ASSERT_EQ(merge.status, 0) << merge.err;
  EXPECT_NE(merge.out.find("merged the sweep small: 4 variants, 24 flights from 12 shard files"), std::string::npos)
      << merge.out;
  testing::ExpectSameSweep(scenario_, dir_ + "/whole", dir_ + "/merged");
}

TEST_F(SweepCli, ResumeAfterSigkillEqualsTheUninterruptedSweep) {
  const auto whole = Sweep("whole", "--no-report");
  ASSERT_EQ(whole.status, 0) << whole.err;
  const std::string out = dir_ + "/killed";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const std::string log = dir_ + "/killed.log";
    std::freopen(log.c_str(), "w", stdout);
    std::freopen(log.c_str(), "a", stderr);
    ::execl(VODOE_BINARY, VODOE_BINARY, "sweep", scenario_.c_str(), "--out", out.c_str(), "--no-report", "--threads", "1",
            static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  // Kill it once the second variant has begun (its journal holds the header and a flight).
  const std::string journal = out + "/" + kVariants[1] + "/results.journal";
  bool started = false;
  for (int i = 0; i < 6000 && !started; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    started = fs::exists(journal) && JournalLines(journal) >= 2;
  }
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(started) << "the sweep never reached its second variant: " << ReadWholeFile(dir_ + "/killed.log");
  ASSERT_TRUE(WIFSIGNALED(status)) << "the sweep ended before it was killed; the test did not interrupt it";
  EXPECT_FALSE(fs::exists(out + "/summary.csv"));

  const auto again = Sweep("killed", "--no-report");
  EXPECT_EQ(again.status, 1);
  EXPECT_NE(again.err.find("exists from an earlier sweep; pass --resume"), std::string::npos) << again.err;
  const auto resumed = Sweep("killed", "--no-report --resume");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(resumed.out.find("(24 flown now, 0 from the journals)"), std::string::npos) << resumed.out;
  testing::ExpectSameSweep(scenario_, dir_ + "/whole", out);
}

TEST_F(SweepCli, BadSweepSectionIsOneLineBeforeAnyFlight) {
  WriteFile(dir_ + "/bad.yaml", std::string(testing::kSmallCampaignYaml) +
                                    "sweep:\n  - {key: flight.trajectory.laps, values: [1, 2]}\n"
                                    "  - {key: error_model.noise.scale, values: [1, -2]}\n");
  const auto r = RunVodoe("sweep '" + dir_ + "/bad.yaml' --out '" + dir_ + "/bad'", dir_);
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(testing::CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(dir_ + "/bad.yaml:21:48: sweep[1].values[1]: the variant laps-1_scale--2 is not a valid scenario: "
                       "error_model.noise.scale: expected a factor greater than 0"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir_ + "/bad"));
  const auto none = RunVodoe("sweep --out '" + dir_ + "/none'", dir_);
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("give the scenario file"), std::string::npos) << none.err;
  const auto no_sweep = RunVodoe("sweep embedded:thesis --list", dir_);
  EXPECT_EQ(no_sweep.status, 1);
  EXPECT_NE(no_sweep.err.find("the scenario has no 'sweep:' section"), std::string::npos) << no_sweep.err;
}

TEST_F(SweepCli, SweepBeyondTheLimitsIsRefusedBeforeAnyDirectory) {
  // 24 flights in the four variants of one campaign against a limit of 10 (issue 14's checks).
  WriteFile(dir_ + "/limited.yaml", testing::SmallSweepYaml() + "limits: {max_flights: 10}\n");
  const auto r = RunVodoe("sweep '" + dir_ + "/limited.yaml' --out '" + dir_ + "/limited' --no-report", dir_);
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(testing::CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("The run would fly 24 flights"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("beyond the limit of 10"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ + "/limited"));
}

TEST_F(SweepCli, AVariantLockedByAnotherProcessIsRefusedNamingIt) {
  const std::string variant = dir_ + "/locked/" + kVariants[2];
  fs::create_directories(variant);
  const results::RunDirectoryLock held = results::RunDirectoryLock::Acquire(variant, "results", "vodoe run");
  const auto r = Sweep("locked", "--no-report");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(testing::CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("is in use by process " + std::to_string(::getpid()) + " (vodoe run)"), std::string::npos) << r.err;
  for (const char* v : kVariants) EXPECT_FALSE(fs::exists(dir_ + "/locked/" + v + "/results.journal")) << v;
}

}  // namespace
}  // namespace vodoe
