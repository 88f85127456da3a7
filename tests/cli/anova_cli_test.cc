// End-to-end tests of `vodoe anova` and `vodoe regress` (in-process, through RunVodoe): the JSON
// layout of the issue, agreement with the committed car::Anova and lm fixtures, the thesis'
// error d.f. on the unreplicated 2^4, and one-line errors naming the row, term or factor.
#include <cmath>
#include <map>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "test_paths.h"

namespace vodoe::cli {
namespace {

using ::testing::HasSubstr;
constexpr double kRelativeTolerance = 1e-9;
const std::string kFixtures = vodoe::testing::FixturePath("");

struct Result {
  int status;
  std::string out, err;
};

Result Vodoe(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int status = RunVodoe(args, out, err);
  return {status, out.str(), err.str()};
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = std::string(vodoe::testing::BuildDir()) + "/anova_cli_" + name;
  std::ofstream(path) << text;
  return path;
}

// source -> {ss, F, p} of car's type-3 table for fixture `id`.
std::map<std::string, std::vector<double>> CarType3(int id) {
  char name[64];
  std::snprintf(name, sizeof name, "anova/car_%02d.csv", id);
  std::ifstream in = vodoe::testing::OpenForReading(vodoe::testing::Fixture(name));
  std::string line;
  std::getline(in, line);
  std::map<std::string, std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream s(line);
    std::string x;
    while (std::getline(s, x, ',')) f.push_back(x);
    if (f[0] != "3") continue;
    rows[f[1]] = {std::stod(f[2]), f[4] == "NA" ? NAN : std::stod(f[4]), f[5] == "NA" ? NAN : std::stod(f[5])};
  }
  return rows;
}

void ExpectRelative(double value, double expected, const std::string& what) {
  EXPECT_NEAR(value, expected, kRelativeTolerance * std::abs(expected)) << what;
}

TEST(AnovaCliTest, JsonHasTheIssueLayoutAndMatchesCarOnTheUnreplicatedTwoToTheFour) {
  const Result r = Vodoe({"anova", "--csv", kFixtures + "anova/data_06.csv", "--response", "y", "--factors", "A,B,C,D",
                        "--model", "2way", "--sstype", "3", "--format", "json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::ordered_json::parse(r.out);
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"sources", "error", "total", "residuals"}));
  std::vector<std::string> source_keys;
  for (const auto& [k, v] : j["sources"][0].items()) source_keys.push_back(k);
  EXPECT_EQ(source_keys, (std::vector<std::string>{"name", "ss", "df", "ms", "F", "p"}));
  EXPECT_EQ(j["error"]["df"], 5);
  EXPECT_EQ(j["total"]["df"], 15);
  EXPECT_EQ(j["residuals"].size(), 16u);
  ASSERT_EQ(j["sources"].size(), 10u);
  EXPECT_EQ(j["sources"][4]["name"], "A*B");
  const auto car = CarType3(6);
  for (const auto& s : j["sources"]) {
    const auto& row = car.at(s["name"].get<std::string>());
    ExpectRelative(s["ss"], row[0], "ss " + s["name"].get<std::string>());
    ExpectRelative(s["F"], row[1], "F " + s["name"].get<std::string>());
    ExpectRelative(s["p"], row[2], "p " + s["name"].get<std::string>());
  }
  ExpectRelative(j["error"]["ss"], car.at("Error")[0], "error ss");
  const Result main = Vodoe({"anova", "--csv", kFixtures + "anova/data_06.csv", "--response", "y", "--factors",
                           "A,B,C,D", "--model", "main", "--format", "json"});
  ASSERT_EQ(main.status, 0) << main.err;
  EXPECT_EQ(nlohmann::json::parse(main.out)["error"]["df"], 11);
}

TEST(AnovaCliTest, DiagnosticsAddNormalityNormalPlotAndMeans) {
  const std::vector<std::string> args = {"anova", "--csv", kFixtures + "anova/data_07.csv", "--response", "y", "--factors",
                           "A,B,C,D", "--model", "2way", "--diagnostics", "--format", "json"};
  const Result r = Vodoe(args);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["normal_plot"]["points"].size(), 80u);
  EXPECT_GT(j["normality"]["p"].get<double>(), 0.0);
  ASSERT_EQ(j["means"].size(), 4u);
  const auto& m = j["means"][0]["means"];
  EXPECT_NEAR(j["means"][0]["variation"].get<double>(), m[1].get<double>() - m[0].get<double>(), 1e-15);
}

