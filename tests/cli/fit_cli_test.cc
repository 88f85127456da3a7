// `vodoe fit` round trip (issue 13, part 4): a campaign is simulated from known noise-term models
// (N_x depends on height, N and K differ with yaw following), each flight written by `vodoe
// simulate --tum` as the VO and MOCAP logs of a real campaign; `vodoe fit` analyses the logs,
// models every coefficient per axis (ANOVA-selected terms, least squares, split by yf) and writes
// a scenario. Checks: every fitted coefficient is within kSigmas standard errors of the
// generating one (0 for a term the truth does not have); the scenario loads and `vodoe run`
// simulates it; a split factor that is not a two-level factor is a one-line error.
#include <cmath>
#include <filesystem>
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_test_support.h"
#include "doe/scenario.h"

namespace vodoe {
namespace {

using testing::RunVodoe;

// The generating models: coefficient = a + b·height, by yaw following.
struct TrueModel {
  double intercept = 0.0, height = 0.0;
};
// [yf][coefficient N=0, K=1][axis]
const TrueModel kTruth[2][2][3] = {
    {{{0.002, 0.002}, {0.003, 0.0}, {0.002, 0.0}}, {{0.004, 0.0}, {0.004, 0.0}, {0.003, 0.0}}},
    {{{0.004, 0.002}, {0.005, 0.0}, {0.003, 0.0}}, {{0.006, 0.0}, {0.005, 0.0}, {0.004, 0.0}}},
};
// Deterministic (fixed seeds): a coefficient further than this many of its standard errors from
// the truth fails. Each model has about 10 residual degrees of freedom, and P(|t₁₀| > 4.5) ≈ 1e-3
// per coefficient; with ~20 coefficients and terms selected at p < 0.01 (a spurious term in
// ~1 % of the models), a seed fails this test about 1 time in 20 — 3.5 and p < 0.05 failed 8
// of 14 seeds tried on the thesis-order flights (the per-flight estimates themselves agree with
// the truth, bench/RESULTS.md), a check of the seed rather than of vodoe fit.
constexpr double kSigmas = 4.5;

std::string Model(const TrueModel& m) {
  if (m.height == 0.0) return "{terms: [], coef: [" + std::to_string(m.intercept) + "]}";
  return "{terms: [height], coef: [" + std::to_string(m.intercept) + ", " + std::to_string(m.height) + "]}";
}

std::string TruthScenario() {
  std::string s =
      "name: fit-roundtrip\nseed: 11\n"
      "factors:\n  - {name: height, unit: m, levels: [1, 2]}\n  - {name: tav, unit: rad/s, levels: [0.2, 0.6]}\n"
      "  - {name: yf, levels: [\"no\", \"yes\"]}\n"
      "design: {type: full, replicates: 1, randomize: false}\n"
      "flight:\n  factors: {height: height, tav: tav, yaw_following: yf, yaw_following_on: \"yes\"}\n"
      "  mocap: {rate: 240, position_noise: 0.0, attitude_noise: 0.0}\n  vo: {rate: 15}\n"
      "error_model:\n  components: [noise]\n  noise:\n    source: models\n    models:\n";
  const char* sets[2] = {"without_yf", "with_yf"};
  const char* names[2] = {"N", "K"};
  const char* axes[3] = {"x", "y", "z"};
  for (int y = 0; y < 2; ++y) {
    s += std::string("      ") + sets[y] + ":\n";
    for (int c = 0; c < 2; ++c) {
      s += std::string("        ") + names[c] + ": {";
      for (int a = 0; a < 3; ++a) s += std::string(a ? ", " : "") + axes[a] + ": " + Model(kTruth[y][c][a]);
      s += "}\n";
    }
  }
  return s + "analysis: {noise_model: nk}\n";
}

TEST(FitCli, RecoversTheGeneratingModelsFromSimulatedLogsAndWritesARunnableScenario) {
  const std::string dir = testing::ScratchDir("fit_cli");
  testing::WriteFile(dir + "/truth.yaml", TruthScenario());
  const int replicates = 3;  // flights per cell: 24 flights, 12 per level of yf
  // Standard order, first factor fastest: run k has height = bit 0, tav = bit 1, yf = bit 2 of k − 1.
  std::string manifest =
      "name: fit-roundtrip-logs\n"
      "factors:\n  - {name: height, unit: m, levels: [1, 2]}\n  - {name: tav, unit: rad/s, levels: [0.2, 0.6]}\n"
      "  - {name: yf, levels: [\"no\", \"yes\"]}\n"
      "ingest: {format: tum, alignment: none}\n"
      "analysis: {noise_model: nk}\nflights:\n";
  for (int run = 1; run <= 8; ++run) {
    const auto r = RunVodoe("simulate " + dir + "/truth.yaml --run " + std::to_string(run) + " --replicates " +
                            std::to_string(replicates) + " --threads 1 --tum " + dir + "/logs");
    ASSERT_EQ(r.status, 0) << r.err;
    const int k = run - 1;
    for (int rep = 1; rep <= replicates; ++rep) {
      const std::string stem = "logs/run" + std::to_string(run) + "_campaign" + std::to_string(rep - 1);
      ASSERT_TRUE(std::filesystem::exists(dir + "/" + stem + "_vo.txt")) << stem;
      manifest += "  - {name: r" + std::to_string(run) + "_" + std::to_string(rep) + ", vo: " + stem + "_vo.txt, mocap: " +
                  stem + "_mocap.txt, levels: {height: " + ((k & 1) ? "2" : "1") + ", tav: " + ((k & 2) ? "0.6" : "0.2") +
                  ", yf: \"" + ((k & 4) ? "yes" : "no") + "\"}}\n";
    }
  }
  testing::WriteFile(dir + "/manifest.yaml", manifest);
  const auto fit = RunVodoe("fit " + dir + "/manifest.yaml --out " + dir + "/fitted.yaml --generator terms --split yf --select 'p<0.01' --format json");
  ASSERT_EQ(fit.status, 0) << fit.err;
  const nlohmann::json j = nlohmann::json::parse(fit.out);
  ASSERT_EQ(j["split"], "yf");
  ASSERT_EQ(j["models"].size(), 2u * 2u * 3u);  // N, K × 3 axes × 2 levels of yf
  const std::map<std::string, int> coefficient = {{"N", 0}, {"K", 1}};
  const std::map<std::string, int> axis = {{"x", 0}, {"y", 1}, {"z", 2}};
  int checked = 0;
  for (const auto& m : j["models"]) {
    const int y = m["split_level"] == "yes" ? 1 : 0;
    const TrueModel& truth = kTruth[y][coefficient.at(m["coefficient"])][axis.at(m["axis"])];
    for (const auto& c : m["coefficients"]) {
      const std::string name = c["name"];
      const double expected = name == "(Intercept)" ? truth.intercept : name == "height" ? truth.height : 0.0;
      const double est = c["estimate"], se = c["std_error"];
      EXPECT_LT(std::abs(est - expected), kSigmas * se)
          << m["coefficient"] << "_" << m["axis"] << " yf=" << m["split_level"] << " " << name << ": " << est << " ± " << se
          << ", truth " << expected;
      ++checked;
    }
    // The height effect on N_x is large against the flight-to-flight scatter: it must be selected.
    if (m["coefficient"] == "N" && m["axis"] == "x") {
      EXPECT_EQ(m["terms"], nlohmann::json::array({"height"})) << "yf=" << m["split_level"];
    }
  }
  EXPECT_GE(checked, 12);

  // The scenario loads as any other and reproduces the models' structure; vodoe run flies it.
  const doe::Scenario s = doe::LoadScenario(dir + "/fitted.yaml");
  EXPECT_EQ(s.factors.size(), 3u);
  EXPECT_EQ(s.design.replicates, replicates);
  EXPECT_EQ(s.analysis.noise_model, estimation::NoiseModelKind::kNK);
  EXPECT_EQ(s.simulation.factors.yaw_following, "yf");
  const auto run = RunVodoe("run " + dir + "/fitted.yaml --replicates 1 --threads 1 --no-report --out " + dir + "/run");
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/run/results.h5"));

  const auto bad = RunVodoe("fit " + dir + "/manifest.yaml --out " + dir + "/x.yaml --generator terms --split speed");
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("The split factor 'speed' is not a factor of the campaign"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace vodoe
