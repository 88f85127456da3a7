// Every bad input of issue 14, end to end through the `vodoe` executable: each must give a
// non-zero exit, exactly one line on standard error naming the file, line, column and key (or
// the option) and what was expected, and leave earlier files untouched and no state behind that
// would block the corrected command. Covered: duplicate YAML keys at any depth (scenario and
// manifest), non-finite factor levels, non-UTF-8 bytes, negative or overflowing numeric options,
// absurd run sizes (design.replicates, --replicates, --max-memory, --max-disk), an error-model
// check that fails before the output directory exists, NaN factor levels and constant or
// out-of-range responses in `anova` / `regress`, a run directory locked by another process (and
// a stale lock that must not block), merge's 1-based missing-shard message, and a full disk
// during `vodoe run`, `--resume` and `vodoe merge` (a 2 MB tmpfs) without a crash. And the wrong
// behaviours of issue 25: work bounded up front (flight duration × rates, study campaigns),
// number-like level words, an empty scenario path, exact fits, outputs that are inputs, a full
// standard output, scenario names as folders, planted links, a hung gnuplot, design CSV quoting,
// journal checksums, duplicate CSV header names, and failed writes that keep the earlier file.
// Round two of issue 25: dataset checksums (a flipped byte found by report, export and merge;
// files of the format before still read), planted links at simulate's and sweep's partial files,
// analyze outputs that are its inputs, the log readers' header and quaternion checks, sweep's
// limit options and its variants' own limits, and messages that named the wrong cause (a
// directory, CR-only line ends, a doubled BOM, deep nesting, NUL bytes, a component listed twice,
// more folds than runs, limits rounded to 0.1 MB).
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_test_support.h"
#include "doe/small_campaign.h"
#include "results/csv_table.h"
#include "results/journal_line.h"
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
  // `vodoe <args>` run in `cwd` with standard output going to `stdout_target` (e.g. /dev/full).
  CliResult VodoeIn(const std::string& cwd, const std::string& args, const std::string& stdout_target = "") const {
    const std::string err = dir_ + "/in.err", out = stdout_target.empty() ? dir_ + "/in.out" : stdout_target;
    const std::string cmd = "cd '" + cwd + "' && '" + std::string(testing::VodoeBinary()) + "' " + args + " >'" + out +
                            "' 2>'" + err + "'";
    const int raw = std::system(cmd.c_str());
    CliResult r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    if (stdout_target.empty()) r.out = ReadWholeFile(out);
    r.err = ReadWholeFile(err);
    return r;
  }
  // A finished run of the small campaign in DIR/name (results.h5, journal, no report).
  void SmallRun(const std::string& name) const {
    WriteFile(Path("small.yaml"), testing::kSmallCampaignYaml);
    const CliResult r = Vodoe("run " + Quoted("small.yaml") + " --out " + Quoted(name) + " --no-report");
    ASSERT_EQ(r.status, 0) << r.err;
  }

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

// ---- issue 25 (round two): messages that named the wrong cause --------------------------------------

// A directory was "must be a YAML mapping"; CR-only line ends "malformed YAML: illegal map value";
// a doubled byte-order mark "unknown key '\ufefffactors'"; deep nesting "bad file"; a NUL byte
// cut the text silently. Each is now named, with its place.
TEST_F(BadInput, ScenarioTextProblemsAreNamedForWhatTheyAre) {
  fs::create_directories(Path("adir"));
  ExpectOneLine(Vodoe("design " + Quoted("adir")), 1, {"'" + Path("adir") + "' is a directory, not a scenario file"});
  ExpectOneLine(Vodoe("analyze " + Quoted("adir") + " --out " + Quoted("out")), 1,
                {"'" + Path("adir") + "' is a directory, not a manifest file"});
  WriteFile(Path("cr.yaml"), "factors:\r  - {name: h, levels: [1, 2]}\r");
  ExpectOneLine(Vodoe("design " + Quoted("cr.yaml")), 1,
                {Path("cr.yaml") + ":1:9: a carriage return without a line feed (classic Mac line ends)"});
  WriteFile(Path("crlf.yaml"), "factors:\r\n  - {name: h, levels: [1, 2]}\r\n");
  EXPECT_EQ(Vodoe("design " + Quoted("crlf.yaml")).status, 0);
  WriteFile(Path("bom.yaml"), "\xEF\xBB\xBF\xEF\xBB\xBF" "factors:\n  - {name: h, levels: [1, 2]}\n");
  ExpectOneLine(Vodoe("design " + Quoted("bom.yaml")), 1,
                {Path("bom.yaml") + ":1:1: the file starts with two UTF-8 byte-order marks; remove the second"});
  WriteFile(Path("deep.yaml"), "factors:\n  - {name: h, levels: [1, 2]}\nx: " + std::string(100, '[') + std::string(100, ']') + "\n");
  ExpectOneLine(Vodoe("design " + Quoted("deep.yaml")), 1,
                {Path("deep.yaml") + ":3:68: lists or mappings nested more than 64 levels deep"});
  WriteFile(Path("nul.yaml"), std::string("factors:\n  - {name: h, levels: [1, 2]}\ndescription: \"a\0b\"\n", 58));
  ExpectOneLine(Vodoe("design " + Quoted("nul.yaml")), 1, {Path("nul.yaml") + ":3:16: a NUL byte; a YAML file is text"});
  // An error-model component listed twice was de-duplicated silently.
  std::string twice = testing::kSmallCampaignYaml;
  twice.replace(twice.find("error_model:\n"), 13, "error_model:\n  components: [noise, noise]\n");
  WriteFile(Path("twice.yaml"), twice);
  ExpectOneLine(Vodoe("run " + Quoted("twice.yaml") + " --out " + Quoted("out")), 1,
                {"error_model.components: the component 'noise' is listed twice (items 1 and 2)"});
  EXPECT_FALSE(fs::exists(Path("out")));
}

// ---- issue 25: an empty scenario path ----------------------------------------------------------

// An empty word (a script's unset $SCENARIO) is not the default scenario: every command that
// takes a scenario refuses it as a usage error and creates nothing.
TEST_F(BadInput, EmptyScenarioPathIsRefusedByEveryCommandThatTakesOne) {
  WriteFile(Path("keep.txt"), "earlier\n");
  for (const std::string command : {"run", "design", "simulate --run 1", "power", "plan", "sweep"}) {
    const std::string out = command == "design" ? "" : " --out " + Quoted("out");
    ExpectOneLine(Vodoe(command + " ''" + out), 2,
                  {"the scenario path is empty (''); give a YAML file or embedded:NAME"});
    EXPECT_FALSE(fs::exists(Path("out"))) << command;
  }
  EXPECT_EQ(ReadWholeFile(Path("keep.txt")), "earlier\n");
  // Left out, the embedded thesis scenario is still the default.
  const CliResult d = Vodoe("design");
  EXPECT_EQ(d.status, 0) << d.err;
}

