// End-to-end checks of `vodoe ident`: the JSON has the documented keys, its eigenvalues and
// singular values agree with SLICOT's on the committed fixture, --no-feedthrough gives D = 0,
// and bad input (too few samples, an input that is not persistently exciting, an order not
// below the block rows, NaN) gives one clear line and a non-zero exit.
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_test_support.h"
#include "test_paths.h"

namespace {

using vodoe::testing::CountLines;
using vodoe::testing::RunVodoe;
using vodoe::testing::ScratchDir;
using vodoe::testing::WriteFile;

constexpr double kSlicotAgreement = 1e-9;  // same projection as SLICOT IB01AD (tests/fixtures/subspace)

const std::string kFixture = vodoe::testing::FixturePath("subspace/noisy_3x3_n3");

// A CSV of `samples` rows: white inputs u1..u3, outputs of a first-order system plus noise.
std::string SyntheticCsv(int samples, bool duplicate_input = false, int nan_row = -1) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::ostringstream csv;
  csv.precision(17);
  csv << "t,u1,u2,u3,y1,y2,y3\n";
  double x[3] = {0, 0, 0};
  for (int t = 0; t < samples; ++t) {
    double u[3] = {normal(rng), normal(rng), normal(rng)};
    if (duplicate_input) u[2] = 2.0 * u[0];
    csv << t;
    for (double v : u) csv << "," << v;
    for (int i = 0; i < 3; ++i) {
      const double y = x[i] + 0.05 * normal(rng);
      if (t == nan_row && i == 1) {
        csv << ",nan";
      } else {
        csv << "," << y;
      }
    }
    csv << "\n";
    for (int i = 0; i < 3; ++i) x[i] = 0.7 * x[i] + u[i];
  }
  return csv.str();
}

TEST(IdentCliTest, JsonHasTheDocumentedKeysAndAgreesWithSlicot) {
  const auto r = RunVodoe("ident --csv '" + kFixture + ".csv' --inputs u1,u2,u3 --outputs y1,y2,y3 --order 3 "
                          "--block-rows 10 --no-feedthrough --format json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"A", "B", "C", "D", "K", "innovation_cov", "singular_values", "eig_A", "characteristics"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  for (const char* key : {"dsigma_B", "sigma_G_max", "e_max"}) EXPECT_TRUE(j["characteristics"].contains(key)) << key;
  EXPECT_EQ(j["A"].size(), 3u);
  EXPECT_EQ(j["characteristics"]["sigma_G_max"].size(), 3u);
  for (const auto& row : j["D"])
    for (const auto& v : row) EXPECT_EQ(v.get<double>(), 0.0);
  // The SLICOT peer's eigenvalues and singular values (D does not enter A or the projection).
  std::ifstream peer = vodoe::testing::OpenForReading(kFixture + ".slicot.txt");
  std::string line;
  std::vector<std::pair<double, double>> eig;
  std::vector<double> sv;
  while (std::getline(peer, line)) {
    std::istringstream ss(line);
    std::string key;
    ss >> key;
    if (key == "eig") {
      double re, im;
      ss >> re >> im;
      eig.emplace_back(re, im);
    } else if (key == "sv") {
      double v;
      while (ss >> v) sv.push_back(v);
    }
  }
  ASSERT_EQ(eig.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const double re = j["eig_A"][i][0], im = j["eig_A"][i][1];
    EXPECT_LT(std::hypot(re - eig[i].first, im - eig[i].second), kSlicotAgreement) << i;
    EXPECT_NEAR(j["singular_values"][i].get<double>(), sv[i], kSlicotAgreement * sv[i]) << i;
  }
  // The identified innovation model has a stable predictor.
  EXPECT_LT(j["predictor_spectral_radius"].get<double>(), 1.0);
}

TEST(IdentCliTest, AutomaticOrderAndBothMethodsRun) {
  const std::string dir = ScratchDir("ident_auto");
  const std::string csv = dir + "/data.csv";
  WriteFile(csv, SyntheticCsv(1500));
  for (const char* method : {"po-moesp", "moesp"}) {
    const auto r = RunVodoe("ident --csv '" + csv + "' --inputs u1,u2,u3 --outputs y1,y2,y3 --method " + method +
                            " --block-rows 6 --format json");
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["order"].get<int>(), 3) << method;
    EXPECT_TRUE(j["order_automatic"].get<bool>());
    EXPECT_EQ(j["method"].get<std::string>(), method);
  }
  const auto table = RunVodoe("ident --csv '" + csv + "' --inputs u1,u2,u3 --outputs y1,y2,y3 --block-rows 6");
  ASSERT_EQ(table.status, 0) << table.err;
  EXPECT_NE(table.out.find("eigenvalues of A"), std::string::npos);
}

struct BadCase {
  const char* name;
  std::string csv;
  std::string extra;
  std::string expected;  // a phrase the one error line must contain
};

