// Every bad input of issue 14, end to end through the `vodoe` executable: each must give a
// non-zero exit, exactly one line on standard error naming the file, line, column and key (or
// the option) and what was expected, and leave earlier files untouched and no state behind that
// would block the corrected command. Covered: duplicate YAML keys at any depth (scenario and
// manifest), non-finite factor levels, non-UTF-8 bytes, negative or overflowing numeric options,
// absurd run sizes (design.replicates, --replicates, --max-memory, --max-disk), an error-model
// check that fails before the output directory exists, NaN factor levels and constant or
// out-of-range responses in `anova` / `regress`, a run directory locked by another process (and
// a stale lock that must not block), merge's 1-based missing-shard message, and a full disk
// during `vodoe run`, `--resume` and `vodoe merge` (a 2 MB tmpfs) without a crash.
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_test_support.h"
#include "doe/small_campaign.h"
#include "results/run_directory_lock.h"

namespace vodoe {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;
using testing::CountLines;
using testing::ReadWholeFile;
using testing::RunVodoe;
using testing::WriteFile;

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::ScratchDir(std::string("bad_input_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  std::string Path(const std::string& name) const { return dir_ + "/" + name; }
  std::string Quoted(const std::string& name) const { return "'" + Path(name) + "'"; }
  CliResult Vodoe(const std::string& args) const { return RunVodoe(args, dir_); }

  // The command failed with `status`, one line on stderr holding every piece of `parts`.
  static void ExpectOneLine(const CliResult& r, int status, const std::vector<std::string>& parts) {
    EXPECT_EQ(r.status, status) << r.err;
    EXPECT_EQ(CountLines(r.err), 1) << r.err;
    for (const std::string& p : parts) EXPECT_NE(r.err.find(p), std::string::npos) << "missing '" << p << "' in: " << r.err;
  }
  std::string dir_;
};

// ---- YAML: duplicate keys, non-finite levels, non-UTF-8 bytes ----------------------------------

TEST_F(BadInput, DuplicateTopLevelKeyNamesBothLines) {
  WriteFile(Path("s.yaml"), "seed: 1\nfactors:\n  - {name: a, levels: [1, 2]}\nseed: 99\n");
  ExpectOneLine(Vodoe("design " + Quoted("s.yaml")), 1,
                {Path("s.yaml") + ":4:1: ", "the key 'seed' is given twice (first on line 1, again on line 4)"});
}

TEST_F(BadInput, DuplicateNestedKeyNamesItsPathAndBothLines) {
  WriteFile(Path("s.yaml"), "factors:\n  - {name: a, levels: [1, 2]}\ndesign:\n  replicates: 2\n  type: full\n  replicates: 3\n");
  ExpectOneLine(Vodoe("design " + Quoted("s.yaml")), 1,
                {":6:3: design: the key 'replicates' is given twice (first on line 4, again on line 6)"});
}

TEST_F(BadInput, DuplicateKeyInsideAListItemIsAnError) {
  WriteFile(Path("s.yaml"), "factors:\n  - {name: a, levels: [1, 2], name: b}\n");
  ExpectOneLine(Vodoe("design " + Quoted("s.yaml")), 1, {":2:31: factors[0]: the key 'name' is given twice (first on line 2, again on line 2)"});
}

TEST_F(BadInput, DuplicateKeyInAManifestIsAnErrorAndCreatesNothing) {
  WriteFile(Path("m.yaml"),
            "factors:\n  - {name: a, levels: [1, 2]}\nflights:\n"
            "  - {name: f1, vo: a.txt, mocap: b.txt, levels: {a: 1}}\n"
            "  - {name: f2, vo: a.txt, mocap: b.txt, levels: {a: 2, a: 1}}\n");
  ExpectOneLine(Vodoe("analyze " + Quoted("m.yaml") + " --out " + Quoted("out")), 1,
                {":5:56: flights[1].levels: the key 'a' is given twice (first on line 5, again on line 5)"});
  EXPECT_FALSE(fs::exists(Path("out")));
}

TEST_F(BadInput, SecondYamlDocumentIsAnError) {
  WriteFile(Path("s.yaml"), "factors:\n  - {name: a, levels: [1, 2]}\n---\nseed: 3\n");
  ExpectOneLine(Vodoe("design " + Quoted("s.yaml")), 1, {":3:", "a second YAML document"});
}

TEST_F(BadInput, NanFactorLevelIsRefusedWithOrWithoutAUnit) {
  WriteFile(Path("s.yaml"), "factors:\n  - {name: h, levels: [1, .nan]}\n");
  ExpectOneLine(Vodoe("design " + Quoted("s.yaml")), 1,
                {":2:23: factors[0].levels: the level '.nan' of factor 'h' is not a finite number"});
  WriteFile(Path("u.yaml"), "factors:\n  - {name: h, unit: m, levels: [.inf, 2]}\n");
  ExpectOneLine(Vodoe("design " + Quoted("u.yaml")), 1, {"factors[0].levels: the level '.inf' of factor 'h' is not a finite"});
}

TEST_F(BadInput, NonUtf8ByteInAScenarioNameIsRefusedWithItsPlace) {
  WriteFile(Path("s.yaml"), "name: caf\xe9\nfactors:\n  - {name: a, levels: [1, 2]}\n");
  ExpectOneLine(Vodoe("run " + Quoted("s.yaml") + " --out " + Quoted("out")), 1,
                {Path("s.yaml") + ":1:10: the byte 0xE9 is not UTF-8 text"});
  EXPECT_FALSE(fs::exists(Path("out")));
  // Also inside a quoted string and as an overlong form of '/'.
  WriteFile(Path("q.yaml"), "description: \"a \xc0\xaf b\"\nfactors:\n  - {name: a, levels: [1, 2]}\n");
  ExpectOneLine(Vodoe("design " + Quoted("q.yaml")), 1, {":1:17: the byte 0xC0 is not UTF-8"});
}

// ---- numeric options ---------------------------------------------------------------------------

TEST_F(BadInput, NegativeSeedIsAUsageErrorNotAWrappedNumber) {
  ExpectOneLine(Vodoe("run --seed -1 --out " + Quoted("out")), 2,
                {"--seed must be a whole number from 0 to 18446744073709551615, not '-1'"});
  EXPECT_FALSE(fs::exists(Path("out")));
}

TEST_F(BadInput, OverflowingAndNonFiniteOptionsAreUsageErrors) {
  ExpectOneLine(Vodoe("run --replicates 99999999999 --out " + Quoted("out")), 2,
                {"--replicates must be a whole number from -2147483648 to 2147483647, not '99999999999'"});
  ExpectOneLine(Vodoe("run --seed 18446744073709551616 --out " + Quoted("out")), 2, {"--seed must be a whole number"});
  ExpectOneLine(Vodoe("run --threads 100000 --out " + Quoted("out")), 2, {"--threads must be 0 (all cores) to 1024"});
  ExpectOneLine(Vodoe("simulate --run 1 --threads -3"), 2, {"--threads must be 0 (all cores) to 1024, not -3"});
  WriteFile(Path("d.csv"), "y\n1\n2\n3\n");
  ExpectOneLine(Vodoe("allan --csv " + Quoted("d.csv") + " --column y --rate nan"), 2, {"--rate must be a finite number, not 'nan'"});
  EXPECT_FALSE(fs::exists(Path("out")));
}

// ---- absurd sizes, refused before anything is created -------------------------------------------

TEST_F(BadInput, BillionDesignReplicatesAreRefusedAtOnce) {
  WriteFile(Path("s.yaml"), "factors:\n  - {name: a, levels: [1, 2]}\ndesign:\n  replicates: 1000000000\n");
  ExpectOneLine(Vodoe("run " + Quoted("s.yaml") + " --out " + Quoted("out")), 1,
                {":4:15: design.replicates: 1000000000 replicates of 2 runs make 2e+09 runs; a run sheet holds at most "
                 "1000000 runs"});
  EXPECT_FALSE(fs::exists(Path("out")));
  ExpectOneLine(Vodoe("design " + Quoted("s.yaml")), 1, {"design.replicates"});
}

TEST_F(BadInput, BillionCampaignsAreRefusedAtOnceLeavingNothing) {
  ExpectOneLine(Vodoe("run --replicates 1000000000 --out " + Quoted("out")), 1,
                {"The run would fly 16000000000 flights (1000000000 campaigns x 16 runs in this shard), beyond the limit "
                 "of 1000000 (limits.max_flights in the scenario, or --max-flights)"});
  EXPECT_FALSE(fs::exists(Path("out")));
}

TEST_F(BadInput, BillionSimulatedReplicatesAreRefusedBeforeTheFirstFlight) {
  // vodoe simulate keeps every record in memory until it writes: refused by count, then by memory.
  ExpectOneLine(Vodoe("simulate --run 1 --replicates 1000000000 --out " + Quoted("f.h5")), 1,
                {"--replicates 1000000000 is beyond the limit of 1000000 flights (limits.max_flights in the scenario, "
                 "or --max-flights)"});
  ExpectOneLine(Vodoe("simulate --run 1 --replicates 3000 --max-memory 100 --out " + Quoted("f.h5")), 1,
                {"--replicates 3000 keeps every flight in memory until the output is written", "beyond the limit of 100 MB"});
  EXPECT_FALSE(fs::exists(Path("f.h5")));
}

TEST_F(BadInput, MemoryAndDiskEstimatesBeyondTheirLimitsAreRefused) {
  WriteFile(Path("small.yaml"), testing::kSmallCampaignYaml);
  ExpectOneLine(Vodoe("run " + Quoted("small.yaml") + " --replicates 1000 --max-memory 100 --out " + Quoted("out")), 1,
                {"The run of 4000 flights (1000 campaigns x 4 runs) needs an estimated", "of memory, beyond the limit of 100 MB"});
  ExpectOneLine(Vodoe("run " + Quoted("small.yaml") + " --replicates 1000 --max-disk 10 --out " + Quoted("out")), 1,
                {"needs an estimated 76 MB of disk in '" + Path("out") + "', beyond the limit of 10 MB"});
  // The scenario's limits section sets the same limit.
  WriteFile(Path("limited.yaml"), std::string(testing::kSmallCampaignYaml) + "limits: {max_flights: 7}\n");
  ExpectOneLine(Vodoe("run " + Quoted("limited.yaml") + " --replicates 2 --out " + Quoted("out")), 1,
                {"The run would fly 8 flights", "beyond the limit of 7"});
  EXPECT_FALSE(fs::exists(Path("out")));
}

// An error-model check that fails must come before the output directory and journal exist, so
// that the corrected command runs instead of failing on "exists from an earlier run".
TEST_F(BadInput, ErrorModelCheckFailsBeforeTheJournalExists) {
  std::string yaml = testing::kSmallCampaignYaml;
  const std::string last_cell = "      - {design_point: 3,";
  WriteFile(Path("bad.yaml"), yaml.substr(0, yaml.find(last_cell)));
  ExpectOneLine(Vodoe("run " + Quoted("bad.yaml") + " --out " + Quoted("out") + " --no-report"), 1,
                {Path("bad.yaml") + ":14:5: error_model.noise.cells gives no coefficients for design point 3 of run 4"});
  EXPECT_FALSE(fs::exists(Path("out")));
  WriteFile(Path("good.yaml"), yaml);
  const CliResult fixed = Vodoe("run " + Quoted("good.yaml") + " --out " + Quoted("out") + " --no-report");
  EXPECT_EQ(fixed.status, 0) << fixed.err;
}

// ---- CSV inputs of anova and regress -----------------------------------------------------------

TEST_F(BadInput, NanInAnAnovaFactorColumnIsRefusedNamingColumnAndLine) {
  WriteFile(Path("d.csv"), "a,b,y\n1,1,3.1\n1,2,2.9\nnan,1,4.2\n2,2,4.0\n1,1,3.0\n2,1,4.1\n");
  ExpectOneLine(Vodoe("anova --csv " + Quoted("d.csv") + " --response y --factors a,b"), 1,
                {Path("d.csv") + ":4: factor 'a' is 'nan' in data row 3, not a level"});
}

TEST_F(BadInput, ConstantResponseIsRefusedByAnovaAndRegress) {
  WriteFile(Path("d.csv"), "a,y\n1,5\n1,5\n2,5\n2,5\n");
  ExpectOneLine(Vodoe("regress --csv " + Quoted("d.csv") + " --response y --terms a"), 1,
                {"the response 'y' is constant (5 in all 4 rows)"});
  ExpectOneLine(Vodoe("anova --csv " + Quoted("d.csv") + " --response y --factors a"), 1, {"the response 'y' is constant"});
  // One group of --by constant, the other not.
  WriteFile(Path("g.csv"), "a,g,y\n1,u,5\n2,u,5\n1,v,1\n2,v,3\n");
  ExpectOneLine(Vodoe("regress --csv " + Quoted("g.csv") + " --response y --terms a --by g"), 1,
                {"the response 'y' for g = u is constant"});
}

TEST_F(BadInput, HugeValuesAreRefusedNamingTheColumn) {
  WriteFile(Path("d.csv"), "a,y\n1,1e308\n2,-1e308\n3,1e308\n4,2\n");
  ExpectOneLine(Vodoe("regress --csv " + Quoted("d.csv") + " --response y --terms a"), 1,
                {Path("d.csv") + ":2: column 'y' is 1e+308 in data row 1, beyond ±1e150"});
  WriteFile(Path("x.csv"), "a,y\n1e200,1\n2,2\n3,4\n4,2\n");
  ExpectOneLine(Vodoe("regress --csv " + Quoted("x.csv") + " --response y --terms a"), 1, {"column 'a' is 1e+200"});
  ExpectOneLine(Vodoe("anova --csv " + Quoted("d.csv") + " --response y --factors a"), 1, {"column 'y' is 1e+308"});
}

// ---- the lock on the output ---------------------------------------------------------------------

TEST_F(BadInput, ARunIntoALockedDirectoryIsRefusedNamingTheHolder) {
  WriteFile(Path("small.yaml"), testing::kSmallCampaignYaml);
  fs::create_directories(Path("out"));
  {
    const results::RunDirectoryLock held = results::RunDirectoryLock::Acquire(Path("out"), "results", "vodoe run");
    ExpectOneLine(Vodoe("run " + Quoted("small.yaml") + " --out " + Quoted("out") + " --no-report"), 1,
                  {"'" + Path("out") + "' is in use by process " + std::to_string(::getpid()) + " (vodoe run)"});
    EXPECT_FALSE(fs::exists(Path("out/results.journal")));
    ExpectOneLine(Vodoe("run " + Quoted("small.yaml") + " --out " + Quoted("out") + " --resume"), 1,
                  {"There is no journal"});
  }
  // The lock file is left behind, with a PID that has let go: it must not block.
  ASSERT_TRUE(fs::exists(Path("out/results.lock")));
  const CliResult r = Vodoe("run " + Quoted("small.yaml") + " --out " + Quoted("out") + " --no-report");
  EXPECT_EQ(r.status, 0) << r.err;
  // A shard locks its own files: shards of one run share the directory.
  const results::RunDirectoryLock other = results::RunDirectoryLock::Acquire(Path("out"), "results.shard-2-of-2", "x");
  const CliResult shard = Vodoe("run " + Quoted("small.yaml") + " --out " + Quoted("out") + " --shard 1/2");
  EXPECT_EQ(shard.status, 0) << shard.err;
  // A merge into a results file that a run is writing is refused.
  const results::RunDirectoryLock run = results::RunDirectoryLock::Acquire(Path("out"), "merged", "vodoe run");
  ExpectOneLine(Vodoe("merge " + Quoted("out/results.h5") + " --out " + Quoted("out/merged.h5") + " --no-report"), 1,
                {"is in use by process " + std::to_string(::getpid()) + " (vodoe run)"});
  EXPECT_FALSE(fs::exists(Path("out/merged.h5")));
}

TEST_F(BadInput, MissingShardIsNamedOneBased) {
  WriteFile(Path("small.yaml"), testing::kSmallCampaignYaml);
  const CliResult shard = Vodoe("run " + Quoted("small.yaml") + " --out " + Quoted("out") + " --shard 1/2");
  ASSERT_EQ(shard.status, 0) << shard.err;
  ExpectOneLine(Vodoe("merge " + Quoted("out/results.shard-1-of-2.h5") + " --out " + Quoted("merged.h5")), 1,
                {"2 of 4 flights are missing: (campaign 0, run 2) of shard 2/2"});
  EXPECT_FALSE(fs::exists(Path("merged.h5")));
}

// ---- a full disk --------------------------------------------------------------------------------

// A 2 MB tmpfs at DIR/disk for the test's lifetime; empty when it cannot be mounted (not root,
// no CAP_SYS_ADMIN), and the test is skipped with the reason.
class FullDisk : public BadInput {
 protected:
  void SetUp() override {
    BadInput::SetUp();
    disk_ = Path("disk");
    fs::create_directories(disk_);
    if (::mount("tmpfs", disk_.c_str(), "tmpfs", 0, "size=2m") != 0) {
      reason_ = std::string("cannot mount a 2 MB tmpfs (") + std::strerror(errno) + "); run as root to test a full disk";
      disk_.clear();
    }
  }
  void TearDown() override {
    if (!disk_.empty()) ::umount2(disk_.c_str(), MNT_DETACH);
  }
  // Fills the tmpfs up to `leave` bytes.
  void Fill(std::size_t leave) const {
    const fs::space_info s = fs::space(disk_);
    std::ofstream f(disk_ + "/filler", std::ios::binary);
    const std::string block(4096, 'x');
    for (std::size_t n = 0; n + leave + block.size() < s.available; n += block.size()) f << block;
  }
  std::string disk_, reason_;
};

TEST_F(FullDisk, RunResumeAndMergeReportTheFullDiskWithoutACrash) {
  if (disk_.empty()) GTEST_SKIP() << reason_;
  WriteFile(Path("small.yaml"), testing::kSmallCampaignYaml);
  // The journal (~6 kB a flight) fits, the results file does not.
  Fill(40 * 1024);
  const std::string run = "run " + Quoted("small.yaml") + " --out '" + disk_ + "/out' --no-report --max-disk 1000";
  const CliResult first = Vodoe(run);
  ExpectOneLine(first, 1, {"results.h5.partial' failed (No space left on device)"});
  ASSERT_TRUE(fs::exists(disk_ + "/out/results.journal"));
  const std::string journal = ReadWholeFile(disk_ + "/out/results.journal");
  EXPECT_EQ(CountLines(journal), 5);  // header + 4 flights: nothing lost
  EXPECT_FALSE(fs::exists(disk_ + "/out/results.h5.partial"));
  const CliResult resumed = Vodoe(run + " --resume");
  ExpectOneLine(resumed, 1, {"(No space left on device)"});
  EXPECT_EQ(ReadWholeFile(disk_ + "/out/results.journal"), journal);
  EXPECT_FALSE(fs::exists(disk_ + "/out/results.h5.partial"));
  // With room again the same resume completes.
  fs::remove(disk_ + "/filler");
  const CliResult done = Vodoe(run + " --resume");
  EXPECT_EQ(done.status, 0) << done.err;

  // A merge into the full disk.
  const CliResult whole = Vodoe("run " + Quoted("small.yaml") + " --out " + Quoted("whole") + " --no-report");
  ASSERT_EQ(whole.status, 0) << whole.err;
  Fill(8 * 1024);
  const CliResult merge = Vodoe("merge " + Quoted("whole/results.h5") + " --out '" + disk_ + "/merged.h5' --no-report");
  ExpectOneLine(merge, 1, {"merged.h5"});
  EXPECT_FALSE(fs::exists(disk_ + "/merged.h5"));
  EXPECT_FALSE(fs::exists(disk_ + "/merged.h5.partial"));
}

}  // namespace
}  // namespace vodoe