// ---- issue 25: level words that are numbers ----------------------------------------------------

// A level that reads as a number must be a finite one, whatever its spelling, and `vodoe run`
// must refuse it before anything exists (it used to fly light "NaN" as a qualitative level).
TEST_F(BadInput, NonFiniteAndOutOfRangeLevelWordsAreRefusedInEverySpelling) {
  for (const std::string word : {"NaN", "nan", "inf", "-inf", "Infinity"}) {
    WriteFile(Path("s.yaml"), "factors:\n  - {name: light, levels: [100, " + word + "]}\n");
    ExpectOneLine(Vodoe("run " + Quoted("s.yaml") + " --out " + Quoted("out")), 1,
                  {Path("s.yaml") + ":2:27: factors[0].levels: the level '" + word +
                   "' of factor 'light' is not a finite number"});
    EXPECT_FALSE(fs::exists(Path("out"))) << word;
  }
  WriteFile(Path("big.yaml"), "factors:\n  - {name: light, levels: [100, 1e400]}\n");
  ExpectOneLine(Vodoe("design " + Quoted("big.yaml")), 1,
                {":2:27: factors[0].levels: the level '1e400' of factor 'light' reads as a number beyond the range of a "
                 "double"});
  // Quoted, such a word is a name.
  WriteFile(Path("q.yaml"), "factors:\n  - {name: light, levels: [\"low\", \"NaN\"]}\n");
  const CliResult quoted = Vodoe("design " + Quoted("q.yaml"));
  EXPECT_EQ(quoted.status, 0) << quoted.err;
}

