// Tests of the export tables: the runs table holds every per-flight dataset of the file
// (including one the store does not know of), the levels of each flight's run and values equal
// to the stored doubles; the anova table has each source, Error and Total row; CSV quotes what
// needs quoting and JSON parses back to the same numbers.
#include "results/table_export.h"

#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>
#include <hdf5.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "results/campaign_store.h"
#include "results/synthetic_campaign.h"

namespace vodoe::results {
namespace {

namespace fs = std::filesystem;

std::size_t ColumnIndex(const ExportTable& t, const std::string& name) {
  for (std::size_t i = 0; i < t.columns.size(); ++i)
    if (t.columns[i] == name) return i;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

double Number(const ExportCell& c) {
  if (const auto* d = std::get_if<double>(&c)) return *d;
  if (const auto* i = std::get_if<long long>(&c)) return static_cast<double>(*i);
  ADD_FAILURE() << "not a number";
  return 0.0;
}

class TableExportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("vodoe_export_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    path_ = (dir_ / "results.h5").string();
    results_ = testing::MakeCampaign(testing::TwoLevelDesign({"height", "yf", "light"}), 2,
                                      [](doe::FlightResult& f, const doe::DesignRun& run) {
                                        for (int a = 0; a < doe::kAxes; ++a) {
                                          f.noise[a].truth_known = true;
                                          f.noise[a].truth.n = 1e-3 * (1 + run.levels[0].level_index);
                                          f.noise[a].fit.n = f.noise[a].truth.n * (1.0 + 0.01 * (f.run + a + f.campaign));
                                          f.noise[a].fit.k = 0.1 / 3.0 + f.run;  // not a short decimal
                                          f.noise[a].truth.k = 0.03;
                                        }
                                        f.ident.dsigma_B = 0.5 * f.run;
                                        f.ident.e_max = 1.0 + f.run;
                                      });
    results_.flights[1].status = "wall collision, \"early\"";
    results_.flights[0].noise[0].se.r = std::nan("");
    testing::AddAnova(results_);
    WriteCampaignHdf5(path_, results_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
  std::string path_;
  doe::CampaignResults results_;
};

TEST_F(TableExportTest, RunsHoldEveryFlightDatasetWithItsLevels) {
  const ExportTable t = ExportRunsTable(path_);
  ASSERT_EQ(t.rows.size(), results_.flights.size());
  ASSERT_GE(t.columns.size(), 6u);
  EXPECT_EQ(t.columns[0], "campaign");
  EXPECT_EQ(t.columns[1], "run");
  EXPECT_EQ(t.columns[4], "height");
  EXPECT_EQ(t.columns[5], "yf");
  const std::size_t fit_k_y = ColumnIndex(t, "noise/fit[y][K]"), fit_n_z = ColumnIndex(t, "noise/fit[z][N]"),
                    known = ColumnIndex(t, "noise/truth_known[x]"), dsigma = ColumnIndex(t, "ident/dsigma_B"),
                    status = ColumnIndex(t, "status");
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const doe::FlightResult& f = results_.flights[i];
    EXPECT_EQ(Number(t.rows[i][0]), f.campaign);
    EXPECT_EQ(Number(t.rows[i][1]), f.run);
    const doe::DesignRun& run = results_.design.runs[static_cast<std::size_t>(f.run - 1)];
    EXPECT_EQ(Number(t.rows[i][4]), run.levels[0].value);
    EXPECT_EQ(std::get<std::string>(t.rows[i][5]), run.levels[1].label);
    EXPECT_EQ(Number(t.rows[i][fit_k_y]), f.noise[1].fit.k);  // bit for bit
    EXPECT_EQ(Number(t.rows[i][fit_n_z]), f.noise[2].fit.n);
    EXPECT_EQ(Number(t.rows[i][known]), 1.0);
    EXPECT_EQ(Number(t.rows[i][dsigma]), f.ident.dsigma_B);
    EXPECT_EQ(std::get<std::string>(t.rows[i][status]), f.status);
  }
  // Ragged data is not a per-flight column.
  for (const std::string& c : t.columns) EXPECT_EQ(c.find("allan/"), std::string::npos) << c;
}

TEST_F(TableExportTest, RunsPickUpADatasetTheStoreDoesNotKnow) {
  // What another part of vodoe (or a user) adds under /flights appears without code here.
  {
    const hid_t file = H5Fopen(path_.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    const hsize_t dims[2] = {results_.flights.size(), 3};
    std::vector<double> ate(results_.flights.size() * 3);
    for (std::size_t i = 0; i < ate.size(); ++i) ate[i] = 0.25 * static_cast<double>(i);
    const hid_t space = H5Screate_simple(2, dims, nullptr);
    const hid_t set = H5Dcreate2(file, "/flights/user_metric", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, ate.data()), 0);
    H5Dclose(set);
    H5Sclose(space);
    H5Fclose(file);
  }
  const ExportTable t = ExportRunsTable(path_);
  const std::size_t c = ColumnIndex(t, "user_metric[2]");
  for (std::size_t i = 0; i < t.rows.size(); ++i) EXPECT_EQ(Number(t.rows[i][c]), 0.25 * static_cast<double>(3 * i + 2));
}

TEST_F(TableExportTest, AnovaHasEverySourceThenErrorAndTotal) {
  const ExportTable t = ExportAnovaTable(results_);
  EXPECT_EQ(t.columns, (std::vector<std::string>{"campaign", "response", "model", "transform", "source", "ss", "df", "ms",
                                                  "F", "p", "lambda"}));
  std::size_t expected = 0;
  for (const auto& c : results_.anova)
    for (const auto& r : c.responses)
      if (r.ok) expected += r.sources.size() + 2;
  ASSERT_EQ(t.rows.size(), expected);
  ASSERT_GT(expected, 0u);
  const doe::ResponseAnova& first = results_.anova[0].responses[0];
  EXPECT_EQ(std::get<std::string>(t.rows[0][1]), first.response);
  EXPECT_EQ(std::get<std::string>(t.rows[0][2]), "2way");
  EXPECT_EQ(std::get<std::string>(t.rows[0][3]), "none");
  EXPECT_EQ(std::get<std::string>(t.rows[0][4]), first.sources[0].name);
  EXPECT_EQ(Number(t.rows[0][8]), first.sources[0].f);
  const auto& error_row = t.rows[first.sources.size()];
  const auto& total_row = t.rows[first.sources.size() + 1];
  EXPECT_EQ(std::get<std::string>(error_row[4]), "Error");
  EXPECT_EQ(Number(error_row[5]), first.residual.ss);
  EXPECT_EQ(std::get<std::string>(total_row[4]), "Total");
  EXPECT_EQ(Number(total_row[5]), first.total.ss);
  EXPECT_EQ(Number(total_row[6]), 7.0);  // 8 runs − 1
}

TEST_F(TableExportTest, CsvQuotesAndJsonRoundTripsTheDoubles) {
  const ExportTable t = ExportRunsTable(path_);
  std::ostringstream csv, json;
  WriteTableCsv(t, csv);
  EXPECT_NE(csv.str().find(",\"wall collision, \"\"early\"\"\","), std::string::npos);
  WriteTableJson(t, json);
  const nlohmann::json rows = nlohmann::json::parse(json.str());
  ASSERT_EQ(rows.size(), t.rows.size());
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    EXPECT_EQ(rows[i]["noise/fit[x][K]"].get<double>(), results_.flights[i].noise[0].fit.k);
    EXPECT_EQ(rows[i]["status"].get<std::string>(), results_.flights[i].status);
    // NaN (a standard error at a bound) is null.
    EXPECT_EQ(rows[i]["noise/se[x][R]"].is_null(), i == 0) << i;
  }
}

TEST_F(TableExportTest, TablesNotYetBuiltAreNamedErrors) {
  // The models table needs the scenario the campaign was simulated from; this file's is not one.
  EXPECT_THROW(ExportNamedTable(path_, "models"), std::invalid_argument);
  EXPECT_THROW(ExportNamedTable(path_, "cv"), std::invalid_argument);
  EXPECT_THROW(ExportNamedTable(path_, "other"), std::invalid_argument);
  EXPECT_EQ(ExportNamedTable(path_, "bias").columns.size(), 17u);  // 10, the five error quantiles, the two dropped counts
}

}  // namespace
}  // namespace vodoe::results
