// The sweep on a real Slurm cluster: scripts/slurm/start-cluster.sh starts a one-node cluster on
// this machine (its own munged, slurmctld and slurmd on free ports), the small sweep
// (tests/doe/small_sweep.h) is submitted as a 4-task job array of scripts/slurm/sweep.sbatch with
// `sbatch --wait`, then its merge as a job depending on the array, and the merged results must
// equal a one-process `vodoe sweep` bit for bit. When the daemons cannot start here the test
// fails with the script's one-line reason: it is never skipped.
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "cli/cli_test_support.h"
#include "cli/sweep_test_support.h"
#include "doe/small_sweep.h"

namespace vodoe {
namespace {

namespace fs = std::filesystem;
using testing::ReadWholeFile;
using testing::WriteFile;

// Runs a shell command, its output in `log`; the exit status.
int Shell(const std::string& command, const std::string& log) {
  const int raw = std::system(("(" + command + ") >'" + log + "' 2>&1").c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

std::string FirstLine(const std::string& text) { return text.substr(0, text.find('\n')); }

std::string Trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

// Every job's output, for a failure message.
std::string JobLogs(const std::string& dir) {
  std::string all;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().filename().string().rfind("slurm-", 0) == 0) {
      all += "--- " + entry.path().filename().string() + "\n" + ReadWholeFile(entry.path().string());
    }
  }
  return all;
}

class SlurmCluster {
 public:
  // Starts the cluster; `error` is the script's one line when it could not.
  SlurmCluster(const std::string& scratch, std::string& error) {
    const std::string script = std::string(VODOE_SOURCE_DIR) + "/scripts/slurm/start-cluster.sh";
    const int status = Shell("bash '" + script + "' 2>'" + scratch + "/start.err'", scratch + "/start.out");
    state_ = Trim(ReadWholeFile(scratch + "/start.out"));
    if (status != 0) {
      const std::string why = FirstLine(ReadWholeFile(scratch + "/start.err"));
      error = why.empty() ? "start-cluster.sh exited with status " + std::to_string(status) : why;
    }
  }
  ~SlurmCluster() {
    if (state_.empty() || state_.find("/vodoe-slurm.") == std::string::npos) return;
    const std::string script = std::string(VODOE_SOURCE_DIR) + "/scripts/slurm/stop-cluster.sh";
    std::system(("bash '" + script + "' '" + state_ + "' >/dev/null 2>&1; rm -rf '" + state_ + "'").c_str());
  }
  std::string Env() const { return "SLURM_CONF='" + state_ + "/slurm.conf' VODOE='" + VODOE_BINARY + "' "; }

 private:
  std::string state_;
};

TEST(SlurmSweep, FourTaskArrayOnALocalClusterMergesToTheOneProcessSweep) {
  const std::string dir = testing::ScratchDir("slurm_sweep");
  const std::string scenario = dir + "/small_sweep.yaml";
  WriteFile(scenario, testing::SmallSweepYaml());
  std::string error;
  const SlurmCluster cluster(dir, error);
  ASSERT_TRUE(error.empty()) << "the one-node Slurm cluster did not start: " << error;

  const std::string sbatch = std::string(VODOE_SOURCE_DIR) + "/scripts/slurm/sweep.sbatch";
  const std::string args = "'" + sbatch + "' '" + scenario + "' '" + dir + "/cluster' --no-report";
  const std::string output = "-o '" + dir + "/slurm-%A_%a.out'";
  const int array = Shell(cluster.Env() + "timeout 300 sbatch --wait --parsable --array=1-4 " + output + " " + args,
                          dir + "/array.log");
  const std::string array_log = ReadWholeFile(dir + "/array.log");
  ASSERT_EQ(array, 0) << "sbatch --wait of the array failed: " << array_log << JobLogs(dir);
  const std::string job = Trim(FirstLine(array_log));
  ASSERT_FALSE(job.empty());
  for (int task = 1; task <= 4; ++task) {
    EXPECT_TRUE(fs::exists(dir + "/cluster/laps-1_replicates-1/results.shard-" + std::to_string(task) + "-of-4.h5"))
        << "task " << task << JobLogs(dir);
  }
  const int merge = Shell(cluster.Env() + "timeout 300 sbatch --wait --dependency=afterok:" + job + " -o '" + dir +
                              "/slurm-merge-%j.out' " + args,
                          dir + "/merge.log");
  ASSERT_EQ(merge, 0) << "the merge job failed: " << ReadWholeFile(dir + "/merge.log") << JobLogs(dir);

  const auto whole = testing::RunVodoe("sweep '" + scenario + "' --out '" + dir + "/whole' --no-report", dir);
  ASSERT_EQ(whole.status, 0) << whole.err;
  testing::ExpectSameSweep(scenario, dir + "/whole", dir + "/cluster");
}

}  // namespace
}  // namespace vodoe