TEST_F(BadInput, LevelsMixingNumbersAndNamesNeedAKind) {
  for (const std::string word : {"0o17", "0x1p3", "1_000"}) {
    WriteFile(Path("s.yaml"), "factors:\n  - {name: h, levels: [1, " + word + "]}\n");
    ExpectOneLine(Vodoe("design " + Quoted("s.yaml")), 1,
                  {":2:23: factors[0].levels: the level '" + word + "' of factor 'h' reads as a number in hex, octal or "
                   "binary or with digit separators"});
  }
  WriteFile(Path("m.yaml"), "factors:\n  - {name: h, levels: [1, low]}\n");
  ExpectOneLine(Vodoe("design " + Quoted("m.yaml")), 1,
                {":2:23: factors[0].levels: the levels of factor 'h' mix numbers (1) and names ('low'); set kind: "
                 "qualitative"});
  // Saying so makes them names; a quantitative kind still needs numbers.
  WriteFile(Path("k.yaml"), "factors:\n  - {name: h, kind: qualitative, levels: [1, low, 0x1F]}\n");
  const CliResult named = Vodoe("design " + Quoted("k.yaml") + " --format json");
  EXPECT_EQ(named.status, 0) << named.err;
  EXPECT_NE(named.out.find("0x1F"), std::string::npos) << named.out;
  WriteFile(Path("n.yaml"), "factors:\n  - {name: h, kind: quantitative, levels: [1, low]}\n");
  ExpectOneLine(Vodoe("design " + Quoted("n.yaml")), 1, {"a quantitative factor needs numeric levels"});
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

// Issue 25: an exact fit has no residual variance, so no standard errors, t or F; it is refused
// in one line instead of printing SE 0, t = inf and F ≈ 3e32 from round-off.
TEST_F(BadInput, ExactFitsAreRefusedByRegressAndAnova) {
  WriteFile(Path("line.csv"), "a,y\n1,5\n2,8\n3,11\n4,14\n5,17\n");
  ExpectOneLine(Vodoe("regress --csv " + Quoted("line.csv") + " --response y --terms a"), 1,
                {Path("line.csv") + ": residual variance is zero (exact fit): no tests"});
  // An additive two-factor response with round-off in its decimals.
  WriteFile(Path("add.csv"), "a,b,y\n1,1,0.3\n2,1,0.4\n1,2,1.0\n2,2,1.1\n1,1,0.3\n2,1,0.4\n1,2,1.0\n2,2,1.1\n");
  ExpectOneLine(Vodoe("anova --csv " + Quoted("add.csv") + " --response y --factors a,b"), 1,
                {Path("add.csv") + ": residual variance is zero (exact fit): no tests"});
  ExpectOneLine(Vodoe("anova --csv " + Quoted("add.csv") + " --response y --factors a,b --format json"), 1,
                {"residual variance is zero (exact fit)"});
  // One group of --by exact, the other not: the group is named.
  WriteFile(Path("g.csv"), "a,g,y\n1,u,5\n2,u,7\n3,u,9\n1,v,1\n2,v,3.5\n3,v,4\n");
  ExpectOneLine(Vodoe("regress --csv " + Quoted("g.csv") + " --response y --terms a --by g"), 1,
                {Path("g.csv") + " for g = u: residual variance is zero (exact fit)"});
  // Noise well above round-off still gives the tests.
  WriteFile(Path("noisy.csv"), "a,y\n1,5\n2,8.01\n3,11\n4,13.99\n5,17\n");
  const CliResult noisy = Vodoe("regress --csv " + Quoted("noisy.csv") + " --response y --terms a");
  EXPECT_EQ(noisy.status, 0) << noisy.err;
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
  // The holder removed its lock file on release; one left behind by a holder that died (kill -9),
  // with a PID that has let go, must not block.
  EXPECT_FALSE(fs::exists(Path("out/results.lock")));
  WriteFile(Path("out/results.lock"), "999999 vodoe run\n");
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

// ---- issue 25: work bounded up front -----------------------------------------------------------------

// The flight's duration times its rates, and the campaigns, are estimated for every command that
// flies, and refused in one line naming the key before anything exists on disk.
TEST_F(BadInput, FlightDurationAndRatesAreBoundedBeforeAnythingExists) {
  const std::string base = testing::kSmallCampaignYaml;
  auto with = [&](const std::string& from, const std::string& to) {
    std::string yaml = base;
    const std::size_t at = yaml.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return yaml.replace(at, from.size(), to);
  };
  WriteFile(Path("laps.yaml"), with("laps: 1,", "laps: 1e9,"));
  ExpectOneLine(Vodoe("run " + Quoted("laps.yaml") + " --out " + Quoted("out")), 1,
                {Path("laps.yaml") + ":9:16: flight.trajectory.laps: the flight of run 1 would last",
                 "(mostly from laps 1e+09 at TAV 0.4 rad/s), beyond the limit of 8.64e+04 s (limits.max_flight_seconds)"});
  ExpectOneLine(Vodoe("simulate " + Quoted("laps.yaml") + " --run 2 --out " + Quoted("f.h5")), 1,
                {"flight.trajectory.laps: the flight of run 2 would last"});
  ExpectOneLine(Vodoe("power " + Quoted("laps.yaml") + " --out " + Quoted("out")), 1, {"flight.trajectory.laps"});
  // A flight.cells entry's, or a search flight variant's, too-long flight is named where it is written.
  WriteFile(Path("cells.yaml"), with("ramp_time: 1.5}\n", "ramp_time: 1.5}\n  cells:\n    - {levels: {height: 2}, trajectory: {laps: 1e9}}\n"));
  ExpectOneLine(Vodoe("run " + Quoted("cells.yaml") + " --out " + Quoted("out")), 1,
                {Path("cells.yaml") + ":12:42: flight.cells[0].trajectory.laps: the flight of run 2 would last"});
  WriteFile(Path("variant.yaml"), base + "studies:\n  plan:\n    responses: [N_x]\n    search:\n      flight_variants:\n"
                                         "        - {name: long, cells: [{levels: {tav: 0.6}, trajectory: {laps: 1e9}}]}\n");
  ExpectOneLine(Vodoe("plan " + Quoted("variant.yaml") + " --search --out " + Quoted("out")), 1,
                {Path("variant.yaml") + ":24:66: studies.plan.search.flight_variants[0].cells[0].trajectory.laps: the flight "
                                        "of run 3 would last"});
  WriteFile(Path("hover.yaml"), with("hover_time: 0.5", "hover_time: 1e9"));
  ExpectOneLine(Vodoe("run " + Quoted("hover.yaml") + " --out " + Quoted("out")), 1,
                {":9:25: flight.trajectory.hover_time: the flight of run 1 would last"});
  WriteFile(Path("physics.yaml"), with("physics_rate: 250", "physics_rate: 1e9"));
  ExpectOneLine(Vodoe("run " + Quoted("physics.yaml") + " --out " + Quoted("out")), 1,
                {":8:17: flight.physics_rate: 1e+09 Hz is beyond the 100000 Hz that vodoe simulates"});
  WriteFile(Path("vo.yaml"), with("  physics_rate: 250\n", "  physics_rate: 250\n  vo: {rate: 1e9}\n"));
  ExpectOneLine(Vodoe("run " + Quoted("vo.yaml") + " --out " + Quoted("out")), 1, {":9:14: flight.vo.rate: 1e+09 Hz is beyond"});
  // Below the bound, the VO samples count in the memory estimate.
  WriteFile(Path("fast.yaml"), with("  physics_rate: 250\n", "  physics_rate: 90000\n  vo: {rate: 90000}\n"));
  ExpectOneLine(Vodoe("run " + Quoted("fast.yaml") + " --threads 1 --max-memory 500 --out " + Quoted("out")), 1,
                {"needs an estimated", "of memory, beyond the limit of 500 MB"});
  EXPECT_FALSE(fs::exists(Path("out")));
  EXPECT_FALSE(fs::exists(Path("f.h5")));
}

TEST_F(BadInput, StudiesAndSweepsOfABillionCampaignsAreRefusedAtOnce) {
  WriteFile(Path("small.yaml"), std::string(testing::kSmallCampaignYaml) +
                                    "sweep: {axes: [{key: design.replicates, values: [1, 2]}]}\n");
  ExpectOneLine(Vodoe("power " + Quoted("small.yaml") + " --campaigns 1000000000 --out " + Quoted("out")), 1,
                {"The study would fly 4e+10 flights (--campaigns 1000000000 (or studies.power.campaigns)",
                 "beyond the limit of 1000000 (limits.max_flights in the scenario)"});
  ExpectOneLine(Vodoe("plan " + Quoted("small.yaml") + " --campaigns 1000000000 --out " + Quoted("out")), 1,
                {"The study would fly", "(--campaigns 1000000000 (or studies.plan.campaigns) of every candidate)"});
  ExpectOneLine(Vodoe("sweep " + Quoted("small.yaml") + " --replicates 1000000000 --out " + Quoted("out")), 1,
                {"The run would fly 12000000000 flights"});
  EXPECT_FALSE(fs::exists(Path("out")));
}

// Round two: `vodoe sweep` takes the --max-flights / --max-memory / --max-disk its messages
// suggest, holds each variant to its own limits (a sweep axis may set them; they were ignored),
// and quotes a limit as given (a --max-disk of 0.01 printed as "0.1 MB").
TEST_F(BadInput, SweepTakesTheLimitOptionsItsMessagesNameAndEachVariantsOwnLimits) {
  WriteFile(Path("s.yaml"), std::string(testing::kSmallCampaignYaml) +
                                "sweep: {axes: [{key: design.replicates, values: [1, 2]}]}\n");
  const std::string sweep = "sweep " + Quoted("s.yaml") + " --out " + Quoted("out") + " --no-report";
  ExpectOneLine(Vodoe(sweep + " --max-flights 10"), 1,
                {"The run would fly 12 flights", "beyond the limit of 10 (limits.max_flights in the scenario, or --max-flights)"});
  ExpectOneLine(Vodoe(sweep + " --max-disk 0.01"), 1, {"of disk in '" + Path("out") + "', beyond the limit of 0.01 MB"});
  ExpectOneLine(Vodoe(sweep + " --max-memory 1"), 1, {"of memory, beyond the limit of 1 MB"});
  ExpectOneLine(Vodoe(sweep + " --max-disk -1"), 2, {"--max-memory and --max-disk must be >= 0 (MB)"});
  WriteFile(Path("v.yaml"), std::string(testing::kSmallCampaignYaml) +
                                "sweep: {axes: [{key: limits.max_flights, values: [100, 3]}]}\n");
  ExpectOneLine(Vodoe("sweep " + Quoted("v.yaml") + " --out " + Quoted("out") + " --no-report"), 1,
                {"sweep variant max_flights-3: The run would fly 4 flights", "beyond the limit of 3"});
  EXPECT_FALSE(fs::exists(Path("out")));
  // The option raises a variant's own limit as it raises the scenario's.
  const CliResult r = Vodoe("sweep " + Quoted("v.yaml") + " --out " + Quoted("out") + " --no-report --max-flights 100");
  EXPECT_EQ(r.status, 0) << r.err;
}

TEST_F(BadInput, ACsvColumnNamedTwiceIsRefusedWhenItIsUsed) {
  WriteFile(Path("d.csv"), "a,y,y\n1,2,3\n2,3,4\n1,2,2\n2,5,1\n");
  ExpectOneLine(Vodoe("anova --csv " + Quoted("d.csv") + " --response y --factors a"), 1,
                {Path("d.csv") + ":1: header columns 2 and 3 are both named 'y'; rename one of them"});
}

// ---- issue 25 (round two): the log readers of analyze -------------------------------------------

// A EuRoC header that names none of EuRoC's position columns is refused (its columns used to be
// taken by position); a quaternion far from unit norm is refused naming its line (it used to be
// normalised silently); a CSV log header naming a used column twice is refused (the first was
// taken). Each before anything is written.
TEST_F(BadInput, LogReadersRefuseUnknownHeadersScaledQuaternionsAndRepeatedNames) {
  std::string tum;
  for (int k = 0; k < 40; ++k) tum += std::to_string(k * 0.05) + " " + std::to_string(0.01 * k) + " 0 1 0 0 0 1\n";
  WriteFile(Path("vo.txt"), tum);
  auto manifest = [&](const std::string& mocap) {
    WriteFile(Path("m.yaml"), "name: one\nflights:\n  - {name: f, vo: vo.txt, mocap: " + mocap + "}\n");
    return "analyze " + Quoted("m.yaml") + " --out " + Quoted("out") + " --no-report";
  };
  WriteFile(Path("mocap.csv"), "#time [ns],px,py,pz,qw,qx,qy,qz\n0,0,0,1,1,0,0,0\n50000000,0.01,0,1,1,0,0,0\n");
  ExpectOneLine(Vodoe(manifest("{path: mocap.csv, format: euroc}")), 1,
                {Path("mocap.csv") + ":1: the EuRoC header names no position columns (p_RS_R_x, p_RS_R_y, p_RS_R_z or "
                 "p_WS_x, p_WS_y, p_WS_z) among 'time', 'px'"});
  std::string scaled = tum;
  scaled.replace(scaled.find("\n", scaled.find("\n") + 1) + 1, 0, "0.0123 0 0 1 0 0 0 2\n");  // line 3: norm 2
  WriteFile(Path("scaled.txt"), scaled);
  ExpectOneLine(Vodoe(manifest("scaled.txt")), 1,
                {Path("scaled.txt") + ":3: the orientation quaternion (w, x, y, z) has norm 2, not 1 (within 0.01)"});
  WriteFile(Path("twice.csv"), "t,x,y,z,x\n0,0,0,1,5\n0.05,0.01,0,1,5\n");
  ExpectOneLine(Vodoe(manifest("{path: twice.csv, format: csv}")), 1,
                {Path("twice.csv") + ":1: header columns 2 and 5 are both named 'x'; rename one of them"});
  WriteFile(Path("twice_euroc.csv"),
            "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], p_RS_R_x [m]\n0,0,0,1,3\n50000000,0.01,0,1,3\n");
  ExpectOneLine(Vodoe(manifest("{path: twice_euroc.csv, format: euroc}")), 1,
                {":1: header columns 2 and 5 are both named 'p_RS_R_x'"});
  EXPECT_FALSE(fs::exists(Path("out")));
  // A comment line before the data is no header, and a norm off by rounding is a unit quaternion.
  WriteFile(Path("commented.csv"), "# exported by the lab's tool\n0,0,0,1,0.99995,0,0,0\n50000000,0.01,0,1,1,0,0,0\n");
  WriteFile(Path("m.yaml"), "name: one\nflights:\n  - {name: f, vo: vo.txt, mocap: {path: commented.csv, format: euroc}}\n");
  const CliResult ok = Vodoe("analyze " + Quoted("m.yaml") + " --out " + Quoted("ok") + " --no-report --format json");
  EXPECT_EQ(ok.err.find("quaternion"), std::string::npos) << ok.err;
  EXPECT_EQ(ok.err.find("header"), std::string::npos) << ok.err;
}

// Round two: --folds beyond the runs was reported as k = 1000000 (and looped that often per
// campaign); with more folds than runs each fold holds one run, so k is the runs.
TEST_F(BadInput, MoreFoldsThanRunsAreReportedAsTheRuns) {
  SmallRun("run");
  const CliResult r = Vodoe("export " + Quoted("run/results.h5") + " --table cv --folds 1000000");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.find("1000000"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(",kfold,4,"), std::string::npos) << r.out;
}

// ---- issue 25: outputs that are inputs -----------------------------------------------------------

// No output option may name (or link to) a file the command reads: it is refused as a usage
// error before anything is computed, and the input is byte-identical afterwards.
TEST_F(BadInput, OutputsThatAreInputsOrLinksToThemAreRefused) {
  const std::string csv = "y\n0.1\n0.3\n-0.2\n0.05\n0.4\n-0.1\n0.2\n0.0\n";
  WriteFile(Path("d.csv"), csv);
  const std::string allan = "allan --csv " + Quoted("d.csv") + " --column y --rate 10 --fit nk";
  ExpectOneLine(Vodoe(allan + " --kalibr-out " + Quoted("d.csv")), 2,
                {"--kalibr-out '" + Path("d.csv") + "' is the --csv file this command reads; writing there would destroy it"});
  fs::create_symlink(Path("d.csv"), Path("link.yaml"));
  ExpectOneLine(Vodoe(allan + " --noise-model-out " + Quoted("link.yaml")), 2,
                {"--noise-model-out '" + Path("link.yaml") + "' is the --csv file this command reads (the same file as '" +
                 Path("d.csv") + "')"});
  ::link(Path("d.csv").c_str(), Path("hard.csv").c_str());
  ExpectOneLine(Vodoe(allan + " --noise-model-out " + Quoted("hard.csv")), 2, {"is the --csv file this command reads"});
  EXPECT_EQ(ReadWholeFile(Path("d.csv")), csv);

  const std::string manifest = "name: m\nfactors: []\n";
  WriteFile(Path("m.yaml"), manifest);
  ExpectOneLine(Vodoe("fit " + Quoted("m.yaml") + " --out " + Quoted("m.yaml")), 2,
                {"--out '" + Path("m.yaml") + "' is the manifest this command reads"});
  EXPECT_EQ(ReadWholeFile(Path("m.yaml")), manifest);

  WriteFile(Path("small.yaml"), testing::kSmallCampaignYaml);
  ExpectOneLine(Vodoe("simulate " + Quoted("small.yaml") + " --run 1 --out " + Quoted("small.yaml")), 2,
                {"is the scenario file this command reads"});
  fs::create_directories(Path("o"));
  fs::create_symlink(Path("small.yaml"), Path("o/power.json"));
  ExpectOneLine(Vodoe("power " + Quoted("small.yaml") + " --out " + Quoted("o")), 2,
                {"--out '" + Path("o/power.json") + "' is the scenario file this command reads"});
  EXPECT_EQ(ReadWholeFile(Path("small.yaml")), testing::kSmallCampaignYaml);
}

TEST_F(BadInput, ExportAndReportNeverWriteOverTheResultsFileTheyRead) {
  SmallRun("run");
  const std::string h5 = ReadWholeFile(Path("run/results.h5"));
  ExpectOneLine(Vodoe("export " + Quoted("run/results.h5") + " --table anova --out " + Quoted("run/results.h5")), 2,
                {"--out '" + Path("run/results.h5") + "' is the results file this command reads"});
  fs::create_symlink(Path("run/results.h5"), Path("alias.csv"));
  ExpectOneLine(Vodoe("export " + Quoted("run/results.h5") + " --table runs --out " + Quoted("alias.csv")), 2,
                {"is the results file this command reads (the same file as"});
  fs::create_directories(Path("rep"));
  fs::create_symlink(Path("run/results.h5"), Path("rep/report.html"));
  ExpectOneLine(Vodoe("report " + Quoted("run/results.h5") + " --out " + Quoted("rep") + " --gnuplot ''"), 2,
                {"--out '" + Path("rep/report.html") + "' is the results file this command reads"});
  EXPECT_EQ(ReadWholeFile(Path("run/results.h5")), h5);
}

// Round two: `vodoe analyze` writes DIR/results.h5, DIR/report.html and DIR/errors/*.csv; none of
// them may be a log (or the manifest) it reads, named so or through a link — refused before the
// analysis, the log byte-identical.
TEST_F(BadInput, AnalyzeNeverWritesOverTheLogsOrManifestItReads) {
  const std::string fixtures = testing::FixturePath("ingest/");
  fs::create_directories(Path("logs"));
  const std::string vo = ReadWholeFile(fixtures + "fr1_xyz_rgbdslam.txt");
  const std::string mocap = ReadWholeFile(fixtures + "fr1_xyz_groundtruth.txt");
  WriteFile(Path("logs/vo.txt"), vo);
  WriteFile(Path("logs/results.h5"), mocap);  // a MOCAP log that happens to bear the results file's name
  const std::string manifest =
      "name: one\ningest: {preset: evo, format: tum}\nflights:\n  - {name: f, vo: logs/vo.txt, mocap: logs/results.h5}\n";
  WriteFile(Path("m.yaml"), manifest);
  ExpectOneLine(Vodoe("analyze " + Quoted("m.yaml") + " --out " + Quoted("logs") + " --no-report"), 2,
                {"--out '" + Path("logs/results.h5") + "' is the log of flight 'f' this command reads"});
  EXPECT_EQ(ReadWholeFile(Path("logs/results.h5")), mocap);
  // An error file that links to the VO log, and a report that links to the manifest.
  fs::create_directories(Path("out/errors"));
  WriteFile(Path("logs/mocap.txt"), mocap);
  WriteFile(Path("m.yaml"),
            "name: one\ningest: {preset: evo, format: tum}\nflights:\n  - {name: f, vo: logs/vo.txt, mocap: logs/mocap.txt}\n");
  fs::create_symlink(Path("logs/vo.txt"), Path("out/errors/f.analysed.csv"));
  ExpectOneLine(Vodoe("analyze " + Quoted("m.yaml") + " --out " + Quoted("out") + " --no-report --write-errors"), 2,
                {"--out '" + Path("out/errors/f.analysed.csv") + "' is the log of flight 'f' this command reads (the same file as"});
  fs::create_symlink(Path("m.yaml"), Path("out/report.html"));
  ExpectOneLine(Vodoe("analyze " + Quoted("m.yaml") + " --out " + Quoted("out")), 2,
                {"--out '" + Path("out/report.html") + "' is the manifest this command reads"});
  EXPECT_EQ(ReadWholeFile(Path("logs/vo.txt")), vo);
  EXPECT_FALSE(fs::exists(Path("out/results.h5")));
  // Elsewhere, the same manifest is analysed.
  const CliResult r = Vodoe("analyze " + Quoted("m.yaml") + " --out " + Quoted("fine") + " --no-report --write-errors");
  EXPECT_EQ(r.status, 0) << r.err;
}

// ---- issue 25: standard output that cannot be written --------------------------------------------

TEST_F(BadInput, AFullStandardOutputIsOneLineAndANonZeroExit) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  SmallRun("run");
  WriteFile(Path("d.csv"), "a,b,y\n1,1,3.1\n1,2,2.9\n2,1,4.2\n2,2,4.0\n1,1,3.0\n2,1,4.1\n");
  for (const std::string& args : {std::string("design"), std::string("design --format csv"),
                                 std::string("anova --csv " + Quoted("d.csv") + " --response y --factors a,b"),
                                 std::string("export " + Quoted("run/results.h5") + " --table runs"),
                                 std::string("run " + Quoted("small.yaml") + " --out " + Quoted("again") +
                                             " --no-report --format json")}) {
    const CliResult r = VodoeIn(dir_, args, "/dev/full");
    ExpectOneLine(r, 1, {"error: writing the output to standard output failed ("});
  }
  // The run's files are complete all the same: only its summary on stdout was lost.
  EXPECT_TRUE(fs::exists(Path("again/results.h5")));
}

// ---- issue 25: names used as folders, planted links ------------------------------------------------

TEST_F(BadInput, AScenarioNameThatLeavesTheOutputFolderIsRefused) {
  std::string yaml = testing::kSmallCampaignYaml;
  yaml.replace(yaml.find("name: small"), 11, "name: ../../etc/evil");
  WriteFile(Path("evil.yaml"), yaml + "sweep: {axes: [{key: design.replicates, values: [1, 2]}]}\n");
  fs::create_directories(Path("cwd"));
  for (const std::string command : {"run", "power", "plan", "sweep"}) {
    ExpectOneLine(VodoeIn(Path("cwd"), command + " " + Quoted("evil.yaml")), 1,
                  {Path("evil.yaml") + ":1:1: name: the scenario name '../../etc/evil' names the output directory"});
  }
  EXPECT_TRUE(fs::is_empty(Path("cwd")));
  EXPECT_FALSE(fs::exists(Path("etc")));
  // With --out the name is only a label.
  const CliResult r = Vodoe("run " + Quoted("evil.yaml") + " --out " + Quoted("out") + " --no-report");
  EXPECT_EQ(r.status, 0) << r.err;
}

TEST_F(BadInput, PlantedLinksAtTheLockAndPartialFilesAreRefusedNotFollowed) {
  WriteFile(Path("small.yaml"), testing::kSmallCampaignYaml);
  WriteFile(Path("victim"), "precious\n");
  fs::create_directories(Path("a"));
  fs::create_symlink(Path("victim"), Path("a/results.lock"));
  ExpectOneLine(Vodoe("run " + Quoted("small.yaml") + " --out " + Quoted("a") + " --no-report"), 1,
                {"The lock file '" + Path("a/results.lock") + "' is a symbolic link; vodoe does not follow links there"});
  EXPECT_FALSE(fs::exists(Path("a/results.journal")));
  fs::create_directories(Path("b"));
  fs::create_symlink(Path("victim"), Path("b/results.h5.partial"));
  ExpectOneLine(Vodoe("run " + Quoted("small.yaml") + " --out " + Quoted("b") + " --no-report"), 1,
                {"'" + Path("b/results.h5.partial") + "' is a symbolic link"});
  EXPECT_FALSE(fs::exists(Path("b/results.h5")));
  SmallRun("run");
  fs::create_directories(Path("c"));
  fs::create_symlink(Path("victim"), Path("c/report.html.partial"));
  ExpectOneLine(Vodoe("report " + Quoted("run/results.h5") + " --out " + Quoted("c") + " --gnuplot ''"), 1,
                {"'" + Path("c/report.html.partial") + "' is a symbolic link"});
  EXPECT_FALSE(fs::exists(Path("c/report.html")));
  EXPECT_EQ(ReadWholeFile(Path("victim")), "precious\n");
  // A regular partial file left by a killed run is replaced, not refused.
  fs::create_directories(Path("d"));
  WriteFile(Path("d/report.html.partial"), "half");
  const CliResult r = Vodoe("report " + Quoted("run/results.h5") + " --out " + Quoted("d") + " --gnuplot ''");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(fs::exists(Path("d/report.html.partial")));
}

// Round two: every other file vodoe writes through a partial file — `vodoe simulate`'s output
// (its HDF5 image was opened with O_TRUNC and followed a link), the truth sidecar of its CSV,
// its TUM logs, a sweep's summary.h5 — refuses a symbolic link planted at the partial's name,
// before anything is flown when it can, and the link's target is untouched.
TEST_F(BadInput, PlantedLinksAtSimulateAndSweepPartialFilesAreRefused) {
  WriteFile(Path("small.yaml"), std::string(testing::kSmallCampaignYaml) +
                                    "sweep: {axes: [{key: design.replicates, values: [1, 2]}]}\n");
  WriteFile(Path("victim"), "precious\n");
  fs::create_symlink(Path("victim"), Path("f.h5.partial"));
  ExpectOneLine(Vodoe("simulate " + Quoted("small.yaml") + " --run 1 --out " + Quoted("f.h5")), 1,
                {"'" + Path("f.h5.partial") + "' is a symbolic link, where vodoe writes a partial file"});
  EXPECT_FALSE(fs::exists(Path("f.h5")));
  fs::create_symlink(Path("victim"), Path("g.truth.json.partial"));
  ExpectOneLine(Vodoe("simulate " + Quoted("small.yaml") + " --run 1 --out " + Quoted("g.csv")), 1,
                {"'" + Path("g.truth.json.partial") + "' is a symbolic link"});
  EXPECT_FALSE(fs::exists(Path("g.csv"))) << "refused before the CSV was written";
  fs::create_directories(Path("tum"));
  fs::create_symlink(Path("victim"), Path("tum/run1_campaign0_vo.txt.partial"));
  ExpectOneLine(Vodoe("simulate " + Quoted("small.yaml") + " --run 1 --tum " + Quoted("tum")), 1,
                {"'" + Path("tum/run1_campaign0_vo.txt.partial") + "' is a symbolic link"});
  EXPECT_FALSE(fs::exists(Path("tum/run1_campaign0_vo.txt")));
  fs::create_directories(Path("sweep"));
  fs::create_symlink(Path("victim"), Path("sweep/summary.h5.partial"));
  ExpectOneLine(Vodoe("sweep " + Quoted("small.yaml") + " --out " + Quoted("sweep") + " --no-report"), 1,
                {"'" + Path("sweep/summary.h5.partial") + "' is a symbolic link"});
  EXPECT_FALSE(fs::exists(Path("sweep/summary.h5")));
  EXPECT_EQ(ReadWholeFile(Path("victim")), "precious\n");
  // Without the links the same commands write their files.
  fs::remove(Path("f.h5.partial"));
  const CliResult r = Vodoe("simulate " + Quoted("small.yaml") + " --run 1 --out " + Quoted("f.h5"));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(Path("f.h5")));
  EXPECT_FALSE(fs::exists(Path("f.h5.partial")));
}

