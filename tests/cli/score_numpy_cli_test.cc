// Issue 23's main check: a user's numpy PO-MOESP (examples/ident/numpy_pomoesp.py) scored by
// `vodoe run` as an external method over 200 state-space flights gives the very bias rows the same
// code gives run offline — over the flights of `vodoe simulate --all-runs`, by the user's own loop
// (examples/ident/score_offline.py) — and scored by `vodoe score`; the built-in po-moesp's rows are
// unchanged by the external method's presence. Equal as printed: `vodoe export` and `vodoe score`
// both write shortest round-trip doubles, so equal text is equal numbers (the flights, the numpy
// code and the scoring are the same, one BLAS thread each; no tolerance is needed).
// The suite flies 24 flights (VODOE_TEST_QUICK=1: 8) — a Python start per flight makes 200 a
// matter of minutes — and VODOE_TEST_FULL=1 the 200 of the issue (bench/RESULTS.md, session 9).
// Skipped without python3-numpy/scipy/h5py.
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_test_support.h"
#include "doe/small_state_space_campaign.h"

namespace vodoe {
namespace {

constexpr const char* kPython = "/usr/bin/python3";

bool HavePythonNumerics() {
  return std::system("/usr/bin/python3 -c 'import numpy, scipy, h5py' >/dev/null 2>&1") == 0;
}

std::string Example(const std::string& name) { return std::string(testing::SourceDir()) + "/examples/ident/" + name; }

// A 2 × 2 campaign of short flights whose VO error is the thesis' state-space model alone.
std::string Scenario(const std::string& methods) {
  return testing::SmallStateSpaceCampaignYaml(
      "scored", 2323, 2, "  ident: {methods: " + methods + ", inputs: [vo_position], order: 3, block_rows: 10}\n");
}

// The CSV lines of one method's rows (its name is the table's second column).
std::vector<std::string> RowsOf(const std::string& csv, const std::string& method) {
  std::vector<std::string> rows;
  std::istringstream in(csv);
  for (std::string line; std::getline(in, line);) {
    const std::size_t comma = line.find(',');
    if (comma != std::string::npos && line.compare(comma + 1, method.size() + 1, method + ",") == 0) rows.push_back(line);
  }
  return rows;
}

std::string Cell(const std::string& line, int column) {
  std::stringstream s(line);
  std::string c;
  for (int i = 0; i <= column; ++i) std::getline(s, c, ',');
  return c;
}

TEST(ScoreNumpyPoMoesp, RunAndOfflineScoreGiveTheSameBiasRows) {
  if (!HavePythonNumerics()) GTEST_SKIP() << "needs /usr/bin/python3 with numpy, scipy and h5py (apt-get install python3-scipy python3-h5py)";
  const bool quick = std::getenv("VODOE_TEST_QUICK") != nullptr;
  const int campaigns = quick ? 2 : std::getenv("VODOE_TEST_FULL") != nullptr ? 50 : 6;  // × 4 runs: 8, 200, 24 flights
  const std::string flights = std::to_string(4 * campaigns);
  const std::string dir = testing::ScratchDir("score_numpy");
  const std::string numpy = "{name: numpy-po-moesp, order: 3, timeout: 600, command: [" + std::string(kPython) + ", '" +
                            Example("numpy_pomoesp.py") + "', '{in}', '{out}']}";
  testing::WriteFile(dir + "/alone.yaml", Scenario("[po-moesp]"));
  testing::WriteFile(dir + "/both.yaml", Scenario("[po-moesp, " + numpy + "]"));
  const std::string replicates = " --replicates " + std::to_string(campaigns) + " --threads 2 --no-report";

  // In the runner.
  testing::CliResult r = testing::RunVodoe("run '" + dir + "/alone.yaml' --out '" + dir + "/alone'" + replicates, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  r = testing::RunVodoe("run '" + dir + "/both.yaml' --out '" + dir + "/both'" + replicates, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const testing::CliResult alone = testing::RunVodoe("export '" + dir + "/alone/results.h5' --table bias", dir);
  const testing::CliResult both = testing::RunVodoe("export '" + dir + "/both/results.h5' --table bias", dir);
  ASSERT_EQ(alone.status, 0) << alone.err;
  ASSERT_EQ(both.status, 0) << both.err;

  // Offline: every flight into one file, the user's loop, vodoe score.
  r = testing::RunVodoe("simulate '" + dir + "/alone.yaml' --all-runs --replicates " + std::to_string(campaigns) +
                            " --threads 2 --out '" + dir + "/flights.h5'",
                        dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string loop = std::string(kPython) + " '" + Example("score_offline.py") + "' '" + dir + "/flights.h5' '" +
                           dir + "/models.json' --method numpy-po-moesp --order 3 --block-rows 10 --jobs 2";
  ASSERT_EQ(std::system(loop.c_str()), 0) << loop;
  const testing::CliResult scored =
      testing::RunVodoe("score '" + dir + "/flights.h5' '" + dir + "/models.json' --format csv --order 3", dir);
  ASSERT_EQ(scored.status, 0) << scored.err;

  const std::vector<std::string> in_run = RowsOf(both.out, "numpy-po-moesp");
  const std::vector<std::string> offline = RowsOf(scored.out, "numpy-po-moesp");
  ASSERT_FALSE(in_run.empty()) << both.out;
  EXPECT_EQ(offline, in_run) << "vodoe score's rows differ from vodoe run's";
  // Every flight is in the pooled rows (n + dropped = the flights), and most were scored.
  for (const std::string& line : offline) {
    if (!Cell(line, 3).empty() || Cell(line, 0) != "rel_h2_error") continue;
    const int n = std::stoi(Cell(line, 9)), unstable = std::stoi(Cell(line, 15)), failed = std::stoi(Cell(line, 16));
    EXPECT_EQ(n + unstable + failed, 4 * campaigns) << line;
    EXPECT_GT(n, 2 * campaigns) << line;
  }
  // The header line is the export's, so the rows mean the same columns.
  EXPECT_EQ(scored.out.substr(0, scored.out.find('\n')), both.out.substr(0, both.out.find('\n')));
  // The built-in rows do not change with the external method beside them.
  const std::vector<std::string> builtin = RowsOf(alone.out, "po-moesp");
  ASSERT_FALSE(builtin.empty());
  EXPECT_EQ(RowsOf(both.out, "po-moesp"), builtin);
  std::cout << "scored " << flights << " flights; pooled numpy-po-moesp rel_h2_error row: "
            << [&] {
                 for (const std::string& l : offline) {
                   if (Cell(l, 0) == "rel_h2_error" && Cell(l, 3).empty()) return l;
                 }
                 return std::string();
               }()
            << "\n";
}

}  // namespace
}  // namespace vodoe
