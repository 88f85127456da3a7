// End-to-end checks of `vodoe allan`: the executable on the NBS14 set reproduces the published
// deviations, its JSON has the documented keys, the fit and the exports are written, and bad
// input gives one clear line and a non-zero exit.
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "estimation/allan_simulated_noise.h"
#include "test_paths.h"

namespace {

constexpr double kSevenDigitRelative = 5e-7;

struct ProcessResult {
  int status = -1;
  std::string out;  // stdout and stderr together
};

ProcessResult Vodoe(const std::string& arguments, bool merge_stderr = true) {
  const std::string command = std::string(vodoe::testing::VodoeBinary()) + " " + arguments + (merge_stderr ? " 2>&1" : " 2>/dev/null");
  ProcessResult r;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return r;
  char buffer[4096];
  std::size_t n = 0;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) r.out.append(buffer, n);
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

std::filesystem::path TempDir() {
  const auto dir = std::filesystem::temp_directory_path() / ("vodoe_allan_cli_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

std::string WriteFile(const std::string& name, const std::string& text) {
  const auto path = TempDir() / name;
  std::ofstream(path) << text;
  return path.string();
}

int Lines(const std::string& text) {
  int lines = 0;
  for (const char c : text) lines += c == '\n';
  return lines;
}

TEST(AllanCliTest, Nbs14JsonReproducesPublishedDeviations) {
  const std::string csv = vodoe::testing::Fixture("nbs14/nbs14_1000.csv");
  const std::pair<const char*, std::vector<double>> cases[] = {
      {"adev", {2.922319e-01, 9.965736e-02, 3.897804e-02}},
      {"oadev", {2.922319e-01, 9.159953e-02, 3.241343e-02}},
      {"mdev", {2.922319e-01, 6.172376e-02, 2.170921e-02}},
  };
  for (const auto& [estimator, expected] : cases) {
    const ProcessResult r = Vodoe("allan --csv " + csv + " --column y --rate 1 --taus 1,10,100 --estimator " + estimator +
                            " --format json",
                        false);
    ASSERT_EQ(r.status, 0) << r.out;
    const auto j = nlohmann::json::parse(r.out);
    for (const char* key : {"tau", "avar", "adev", "n", "ci_low", "ci_high", "edf", "alpha"}) {
      ASSERT_TRUE(j.contains(key)) << key;
      EXPECT_EQ(j[key].size(), 3u) << key;
    }
    EXPECT_TRUE(j["fit"].is_null());
    for (int i = 0; i < 3; ++i) {
      const double adev = j["adev"][i].get<double>();
      EXPECT_NEAR(adev / expected[static_cast<std::size_t>(i)] - 1.0, 0.0, kSevenDigitRelative) << estimator << " " << i;
      EXPECT_LT(j["ci_low"][i].get<double>(), adev);
      EXPECT_GT(j["ci_high"][i].get<double>(), adev);
    }
  }
}

TEST(AllanCliTest, FitIsReportedAndExportsAreWritten) {
  vodoe::estimation::testing::SimulatedTerms t;
  t.n = 0.01;
  t.k = 1e-4;
  t.t_b = 20.0;
  t.q_b = 1e-6;
  const Eigen::VectorXd y = vodoe::estimation::testing::SimulateRateSeries(t, 15.0, 1 << 17, 3);
  std::ostringstream csv;
  csv.precision(17);
  csv << "t,ex\n";
  for (Eigen::Index i = 0; i < y.size(); ++i) csv << static_cast<double>(i) / 15.0 << "," << y[i] << "\n";
  const std::string path = WriteFile("sim.csv", csv.str());
  const std::string model = (TempDir() / "noise_model.yaml").string();
  const std::string kalibr = (TempDir() / "imu.yaml").string();
  const ProcessResult r = Vodoe("allan --csv " + path + " --column ex --rate 15 --fit nkgm --format json --noise-model-out " +
                          model + " --kalibr-out " + kalibr,
                      false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["fit"].is_object());
  for (const char* key : {"N", "K", "T_B", "Q_B", "R", "se"}) EXPECT_TRUE(j["fit"].contains(key)) << key;
  EXPECT_NEAR(j["fit"]["N"].get<double>() / t.n, 1.0, 0.01);  // N is pinned by ~10^5 terms at short τ
  std::ifstream m(model);
  std::stringstream ms;
  ms << m.rdbuf();
  EXPECT_NE(ms.str().find("ex: {N: "), std::string::npos) << ms.str();
  std::ifstream k(kalibr);
  std::stringstream ks;
  ks << k.rdbuf();
  EXPECT_NE(ks.str().find("noise_density: ["), std::string::npos) << ks.str();
  // --stream reads the file in chunks and gives the same deviations.
  const ProcessResult streamed = Vodoe("allan --csv " + path + " --column ex --rate 15 --stream --format json", false);
  ASSERT_EQ(streamed.status, 0) << streamed.out;
  const auto js = nlohmann::json::parse(streamed.out);
  ASSERT_EQ(js["adev"].size(), j["adev"].size());
  for (std::size_t i = 0; i < js["adev"].size(); ++i) {
    EXPECT_NEAR(js["adev"][i].get<double>() / j["adev"][i].get<double>(), 1.0, 1e-12) << i;
  }
  const ProcessResult table = Vodoe("allan --csv " + path + " --column ex --rate 15 --fit nkgmr");
  ASSERT_EQ(table.status, 0) << table.out;
  EXPECT_NE(table.out.find("Noise-term fit (nkgmr"), std::string::npos) << table.out;
}

TEST(AllanCliTest, BadInputGivesOneClearLineAndNonZeroExit) {
  const std::string nan_csv = WriteFile("nan.csv", "y\n1\n2\n3\nnan\n5\n");
  const std::string short_csv = WriteFile("short.csv", "y\n1\n");
  const std::string empty_csv = WriteFile("empty.csv", "y,z\n");
  const std::string good_csv = WriteFile("good.csv", "y\n1\n2\n3\n4\n5\n");
  struct Case {
    std::string args;
    std::string must_contain;
  };
  const Case cases[] = {
      {"allan --csv " + nan_csv + " --column y --rate 1", ":5"},  // the file line of the NaN
      {"allan --csv " + short_csv + " --column y --rate 1", "1 samples"},
      {"allan --csv " + empty_csv + " --column y --rate 1", "empty.csv:1: the header is followed by no data row"},
      {"allan --csv " + good_csv + " --column y --rate 0", "--rate"},
      {"allan --csv " + good_csv + " --column y --rate -3", "--rate"},
      {"allan --csv " + good_csv + " --column nope --rate 1", "nope"},
      {"allan --csv " + good_csv + " --column y --rate 1 --taus 10", "tau = 10"},
      {"allan --csv " + good_csv + " --column y --rate 1 --estimator totdev", "totdev"},
      {"allan --csv " + good_csv + " --column y --rate 1 --fit nkgm", "nkgm"},  // 2 τ for 4 parameters
  };
  for (const Case& c : cases) {
    const ProcessResult r = Vodoe(c.args);
    EXPECT_NE(r.status, 0) << c.args << "\n" << r.out;
    EXPECT_EQ(Lines(r.out), 1) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.must_contain), std::string::npos) << c.args << "\n" << r.out;
  }
}

}  // namespace