TEST(IdentCliTest, BadInputGivesOneClearLineAndNonZeroExit) {
  const std::string dir = ScratchDir("ident_bad");
  const BadCase cases[] = {
      {"few", SyntheticCsv(60), "--block-rows 10", "samples are too few for 10 block rows"},
      {"rank", SyntheticCsv(800, /*duplicate_input=*/true), "--block-rows 5", "not persistently exciting"},
      {"order", SyntheticCsv(800), "--block-rows 5 --order 5", "--order 5 is not below --block-rows 5"},
      {"nan", SyntheticCsv(800, false, /*nan_row=*/41), "--block-rows 5", "output column 'y2'"},
  };
  for (const BadCase& c : cases) {
    const std::string csv = dir + "/" + c.name + ".csv";
    WriteFile(csv, c.csv);
    const auto r = RunVodoe("ident --csv '" + csv + "' --inputs u1,u2,u3 --outputs y1,y2,y3 " + c.extra);
    EXPECT_NE(r.status, 0) << c.name;
    EXPECT_EQ(CountLines(r.err), 1) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.name << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.name;
  }
  // The NaN line names the file line too (header is line 1, data row 41 is line 43).
  const auto nan = RunVodoe("ident --csv '" + dir + "/nan.csv' --inputs u1,u2,u3 --outputs y1,y2,y3 --block-rows 5");
  EXPECT_NE(nan.err.find("nan.csv:43"), std::string::npos) << nan.err;
}

}  // namespace

namespace {

// Two outputs of a one-input system that are one: y2 = y1, so the residuals of the model have a
// singular covariance and there is no noise model to fit.
std::string PartlyNoiseFreeCsv(int samples) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::ostringstream csv;
  csv.precision(17);
  csv << "u,y1,y2\n";
  double x = 0.0;
  for (int t = 0; t < samples; ++t) {
    const double u = normal(rng);
    const double y = x + 0.05 * normal(rng);
    csv << u << "," << y << "," << y << "\n";
    x = 0.8 * x + u;
  }
  return csv.str();
}

TEST(IdentCliTest, NoiseModelIsTheCovarianceOfTheResidualsAndItsChecksAreReported) {
  const std::string csv = ScratchDir("ident_noise_checks") + "/data.csv";
  WriteFile(csv, SyntheticCsv(2000));
  const auto r = RunVodoe("ident --csv '" + csv + "' --inputs u1,u2,u3 --outputs y1,y2,y3 --order 3 --block-rows 8 "
                          "--no-feedthrough --format json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const nlohmann::json& n = j.at("noise_model");
  EXPECT_EQ(n.at("route"), "prediction-error");
  EXPECT_TRUE(n.at("available").get<bool>());
  EXPECT_TRUE(n.at("consistent").get<bool>());
  for (const auto& ratio : n.at("innovation_cov_ratio")) EXPECT_NEAR(ratio.get<double>(), 1.0, 1e-8);
  ASSERT_EQ(n.at("ljung_box_p").size(), 3u);
  ASSERT_EQ(n.at("input_correlation_p").size(), 3u);
  EXPECT_EQ(j.at("predictor_x0").size(), 3u);
  // The table says the same in words.
  const auto t = RunVodoe("ident --csv '" + csv + "' --inputs u1,u2,u3 --outputs y1,y2,y3 --order 3 --block-rows 8 "
                          "--no-feedthrough");
  ASSERT_EQ(t.status, 0) << t.err;
  EXPECT_NE(t.out.find("innovation covariance / residual power per output: 1 1 1 (consistent)"), std::string::npos)
      << t.out;
  EXPECT_NE(t.out.find("residual whiteness (Ljung-Box, 20 lags) p:"), std::string::npos) << t.out;
}

TEST(IdentCliTest, UnavailableNoiseModelKeepsTheDeterministicPartWithOneLine) {
  // MOESP, whose noise model comes from the PO-MOESP instruments: the Riccati step fails (the
  // residual covariance is singular) and so does the prediction-error fit; A, B, C stand.
  const std::string csv = ScratchDir("ident_no_noise_model") + "/data.csv";
  WriteFile(csv, PartlyNoiseFreeCsv(1500));
  const auto r = RunVodoe("ident --csv '" + csv + "' --inputs u --outputs y1,y2 --order 2 --block-rows 6 "
                          "--no-feedthrough --method moesp");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("A =\n"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("K =\n"), std::string::npos) << r.out;
  std::size_t lines = 0;
  for (std::size_t at = r.out.find("noise model: K is unavailable:"); at != std::string::npos;
       at = r.out.find("noise model: K is unavailable:", at + 1)) {
    ++lines;
  }
  EXPECT_EQ(lines, 1u) << r.out;
  const auto j = RunVodoe("ident --csv '" + csv + "' --inputs u --outputs y1,y2 --order 2 --block-rows 6 "
                          "--no-feedthrough --method moesp --format json");
  ASSERT_EQ(j.status, 0) << j.err;
  const nlohmann::json parsed = nlohmann::json::parse(j.out);
  EXPECT_FALSE(parsed.at("noise_model").at("available").get<bool>());
  EXPECT_TRUE(parsed.at("K").is_null());
  EXPECT_EQ(parsed.at("A").size(), 2u);
}

TEST(IdentCliTest, IndirectMethodNeedsTheReferenceOfTheLoop) {
  const std::string csv = ScratchDir("ident_indirect") + "/data.csv";
  WriteFile(csv, SyntheticCsv(600));
  const auto missing = RunVodoe("ident --csv '" + csv + "' --inputs u1,u2,u3 --outputs y1,y2,y3 --order 2 "
                                "--no-feedthrough --method indirect-po-moesp");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("--method indirect-po-moesp needs --reference"), std::string::npos) << missing.err;
  // u is not r + y here: refused with the size of the mismatch.
  const auto not_a_loop = RunVodoe("ident --csv '" + csv + "' --inputs u1,u2,u3 --outputs y1,y2,y3 --order 2 "
                                   "--no-feedthrough --method indirect-po-moesp --reference u1,u2,u3");
  EXPECT_EQ(not_a_loop.status, 1);
  EXPECT_NE(not_a_loop.err.find("the inputs are not the reference plus the outputs"), std::string::npos) << not_a_loop.err;
}

}  // namespace