TEST(AnovaCliTest, TableFormatListsSourcesErrorAndTotal) {
  const Result r = Vodoe({"anova", "--csv", kFixtures + "anova/data_03.csv", "--response", "y", "--factors", "A,B,C",
                        "--model", "full"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("Type III"));
  EXPECT_THAT(r.out, HasSubstr("A*B*C"));
  EXPECT_THAT(r.out, HasSubstr("Error"));
  EXPECT_THAT(r.out, HasSubstr("Total"));
}

TEST(AnovaCliTest, NanResponseIsReportedWithFileLineAndRow) {
  const std::string csv = WriteTemp("nan.csv", "A,B,y\n1,x,1.0\n2,x,2.0\n1,y,NaN\n2,y,4.0\n1,x,1.5\n");
  const Result r = Vodoe({"anova", "--csv", csv, "--response", "y", "--factors", "A,B"});
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.err, HasSubstr(":4: the response 'y' is NaN in data row 3"));
}

TEST(AnovaCliTest, InestimableTermOneLevelFactorAndNoErrorDfAreOneLineErrors) {
  const std::string empty_cell = WriteTemp("cell.csv", "A,B,y\n1,1,1\n1,2,2\n2,1,3\n1,1,4\n1,2,5\n2,1,6\n");
  Result r = Vodoe({"anova", "--csv", empty_cell, "--response", "y", "--factors", "A,B", "--model", "full"});
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.err, HasSubstr("Term 'A*B' cannot be estimated"));
  const std::string one_level = WriteTemp("level.csv", "A,light,y\n1,on,1\n2,on,2\n1,on,4\n2,on,3\n");
  r = Vodoe({"anova", "--csv", one_level, "--response", "y", "--factors", "A,light"});
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.err, HasSubstr("Factor 'light' has only one level"));
  r = Vodoe({"anova", "--csv", kFixtures + "anova/data_06.csv", "--response", "y", "--factors", "A,B,C,D", "--model",
           "full"});
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.err, HasSubstr("no degrees of freedom are left for the error"));
  r = Vodoe({"anova", "--csv", kFixtures + "anova/data_06.csv", "--response", "y", "--factors", "A,B", "--sstype", "4"});
  EXPECT_EQ(r.status, 2);
}

TEST(AnovaCliTest, CovariateOptionTurnsANumericColumnIntoOneDegreeOfFreedom) {
  const Result r = Vodoe({"anova", "--csv", kFixtures + "anova/data_05.csv", "--response", "y", "--factors", "A,B,C",
                        "--covariates", "B", "--format", "json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["sources"][1]["name"], "B");
  EXPECT_EQ(j["sources"][1]["df"], 1);
}

TEST(RegressCliTest, JsonFitMatchesRLm) {
  const Result r = Vodoe({"regress", "--csv", kFixtures + "regression/data.csv", "--response", "y", "--terms",
                        "x1,x2,x3", "--format", "json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  std::ifstream in = vodoe::testing::OpenForReading(vodoe::testing::Fixture("regression/lm.csv"));
  std::string line;
  std::getline(in, line);
  for (int k = 0; std::getline(in, line); ++k) {
    std::vector<std::string> f;
    std::stringstream s(line);
    std::string x;
    while (std::getline(s, x, ',')) f.push_back(x);
    EXPECT_EQ(j["coefficients"][k]["name"], f[0]);
    ExpectRelative(j["coefficients"][k]["estimate"], std::stod(f[1]), f[0] + " estimate");
    ExpectRelative(j["coefficients"][k]["se"], std::stod(f[2]), f[0] + " se");
    ExpectRelative(j["coefficients"][k]["p"], std::stod(f[4]), f[0] + " p");
  }
}

TEST(RegressCliTest, ByFitsEachGroupAndSelectKeepsTheLargestF) {
  const Result r = Vodoe({"regress", "--csv", kFixtures + "regression/data.csv", "--response", "y", "--terms", "x2,x3",
                        "--by", "x1", "--format", "json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["by"], "x1");
  ASSERT_EQ(j["groups"].size(), 2u);
  EXPECT_EQ(j["groups"][0]["fit"]["n"], 8);
  const Result s = Vodoe({"regress", "--csv", kFixtures + "anova/data_07.csv", "--response", "y", "--terms", "B,C,D",
                        "--select", "top1", "--format", "json"});
  ASSERT_EQ(s.status, 0) << s.err;
  EXPECT_EQ(nlohmann::json::parse(s.out)["selected"].size(), 1u);
  const Result bad = Vodoe({"regress", "--csv", kFixtures + "regression/data.csv", "--response", "y", "--terms", "x2",
                          "--select", "maybe"});
  EXPECT_EQ(bad.status, 2);
}

}  // namespace
}  // namespace vodoe::cli
