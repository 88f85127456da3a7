// End-to-end tests of `vodoe simulate --all-runs` and `vodoe score` (issue 23): the file of every
// run holds, bit for bit, the flights `vodoe simulate --run K` flies one run at a time, and the
// same numbers on 1 and 2 threads; the true models read from that file, written as MODELS.json,
// score zero error in every table and format; bad input — a flight the file does not hold, wrong
// sizes, NaN, malformed JSON, a file that is not a flight file — is one line naming the flight (or
// file) and the reason, exit 1, nothing written; usage errors exit 2; `vodoe run --keep-series`
// keeps the series of every flight, those the flight file holds, with their units.
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_test_support.h"
#include "doe/small_state_space_campaign.h"
#include "results/flight_file.h"

namespace vodoe {
namespace {

namespace fs = std::filesystem;

std::string Scenario() { return testing::SmallStateSpaceCampaignYaml("scored", 99, 1, ""); }

nlohmann::json Rows(const results::Hdf5Dataset& d) {
  nlohmann::json rows = nlohmann::json::array();
  const std::size_t cols = d.dims.size() == 2 ? d.dims[1] : 1;
  for (std::size_t i = 0; i < d.dims[0]; ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (std::size_t j = 0; j < cols; ++j) row.push_back(d.values[i * cols + j]);
    rows.push_back(row);
  }
  return rows;
}

class ScoreCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::ScratchDir(std::string("score_cli_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    testing::WriteFile(dir_ + "/s.yaml", Scenario());
  }
  testing::CliResult Vodoe(const std::string& args) const { return testing::RunVodoe(args, dir_); }
  std::string Path(const std::string& name) const { return dir_ + "/" + name; }
  // The flight file of every run (2 campaigns × 4 runs) and MODELS.json of the true models
  // (the minimum-phase truth seen from u = VO position, as the file stores it).
  void WriteFlightsAndTrueModels() const {
    const testing::CliResult r = Vodoe("simulate '" + Path("s.yaml") + "' --all-runs --replicates 2 --out '" + Path("all.h5") + "'");
    ASSERT_EQ(r.status, 0) << r.err;
    nlohmann::json models = nlohmann::json::array();
    for (int c = 0; c < 2; ++c) {
      for (int run = 1; run <= 4; ++run) {
        const std::string g = "/" + results::FlightGroupName(c, run) + "/generator/state_space/seen_from_vo_position/";
        const auto read = [&](const std::string& name) { return Rows(results::ReadHdf5Dataset(Path("all.h5"), g + name)); };
        models.push_back({{"flight", "c" + std::to_string(c) + "-r" + std::to_string(run)}, {"A", read("A")},
                          {"B", read("B")}, {"C", read("C")}, {"K", read("K_min_phase")},
                          {"innovation_cov", read("innovation_covariance_min_phase")}});
      }
    }
    testing::WriteFile(Path("models.json"), nlohmann::json({{"format", "vodoe-models"}, {"version", 1}, {"method", "truth"},
                                                            {"input", "vo_position"}, {"models", models}})
                                                .dump());
  }
  std::string dir_;
};

TEST_F(ScoreCli, AllRunsFileHoldsTheFlightsOfSimulateRunBitForBitOnAnyThreadCount) {
  const std::string s = "'" + Path("s.yaml") + "'";
  ASSERT_EQ(Vodoe("simulate " + s + " --all-runs --replicates 2 --threads 1 --out '" + Path("one.h5") + "'").status, 0);
  const testing::CliResult two = Vodoe("simulate " + s + " --all-runs --replicates 2 --threads 2 --out '" + Path("two.h5") + "'");
  ASSERT_EQ(two.status, 0) << two.err;
  EXPECT_NE(two.out.find("wrote 8 flights (2 campaigns x 4 runs) to " + Path("two.h5")), std::string::npos) << two.out;
  // The same numbers on 1 and 2 threads (not the same bytes: an HDF5 image holds unwritten gaps).
  for (int c = 0; c < 2; ++c) {
    for (int run = 1; run <= 4; ++run) {
      for (const std::string set : {"vo/error", "vo/position", "generator/state_space/A"}) {
        const std::string name = "/" + results::FlightGroupName(c, run) + "/" + set;
        EXPECT_EQ(results::ReadHdf5Dataset(Path("one.h5"), name).values, results::ReadHdf5Dataset(Path("two.h5"), name).values)
            << name;
      }
    }
  }
  EXPECT_FALSE(fs::exists(Path("two.h5.partial")));
  EXPECT_EQ(results::ReadHdf5StringAttribute(Path("two.h5"), "/", "runs"), "all");
  ASSERT_EQ(Vodoe("simulate " + s + " --run 3 --campaign 1 --out '" + Path("run3.h5") + "'").status, 0);
  for (const std::string set : {"vo/error", "vo/position", "vo/truth", "mocap/position"}) {
    const results::Hdf5Dataset all = results::ReadHdf5Dataset(Path("two.h5"), "/" + results::FlightGroupName(1, 3) + "/" + set);
    const results::Hdf5Dataset one = results::ReadHdf5Dataset(Path("run3.h5"), "/" + results::FlightGroupName(1) + "/" + set);
    EXPECT_EQ(all.dims, one.dims) << set;
    EXPECT_EQ(all.values, one.values) << set;
  }
  EXPECT_EQ(results::ReadHdf5StringAttribute(Path("run3.h5"), "/campaign_0001", "flight"), "c1-r3");
  // Usage.
  for (const std::string& args : {s + " --all-runs --run 2 --out '" + Path("x.h5") + "'", s + " --all-runs",
                                  s + " --all-runs --out '" + Path("x.csv") + "'", s}) {
    const testing::CliResult r = Vodoe("simulate " + args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.err;
    EXPECT_EQ(testing::CountLines(r.err), 1) << r.err;
  }
}

TEST_F(ScoreCli, TheTrueModelsScoreZeroErrorInEveryTableAndFormat) {
  WriteFlightsAndTrueModels();
  const std::string args = "score '" + Path("all.h5") + "' '" + Path("models.json") + "'";
  const testing::CliResult csv = Vodoe(args + " --format csv --order 3");
  ASSERT_EQ(csv.status, 0) << csv.err;
  int pooled = 0;
  std::istringstream in(csv.out);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("quantity,method,input,cell,truth,mean,bias,sd,rmse,n,", 0), 0u) << line;
  for (; std::getline(in, line);) {
    std::vector<std::string> c;
    std::stringstream cells(line);
    for (std::string x; std::getline(cells, x, ',');) c.push_back(x);
    ASSERT_GE(c.size(), 10u) << line;
    EXPECT_EQ(c[1], "truth");
    if (!c[3].empty()) continue;
    ++pooled;
    // Every flight counted: used, or left out as the runner leaves flights out (a Σe 5 % off its
    // residuals' power on these short flights is "not noise-consistent", dropped_failed).
    EXPECT_EQ(std::stoi(c[9]) + std::stoi(c[15]) + std::stoi(c[16]), 8) << line;
    EXPECT_GE(std::stoi(c[9]), 1) << line;
    if (c[0] == "rel_h2_error" || c[0] == "rel_h2_noise_error" || c[0] == "rel_freq_error" || c[0].rfind("eig_abs", 0) == 0) {
      EXPECT_LT(std::abs(std::stod(c[6])), 1e-6) << line;  // the bias of the truth against itself
    }
  }
  EXPECT_EQ(pooled, 11);  // eig_abs_1..3, four relative errors, dsigma_B, sigma_G1..3_max
  const testing::CliResult json = Vodoe(args + " --table flights --format json");
  ASSERT_EQ(json.status, 0) << json.err;
  const nlohmann::json rows = nlohmann::json::parse(json.out);
  ASSERT_EQ(rows.size(), 8u);
  EXPECT_EQ(rows[0]["flight"], "c0-r1");
  EXPECT_EQ(rows[0]["ok"], 1);
  EXPECT_EQ(rows[0]["truth_known"], 1);
  EXPECT_LT(rows[7]["rel_h2_error"].get<double>(), 1e-6);
  EXPECT_GT(rows[7]["E_abs_x"].get<double>(), 0.0);
  const testing::CliResult table = Vodoe(args);
  ASSERT_EQ(table.status, 0) << table.err;
  EXPECT_EQ(table.out.rfind("vodoe score: 8 models of 8 flights (of 8 in " + Path("all.h5") +
                                "), 1 method x input, 0 identifications failed\n",
                            0),
            0u)
      << table.out;
  ASSERT_EQ(Vodoe(args + " --format csv --out '" + Path("bias.csv") + "'").status, 0);
  EXPECT_EQ(testing::ReadWholeFile(Path("bias.csv")), Vodoe(args + " --format csv").out);
}

TEST_F(ScoreCli, BadInputIsOneLineNamingTheFlightAndTheReasonAndNothingIsWritten) {
  WriteFlightsAndTrueModels();
  nlohmann::json good = nlohmann::json::parse(testing::ReadWholeFile(Path("models.json")));
  const auto with = [&](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json m = good;
    edit(m);
    return m.dump();
  };
  const std::string where = "'" + Path("bad.json") + "', models[";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {with([](nlohmann::json& m) { m["models"][2]["flight"] = "c7-r1"; }),
       "vodoe score: error: The models file " + where + "2] names the flight c7-r1, which the flight file '" +
           Path("all.h5") + "' does not hold (it holds 8 flights, c0-r1 … c1-r4)."},
      {with([](nlohmann::json& m) { m["models"][5]["B"] = nlohmann::json::array({{1.0, 2.0}}); }),
       "vodoe score: error: In " + where + "5], flight c1-r2: the identified B is 1 x 2; it must be 3 x 3 (states x inputs)"},
      {with([](nlohmann::json& m) { m["models"][1]["A"][0][1] = "nan"; }),
       "vodoe score: error: In " + where + "1], flight c0-r2: the identified A holds nan at row 0, column 1 (0-based); every "
       "value must be finite"},
      {with([](nlohmann::json& m) { m["models"][3]["innovation_cov"][0][0] = -1.0; }),
       "vodoe score: error: In " + where + "3], flight c0-r4: the identified innovation covariance is not positive definite"},
      {"{\"format\": \"vodoe-models\", \"models\": [",
       "vodoe score: error: The models file '" + Path("bad.json") + "' is not JSON: "},
      {with([](nlohmann::json& m) { m["models"].push_back(m["models"][0]); }),
       "vodoe score: error: In " + where + "8], flight c0-r1 has a second model by truth from vo_position (the first is " +
           where + "0]); give one model per flight, method and input."},
  };
  for (const auto& [text, expected] : cases) {
    testing::WriteFile(Path("bad.json"), text);
    const testing::CliResult r =
        Vodoe("score '" + Path("all.h5") + "' '" + Path("bad.json") + "' --out '" + Path("never.csv") + "'");
    EXPECT_EQ(r.status, 1) << expected;
    EXPECT_EQ(testing::CountLines(r.err), 1) << r.err;
    EXPECT_EQ(r.err.rfind(expected, 0), 0u) << "got:      " << r.err << "expected: " << expected;
    EXPECT_FALSE(fs::exists(Path("never.csv")));
  }
  const testing::CliResult not_flights = Vodoe("score '" + Path("models.json") + "' '" + Path("models.json") + "'");
  EXPECT_EQ(not_flights.status, 1);
  EXPECT_EQ(not_flights.err, "vodoe score: error: The flight file '" + Path("models.json") + "' cannot be opened as an HDF5 file.\n");
  for (const std::string& args : {std::string("'") + Path("all.h5") + "'", "'" + Path("all.h5") + "' '" + Path("models.json") +
                                  "' --table runs", "'" + Path("all.h5") + "' '" + Path("models.json") + "' --order -1"}) {
    const testing::CliResult r = Vodoe("score " + args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.err;
    EXPECT_EQ(testing::CountLines(r.err), 1) << r.err;
  }
}

TEST_F(ScoreCli, KeepSeriesKeepsTheSeriesTheRunAnalysedWithTheirUnits) {
  const std::string s = "'" + Path("s.yaml") + "'";
  const testing::CliResult run =
      Vodoe("run " + s + " --out '" + Path("out") + "' --replicates 2 --threads 2 --no-report --keep-series");
  ASSERT_EQ(run.status, 0) << run.err;
  ASSERT_EQ(Vodoe("simulate " + s + " --all-runs --replicates 2 --out '" + Path("all.h5") + "'").status, 0);
  const std::string results = Path("out/results.h5");
  EXPECT_EQ(results::ReadHdf5StringAttribute(results, "/series", "format"), "vodoe-series");
  for (int c = 0; c < 2; ++c) {
    for (int r = 1; r <= 4; ++r) {
      const std::string flight = "/series/c" + std::to_string(c) + "-r" + std::to_string(r);
      const std::string group = "/" + results::FlightGroupName(c, r) + "/vo/";
      for (const auto& [kept, flown] : std::vector<std::pair<std::string, std::string>>{
               {"vo_error", "error"}, {"vo_position", "position"}, {"true_position", "truth"}, {"t", "t"}}) {
        const results::Hdf5Dataset a = results::ReadHdf5Dataset(results, flight + "/" + kept);
        const results::Hdf5Dataset b = results::ReadHdf5Dataset(Path("all.h5"), group + flown);
        EXPECT_EQ(a.dims, b.dims) << flight << "/" << kept;
        EXPECT_EQ(a.values, b.values) << flight << "/" << kept;
        EXPECT_EQ(results::ReadHdf5StringAttribute(results, flight + "/" + kept, "units"), kept == "t" ? "s" : "m");
      }
    }
  }
  // The rest of the file is as without the series: the report and the exports read it.
  EXPECT_EQ(Vodoe("export '" + results + "' --table bias").status, 0);
  EXPECT_EQ(Vodoe("report '" + results + "' --out '" + Path("report") + "'").status, 0);
}

}  // namespace
}  // namespace vodoe
