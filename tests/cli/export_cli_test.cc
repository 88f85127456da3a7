// End-to-end tests of `vodoe export`: on the results of a small `vodoe run`, every table the
// file holds, in CSV and JSON, is read back by pandas and compared number by number with the
// HDF5 datasets read by h5py (tests/cli/export_readback.py); tables the file does not hold and
// bad options are one-line errors.
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_test_support.h"
#include "doe/small_campaign.h"

namespace vodoe {
namespace {

using testing::ReadWholeFile;
using testing::RunVodoe;
using testing::ScratchDir;
using testing::WriteFile;

// Debian's interpreter, which python3-pandas and python3-h5py (scripts/install-deps.sh) serve.
constexpr const char* kPython = "/usr/bin/python3";

class ExportCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ScratchDir(std::string("export_cli_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    WriteFile(dir_ + "/small.yaml", testing::kSmallCampaignYaml);
  }
  std::string Results() const { return dir_ + "/out/results.h5"; }
  void RunCampaign() const {
    const auto r = RunVodoe("run '" + dir_ + "/small.yaml' --replicates 2 --no-report --out '" + dir_ + "/out'", dir_);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  std::string dir_;
};

TEST_F(ExportCli, EveryTableReadByPandasEqualsTheHdf5Datasets) {
  RunCampaign();
  for (const std::string table : {"runs", "anova", "bias", "models", "cv", "interpolation"}) {
    for (const std::string format : {"csv", "json"}) {
      const auto r = RunVodoe("export '" + Results() + "' --table " + table + " --format " + format + " --out '" + dir_ +
                                  "/" + table + "." + format + "'",
                              dir_);
      ASSERT_EQ(r.status, 0) << table << " " << format << ": " << r.err;
      EXPECT_EQ(r.out, "");
    }
  }
  const std::string log = dir_ + "/readback.log";
  const std::string cmd = std::string(kPython) + " '" + VODOE_SOURCE_DIR + "/tests/cli/export_readback.py' '" + Results() +
                          "' '" + dir_ + "' >'" + log + "' 2>&1";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(status, 0) << ReadWholeFile(log);
  EXPECT_NE(ReadWholeFile(log).find("ok: 8 flights"), std::string::npos) << ReadWholeFile(log);
}

TEST_F(ExportCli, StandardOutputByDefaultAndJsonIsAnArrayOfObjects) {
  RunCampaign();
  const auto csv = RunVodoe("export '" + Results() + "' --table runs", dir_);
  ASSERT_EQ(csv.status, 0) << csv.err;
  EXPECT_EQ(csv.out.rfind("campaign,run,design_point,replicate,height,tav,", 0), 0u) << csv.out.substr(0, 200);
  EXPECT_EQ(testing::CountLines(csv.out), 9);  // header + 8 flights
  const auto json = RunVodoe("export '" + Results() + "' --table bias --format json", dir_);
  ASSERT_EQ(json.status, 0) << json.err;
  const nlohmann::json rows = nlohmann::json::parse(json.out);
  ASSERT_TRUE(rows.is_array());
  ASSERT_FALSE(rows.empty());
  for (const auto& row : rows) {
    for (const char* key : {"quantity", "method", "input", "cell", "truth", "mean", "bias", "sd", "rmse", "n"}) {
      EXPECT_TRUE(row.contains(key)) << key;
    }
    EXPECT_TRUE(row["input"].is_null());
  }
}

TEST_F(ExportCli, TablesNotHeldAndBadOptionsAreOneLineErrors) {
  RunCampaign();
  const auto models = RunVodoe("export '" + Results() + "' --table models", dir_);
  ASSERT_EQ(models.status, 0) << models.err;
  EXPECT_EQ(models.out.rfind("response,yf,term,cell,truth,mean,bias,rmse,selected_rate,truth_in_model,", 0), 0u)
      << models.out.substr(0, 200);
  EXPECT_NE(models.out.find(",(prediction),"), std::string::npos);
  const auto cv = RunVodoe("export '" + Results() + "' --table cv --folds 2 --format json", dir_);
  ASSERT_EQ(cv.status, 0) << cv.err;
  const nlohmann::json rows = nlohmann::json::parse(cv.out);
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows[0]["family"], "parametric");
  EXPECT_EQ(rows[1]["scheme"], "kfold");
  EXPECT_EQ(rows[1]["k"], 2);
  bool predictor = false;
  for (const auto& row : rows) predictor = predictor || (row["family"] == "predictor" && row["scheme"] == "flight");
  EXPECT_TRUE(predictor) << cv.out.substr(0, 400);
  const auto interpolation = RunVodoe("export '" + Results() + "' --table interpolation --threshold 0", dir_);
  ASSERT_EQ(interpolation.status, 0) << interpolation.err;
  EXPECT_EQ(interpolation.out.rfind("method,input,basis,tav,held_out,campaigns,predictor_stable,predictor_stable_rate,", 0), 0u)
      << interpolation.out.substr(0, 200);
  const auto threshold = RunVodoe("export '" + Results() + "' --table interpolation --threshold -1", dir_);
  EXPECT_EQ(threshold.status, 2);
  EXPECT_NE(threshold.err.find("--threshold must be >= 0"), std::string::npos) << threshold.err;
  const auto folds = RunVodoe("export '" + Results() + "' --table cv --folds 1", dir_);
  EXPECT_EQ(folds.status, 2);
  EXPECT_NE(folds.err.find("--folds must be at least 2, not 1"), std::string::npos) << folds.err;
  const auto rule = RunVodoe("export '" + Results() + "' --table models --select 'q<1'", dir_);
  EXPECT_EQ(rule.status, 2);
  EXPECT_EQ(testing::CountLines(rule.err), 1) << rule.err;
  const auto bad = RunVodoe("export '" + Results() + "' --table nope", dir_);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--table must be one of runs, anova, bias, models, cv, interpolation, not 'nope'"), std::string::npos) << bad.err;
  const auto none = RunVodoe("export '" + Results() + "'", dir_);
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("give the table to export with --table"), std::string::npos) << none.err;
  const auto missing = RunVodoe("export '" + dir_ + "/nothing.h5' --table runs", dir_);
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("does not exist"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace vodoe