// ---- issue 25: a hung gnuplot ------------------------------------------------------------------------

TEST_F(BadInput, AGnuplotThatNeverExitsIsStoppedNamingTheFigure) {
  SmallRun("run");
  const CliResult first = Vodoe("report " + Quoted("run/results.h5") + " --out " + Quoted("rep") + " --gnuplot ''");
  ASSERT_EQ(first.status, 0) << first.err;
  const std::string earlier = ReadWholeFile(Path("rep/report.html"));
  WriteFile(Path("hang.sh"), "#!/bin/sh\nsleep 300\n");
  fs::permissions(Path("hang.sh"), fs::perms::owner_all);
  ::setenv("VODOE_GNUPLOT_TIMEOUT", "1", 1);
  const auto start = std::chrono::steady_clock::now();
  const CliResult r = Vodoe("report " + Quoted("run/results.h5") + " --out " + Quoted("rep") + " --gnuplot " + Quoted("hang.sh"));
  ::unsetenv("VODOE_GNUPLOT_TIMEOUT");
  ExpectOneLine(r, 1, {"gnuplot did not finish the figure 'allan_first_flight' within 1 s and was stopped"});
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 30.0);
  EXPECT_EQ(ReadWholeFile(Path("rep/report.html")), earlier);
}

// ---- issue 25: design --format csv through the one CSV writer -----------------------------------------

