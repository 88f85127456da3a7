// kill -9 at random points of `vodoe run`, of `vodoe run --resume` and of `vodoe merge`: after
// each kill the same command (with --resume for a run) is repeated until it succeeds, and the
// results must be identical, flight for flight and bit for bit, to those of an uninterrupted
// run; no `.partial` file may be left once the command has succeeded, and none may make a later
// command fail. The kill times are drawn uniformly over the uninterrupted command's duration
// (from a fixed seed), so the trials land in the flights, in the journal writes and in the
// final HDF5 write. VODOE_TEST_QUICK=1 runs one trial of each kind.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "cli_test_support.h"
#include "doe/small_campaign.h"
#include "results/campaign_store.h"
#include "results/flight_journal.h"

namespace vodoe {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

bool Quick() { return std::getenv("VODOE_TEST_QUICK") != nullptr; }

// Starts `vodoe args…` with its output discarded; returns the PID.
pid_t Start(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(VODOE_BINARY));
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    ::execv(VODOE_BINARY, argv.data());
    ::_exit(127);
  }
  return pid;
}

// Runs to the end; the exit status, or -1 for a signal.
int Wait(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Starts the command and kills it with SIGKILL after `delay`; true when it was killed (false
// when it had ended before, with status 0).
bool KillAfter(const std::vector<std::string>& args, std::chrono::duration<double> delay) {
  const pid_t pid = Start(args);
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(delay);
  while (Clock::now() < deadline) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the command failed before the kill";
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ::kill(pid, SIGKILL);
  Wait(pid);
  return true;
}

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

void ExpectSame(const doe::CampaignResults& want, const std::string& path) {
  const doe::CampaignResults got = results::ReadCampaignHdf5(path);
  EXPECT_EQ(FlightLines(got), FlightLines(want)) << path;
  const std::vector<double> a = PValues(got), b = PValues(want);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::isnan(b[i])) {
      EXPECT_TRUE(std::isnan(a[i]));
    } else {
      EXPECT_EQ(a[i], b[i]) << "p value " << i << " of " << path;
    }
  }
}

std::vector<std::string> Partials(const std::string& dir) {
  std::vector<std::string> found;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.path().extension() == ".partial") found.push_back(e.path().string());
  }
  return found;
}

class KillResume : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::ScratchDir(std::string("kill_resume_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    scenario_ = dir_ + "/small.yaml";
    testing::WriteFile(scenario_, testing::kSmallCampaignYaml);
  }
  std::vector<std::string> RunArgs(const std::string& out) const {
    return {"run", scenario_, "--out", out, "--replicates", "2", "--threads", "1", "--no-report"};
  }
  // The uninterrupted run into DIR/reference and how long it took.
  void Reference() {
    const auto start = Clock::now();
    ASSERT_EQ(Wait(Start(RunArgs(dir_ + "/reference"))), 0);
    duration_ = Clock::now() - start;
    reference_ = results::ReadCampaignHdf5(dir_ + "/reference/results.h5");
  }
  std::string dir_, scenario_;
  std::chrono::duration<double> duration_{};
  doe::CampaignResults reference_;
  std::mt19937_64 rng_{20261218};
};

TEST_F(KillResume, RunAndResumeKilledAtRandomPointsEndAsTheUninterruptedRun) {
  Reference();
  const int trials = Quick() ? 1 : 4;
  std::uniform_real_distribution<double> when(0.05, 0.95);
  int kills = 0;
  for (int t = 0; t < trials; ++t) {
    const std::string out = dir_ + "/trial" + std::to_string(t);
    const std::vector<std::string> run = RunArgs(out);
    std::vector<std::string> resume = run;
    resume.push_back("--resume");
    const bool killed = KillAfter(run, when(rng_) * duration_);
    kills += killed;
    if (killed && fs::exists(out + "/results.journal")) {
      kills += KillAfter(resume, when(rng_) * duration_ * 0.5);  // a killed resume, too
    }
    // To the end: a resume, or the run again when it was killed before its journal existed.
    ASSERT_EQ(Wait(Start(fs::exists(out + "/results.journal") ? resume : run)), 0) << "trial " << t;
    ExpectSame(reference_, out + "/results.h5");
    EXPECT_TRUE(Partials(out).empty()) << "trial " << t;
  }
  EXPECT_GT(kills, 0) << "no trial was killed: the commands ended before the kill times";
}

TEST_F(KillResume, MergeKilledAtRandomPointsEndsAsTheUninterruptedMerge) {
  Reference();
  for (const char* shard : {"1/2", "2/2"}) {
    std::vector<std::string> args = RunArgs(dir_ + "/shards");
    args.push_back("--shard");
    args.push_back(shard);
    ASSERT_EQ(Wait(Start(args)), 0) << shard;
  }
  const std::vector<std::string> shards = {dir_ + "/shards/results.shard-1-of-2.h5", dir_ + "/shards/results.shard-2-of-2.h5"};
  const auto merge = [&](const std::string& out) {
    return std::vector<std::string>{"merge", shards[0], shards[1], "--out", out, "--no-report"};
  };
  const auto start = Clock::now();
  ASSERT_EQ(Wait(Start(merge(dir_ + "/merged.h5"))), 0);
  const std::chrono::duration<double> merge_duration = Clock::now() - start;
  ExpectSame(reference_, dir_ + "/merged.h5");

  const int trials = Quick() ? 1 : 4;
  std::uniform_real_distribution<double> when(0.05, 0.95);
  int kills = 0;
  for (int t = 0; t < trials; ++t) {
    const std::string out = dir_ + "/trial" + std::to_string(t) + "/merged.h5";
    kills += KillAfter(merge(out), when(rng_) * merge_duration);
    ASSERT_EQ(Wait(Start(merge(out))), 0) << "trial " << t;
    ExpectSame(reference_, out);
    EXPECT_TRUE(Partials(dir_ + "/trial" + std::to_string(t)).empty()) << "trial " << t;
  }
  EXPECT_GT(kills, 0) << "no merge was killed: the merges ended before the kill times";
}

}  // namespace
}  // namespace vodoe