TEST_F(BadInput, DesignCsvQuotesLevelsWithCommasAndQuotes) {
  WriteFile(Path("s.yaml"), "factors:\n  - {name: a, levels: [\"n,o\\\"x\", plain]}\n  - {name: b, levels: [1, 2]}\n");
  const CliResult r = Vodoe("design " + Quoted("s.yaml") + " --format csv");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find(",\"n,o\"\"x\","), std::string::npos) << r.out;
  const results::CsvTable t = results::CsvTable::Parse(r.out, "design.csv", {.numeric = {"run"}, .text = {"a", "b"}});
  ASSERT_EQ(t.Rows(), 4u);
  EXPECT_EQ(t.Text("a")[0], "n,o\"x");
  EXPECT_EQ(t.Text("b")[3], "2");
}

// ---- issue 25: a journal line changed after it was written -----------------------------------------------

TEST_F(BadInput, AChangedDigitInTheJournalIsRefusedOnResumeNamingFileAndLine) {
  SmallRun("full");
  fs::create_directories(Path("cut"));
  // A killed run's journal: the header and three flights, the second with a changed digit.
  std::istringstream full(ReadWholeFile(Path("full/results.journal")));
  std::vector<std::string> lines;
  for (std::string line; std::getline(full, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 5u);
  std::string& damaged = lines[2];
  const std::size_t at = damaged.find("\"tracking_rms\":") + 15;
  const std::size_t digit = damaged.find_first_of("123456789", at);
  damaged[digit] = damaged[digit] == '9' ? '8' : static_cast<char>(damaged[digit] + 1);
  const std::string journal = lines[0] + "\n" + lines[1] + "\n" + lines[2] + "\n" + lines[3] + "\n";
  WriteFile(Path("cut/results.journal"), journal);
  ExpectOneLine(Vodoe("run " + Quoted("small.yaml") + " --out " + Quoted("cut") + " --resume --no-report"), 1,
                {Path("cut/results.journal") + ":3: the line's checksum (crc32 ", "does not match its content"});
  EXPECT_EQ(ReadWholeFile(Path("cut/results.journal")), journal);
  EXPECT_FALSE(fs::exists(Path("cut/results.h5")));
  // The same change on the last line is a torn line: dropped and flown again, to the same results.
  WriteFile(Path("cut/results.journal"), lines[0] + "\n" + lines[1] + "\n" + lines[2] + "\n");
  const CliResult resumed = Vodoe("run " + Quoted("small.yaml") + " --out " + Quoted("cut") + " --resume --no-report");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  const CliResult a = Vodoe("export " + Quoted("cut/results.h5") + " --table runs");
  const CliResult b = Vodoe("export " + Quoted("full/results.h5") + " --table runs");
  EXPECT_EQ(a.out, b.out);
}

// ---- issue 25 (round two): checksums on the HDF5 datasets -------------------------------------------

// A byte of a dataset changed on disk after the write (here: one bit of flight 0's tracking RMS)
// is found by the dataset's Fletcher32 checksum when export, report or merge read the file: one
// line naming the file and the dataset, and the file is left as it is.
TEST_F(BadInput, AFlippedDataByteInAResultsFileIsFoundByItsChecksum) {
  SmallRun("run");
  const CliResult json = Vodoe("export " + Quoted("run/results.h5") + " --table runs --format json");
  ASSERT_EQ(json.status, 0) << json.err;
  const std::string key = "\"tracking_rms\": ";
  const std::size_t at = json.out.find(key);
  ASSERT_NE(at, std::string::npos);
  const double rms = std::stod(json.out.substr(at + key.size()));
  std::string pattern(sizeof rms, '\0');  // the file's H5T_IEEE_F64LE is this machine's double
  std::memcpy(pattern.data(), &rms, sizeof rms);
  std::string bytes = ReadWholeFile(Path("run/results.h5"));
  const std::size_t where = bytes.find(pattern);
  ASSERT_NE(where, std::string::npos);
  ASSERT_EQ(bytes.find(pattern, where + 1), std::string::npos) << "the value is stored once";
  bytes[where + 2] = static_cast<char>(bytes[where + 2] ^ 0x10);
  WriteFile(Path("run/results.h5"), bytes);
  const std::string damaged = "The campaign file '" + Path("run/results.h5") +
                              "' fails the checksum of '/flights/tracking_rms': its bytes changed after vodoe wrote them";
  ExpectOneLine(Vodoe("export " + Quoted("run/results.h5") + " --table runs"), 1, {damaged});
  ExpectOneLine(Vodoe("report " + Quoted("run/results.h5") + " --out " + Quoted("rep") + " --gnuplot ''"), 1, {damaged});
  ExpectOneLine(Vodoe("merge " + Quoted("run/results.h5") + " --out " + Quoted("merged.h5") + " --no-report"), 1,
                {"fails the checksum of '/flights/tracking_rms'"});
  EXPECT_FALSE(fs::exists(Path("rep/report.html")));
  EXPECT_FALSE(fs::exists(Path("merged.h5")));
  EXPECT_EQ(ReadWholeFile(Path("run/results.h5")), bytes);
}

// A results file of the format before the checksums (contiguous datasets, HDF5 1.8 format),
// written by vodoe at ca0389c, still reads: export and report work on it.
TEST_F(BadInput, AResultsFileWrittenBeforeTheChecksumsStillReads) {
  const std::string old_file = testing::FixturePath("results/small_before_checksums.h5");
  const CliResult runs = Vodoe("export '" + old_file + "' --table runs --format json");
  ASSERT_EQ(runs.status, 0) << runs.err;
  EXPECT_NE(runs.out.find("\"name\": \"c0-r4\""), std::string::npos);
  const CliResult report = Vodoe("report '" + old_file + "' --out " + Quoted("rep") + " --gnuplot ''");
  EXPECT_EQ(report.status, 0) << report.err;
  EXPECT_TRUE(fs::exists(Path("rep/report.html")));
}

// ---- issue 25 (round three): open errors, text that is not UTF-8, long values, misplaced blame -------

TEST_F(BadInput, InputsThatCannotBeOpenedNameTheCause) {
  fs::create_directories(Path("folder"));
  ExpectOneLine(Vodoe("report " + Quoted("none.h5")), 1, {"The campaign file '" + Path("none.h5") + "' cannot be opened for reading: it does not exist"});
  ExpectOneLine(Vodoe("export " + Quoted("folder") + " --table runs"), 1, {"cannot be opened for reading: it is a directory"});
  ExpectOneLine(Vodoe("design " + Quoted("none.yaml")), 1, {"cannot open scenario file '" + Path("none.yaml") + "' for reading: it does not exist"});
  ExpectOneLine(Vodoe("analyze " + Quoted("folder/none.yaml") + " --out " + Quoted("out")), 1,
                {"cannot open manifest file '" + Path("folder/none.yaml") + "' for reading: it does not exist"});
  ExpectOneLine(Vodoe("merge " + Quoted("none.h5") + " " + Quoted("folder") + " --out " + Quoted("m.h5")), 1, {"it does not exist"});
  // Permission denied, not "not an HDF5 file": as root every file is readable, so the commands run
  // as the user nobody when this process is root (skipped where nobody cannot reach the binary).
  SmallRun("run");
  const std::string locked = Path("run/results.h5");
  WriteFile(Path("s.yaml"), testing::kSmallCampaignYaml);
  WriteFile(Path("t.csv"), "y,a\n1,1\n2,2\n");
  for (const std::string& f : {locked, Path("s.yaml"), Path("t.csv")}) fs::permissions(f, fs::perms::none);
  const std::string as_nobody = ::geteuid() == 0 ? "setpriv --reuid=65534 --regid=65534 --clear-groups " : "";
  const std::string prefix = as_nobody + "'" + testing::VodoeBinary() + "' ";
  auto run = [&](const std::string& args) {
    const std::string cmd = prefix + args + " >'" + Path("o.txt") + "' 2>'" + Path("e.txt") + "'";
    const int raw = std::system(cmd.c_str());
    CliResult r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.err = ReadWholeFile(Path("e.txt"));
    return r;
  };
  if (run("--version").status != 0) GTEST_SKIP() << "the user nobody cannot run " << testing::VodoeBinary();
  ExpectOneLine(run("report " + Quoted("run/results.h5") + " --out " + Quoted("rep")), 1,
                {"The campaign file '" + locked + "' cannot be opened for reading: permission denied"});
  ExpectOneLine(run("export " + Quoted("run/results.h5") + " --table runs"), 1, {"permission denied"});
  ExpectOneLine(run("design " + Quoted("s.yaml")), 1, {"cannot open scenario file '" + Path("s.yaml") + "' for reading: permission denied"});
  ExpectOneLine(run("anova --csv " + Quoted("t.csv") + " --response y --factors a"), 1, {"(Permission denied)"});
  for (const std::string& f : {locked, Path("s.yaml"), Path("t.csv")}) fs::permissions(f, fs::perms::owner_read | fs::perms::owner_write);
}

TEST_F(BadInput, TextThatIsNotUtf8InACsvIsNamedWhereItIsRead) {
  // Before: "[json.exception.type_error.316] incomplete UTF-8 string; last byte: 0xE9" from the
  // JSON writer, with no file, line or column.
  WriteFile(Path("u.csv"), "y,a,b\n1.0,x\xe9,p\n2.0,y,p\n1.5,x\xe9,q\n2.7,y,q\n1.1,x\xe9,p\n2.1,y,p\n");
  ExpectOneLine(Vodoe("anova --csv " + Quoted("u.csv") + " --response y --factors a,b --format json"), 1,
                {Path("u.csv") + ":2:6: column 'a': the byte 0xE9 is not UTF-8 text; save the file as UTF-8"});
  WriteFile(Path("h.csv"), "y,x\xe9\n1.0,1\n2.1,2\n2.9,3\n4.2,4\n");
  ExpectOneLine(Vodoe("regress --csv " + Quoted("h.csv") + " --response y --terms y --format json"), 1,
                {Path("h.csv") + ":1:4: header column 2: the byte 0xE9 is not UTF-8 text"});
}

TEST_F(BadInput, AHugeQuotedValueIsCutInTheLineAndTheRuleKept) {
  WriteFile(Path("s.yaml"), "seed: " + std::string(3000000, '1') + "\nfactors:\n  - {name: a, levels: [1, 2]}\n");
  const CliResult r = Vodoe("design " + Quoted("s.yaml"));
  ExpectOneLine(r, 1, {":1:7: seed: expected a non-negative whole number, found '111", "…' (2999800 more bytes)"});
  EXPECT_LT(r.err.size(), 600u);
  // A header of 300 000 columns lists 20 and counts the rest.
  std::string header = "y";
  for (int i = 0; i < 300000; ++i) header += ",c" + std::to_string(i);
  WriteFile(Path("wide.csv"), header + "\n");
  const CliResult w = Vodoe("anova --csv " + Quoted("wide.csv") + " --response y --factors zz");
  ExpectOneLine(w, 1, {"no column named 'zz' (columns: y, c0, c1,", "c18 and 299981 more)"});
  EXPECT_LT(w.err.size(), 600u);
}

TEST_F(BadInput, CentrePointsBeyondTheRunSheetAreBlamedOnCenterPoints) {
  WriteFile(Path("s.yaml"), "factors:\n  - {name: a, levels: [1, 2]}\n  - {name: b, levels: [1, 2]}\ndesign:\n  center_points: 1000000000\n");
  ExpectOneLine(Vodoe("design " + Quoted("s.yaml")), 1,
                {":5:18: design.center_points: 1000000000 centre points per block make 1e+09 centre runs per replicate"});
}

TEST_F(BadInput, AFlightInputMappedToAFactorThatIsNotThereIsRefused) {
  // thesis.yaml maps tav to the factor tav by name; a copy without that factor would fly TAV 0.2
  // silently.
  std::string yaml = ReadWholeFile(std::string(testing::SourceDir()) + "/scenarios/thesis.yaml");
  const std::size_t at = yaml.find("  - {name: tav,");
  ASSERT_NE(at, std::string::npos);
  yaml.erase(at, yaml.find('\n', at) + 1 - at);
  WriteFile(Path("t.yaml"), yaml);
  ExpectOneLine(Vodoe("run " + Quoted("t.yaml") + " --out " + Quoted("out")), 1,
                {"flight.factors.tav: the flight's tav is set by the factor 'tav', which is not among the factors",
                 "remove this key to fly every flight at flight.factors.fixed_tav (now 0.2 rad/s)"});
  EXPECT_FALSE(fs::exists(Path("out")));
}

TEST_F(BadInput, ASmallDiskEstimateIsPrintedInKilobytes) {
  WriteFile(Path("s.yaml"), testing::kSmallCampaignYaml);
  const CliResult r = Vodoe("run " + Quoted("s.yaml") + " --out " + Quoted("out") + " --no-report --max-disk 0.01");
  ExpectOneLine(r, 1, {" kB of disk in '" + Path("out") + "', beyond the limit of 0.01 MB"});
  EXPECT_EQ(r.err.find("0.1 MB"), std::string::npos) << r.err;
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


// Issue 25: on a full disk a rewritten output keeps its earlier version (export --out over an
// earlier export, allan's model files) and leaves neither an empty file nor a partial one.
TEST_F(FullDisk, AFailedWriteKeepsTheEarlierFileAndLeavesNoPartial) {
  if (disk_.empty()) GTEST_SKIP() << reason_;
  SmallRun("run");
  const std::string out = disk_ + "/anova.csv";
  const CliResult first = Vodoe("export " + Quoted("run/results.h5") + " --table anova --out '" + out + "'");
  ASSERT_EQ(first.status, 0) << first.err;
  const std::string earlier = ReadWholeFile(out);
  Fill(1024);
  ExpectOneLine(Vodoe("export " + Quoted("run/results.h5") + " --table runs --out '" + out + "'"), 1,
                {"Writing the runs table to '" + out + "' failed", "No space left on device", "is unchanged"});
  EXPECT_EQ(ReadWholeFile(out), earlier);
  EXPECT_FALSE(fs::exists(out + ".partial"));
  {  // every last page taken
    std::FILE* f = std::fopen((disk_ + "/filler2").c_str(), "wb");
    ASSERT_NE(f, nullptr);
    const std::string block(512, 'x');
    while (std::fwrite(block.data(), 1, block.size(), f) == block.size() && std::fflush(f) == 0) {
    }
    std::fclose(f);
  }
  std::string csv = "y\n";
  for (int i = 0; i < 400; ++i) csv += std::to_string((i * 7919 % 1000) / 1000.0 - 0.5) + "\n";
  WriteFile(Path("d.csv"), csv);
  const std::string kalibr = disk_ + "/imu.yaml";
  const CliResult r = Vodoe("allan --csv " + Quoted("d.csv") + " --column y --rate 100 --fit nk --kalibr-out '" + kalibr + "'");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(kalibr));
  EXPECT_FALSE(fs::exists(kalibr + ".partial"));
}

}  // namespace
}  // namespace vodoe
