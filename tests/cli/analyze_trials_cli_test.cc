// `vodoe analyze` of public VO/MOCAP pairs (tests/fixtures/ingest) as a VO researcher uses it day to
// day: trials of a cell pooled (rpg's multi-trial figures, "pooled_cells" and the report's section),
// the trajectory figures in the report, `vodoe compare` of two "estimators" (two alignments of the
// same sequences) checked against the analyze JSON it comes from, and the refusal of a keyframe log
// whose series would be mostly interpolated (ingest.refuse_interpolated_fraction).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_test_support.h"

namespace vodoe {
namespace {

using testing::ReadWholeFile;
using testing::RunVodoe;

std::string Fixtures() { return std::string(vodoe::testing::SourceDir()) + "/tests/fixtures/ingest/"; }

// Four public pairs in a design with one two-level factor: three EuRoC V1_02 trials, one TUM.
std::string Manifest(const std::string& name, const std::string& alignment) {
  const std::string d = Fixtures();
  return "name: " + name + "\nfactors:\n  - {name: set, levels: [euroc, tum]}\n"
         "ingest: {preset: evo, alignment: " + alignment + ", rpe_lengths: [1, 2], evo_rpe: {delta: 10, delta_unit: f}}\n"
         "flights:\n"
         "  - {name: V102, levels: {set: euroc}, vo: " + d + "V102_estimate.txt, mocap: {path: " + d +
         "V102_groundtruth.csv, format: euroc}}\n"
         "  - {name: V102_full, levels: {set: euroc}, vo: " + d + "V102_full_estimate.txt, mocap: {path: " + d +
         "V102_full_groundtruth.csv, format: euroc}}\n"
         "  - {name: rpg_V1_02, levels: {set: euroc}, vo: " + d + "rpg_V1_02_estimate.txt, mocap: " + d +
         "rpg_V1_02_groundtruth.txt}\n"
         "  - {name: fr1_xyz, levels: {set: tum}, vo: " + d + "fr1_xyz_rgbdslam.txt, mocap: " + d + "fr1_xyz_groundtruth.txt}\n";
}

class AnalyzeTrials : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(testing::ScratchDir("analyze_trials_cli"));
    testing::WriteFile(*dir_ + "/rigid.yaml", Manifest("rigid", "rigid"));
    testing::WriteFile(*dir_ + "/sim3.yaml", Manifest("sim3", "similarity"));
  }
  static void TearDownTestSuite() { delete dir_; }
  static nlohmann::json Analyze(const std::string& which, bool report) {
    const testing::CliResult r = RunVodoe("analyze '" + *dir_ + "/" + which + ".yaml' --out '" + *dir_ + "/out-" + which + "'" +
                                              (report ? "" : " --no-report") + " --format json",
                                          *dir_);
    EXPECT_EQ(r.status, 0) << r.err;
    return r.status == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
  }
  static std::string* dir_;
};

std::string* AnalyzeTrials::dir_ = nullptr;

const nlohmann::json* Quantity(const nlohmann::json& pooled, const std::string& name) {
  for (const auto& p : pooled) {
    if (p["quantity"] == name) return &p;
  }
  return nullptr;
}

TEST_F(AnalyzeTrials, TheTrialsOfACellArePooledAsMeanAndSampleSd) {
  const nlohmann::json j = Analyze("rigid", true);
  ASSERT_EQ(j["flights"].size(), 4u);
  ASSERT_EQ(j["pooled_cells"].size(), 2u);
  const nlohmann::json& euroc = j["pooled_cells"][0];
  EXPECT_EQ(euroc["levels"], "set=euroc");
  ASSERT_EQ(euroc["flights"].size(), 3u);
  // The pool of the ATE RMSE over the three EuRoC trials, by hand from the per-flight figures.
  double x[3], mean = 0.0;
  for (int k = 0; k < 3; ++k) mean += (x[k] = j["flights"][k]["ate"]["rmse"].get<double>()) / 3.0;
  double ss = 0.0;
  for (double v : x) ss += (v - mean) * (v - mean);
  const nlohmann::json* ate = Quantity(euroc["pooled"], "ate_rmse");
  ASSERT_NE(ate, nullptr);
  EXPECT_EQ((*ate)["flights"], 3);
  EXPECT_NEAR((*ate)["mean"].get<double>(), mean, 1e-15);
  EXPECT_NEAR((*ate)["sd"].get<double>(), std::sqrt(ss / 2.0), 1e-15);
  // rpg's RPE at the shared lengths and evo's RPE are pooled too.
  const nlohmann::json* rpe = Quantity(euroc["pooled"], "rpe_trans_mean[L=1]");
  ASSERT_NE(rpe, nullptr);
  EXPECT_EQ((*rpe)["flights"], 3);
  EXPECT_NE(Quantity(euroc["pooled"], "evo_rpe_rmse[trans_part, 10 f]"), nullptr) << euroc["pooled"].dump();
  // The one TUM trial: its own figure, no sd.
  const nlohmann::json* tum = Quantity(j["pooled_cells"][1]["pooled"], "ate_rmse");
  ASSERT_NE(tum, nullptr);
  EXPECT_NEAR((*tum)["mean"].get<double>(), j["flights"][3]["ate"]["rmse"].get<double>(), 1e-15);
  EXPECT_TRUE((*tum)["sd"].is_null());
  // The report: the pooled section and the four trajectory figures of every flight.
  const std::string html = ReadWholeFile(*dir_ + "/out-rigid/report.html");
  EXPECT_NE(html.find("Trials pooled per cell"), std::string::npos);
  EXPECT_NE(html.find("Cell set=euroc (3 trials)"), std::string::npos);
  for (const char* flight : {"V102", "V102_full", "rpg_V1_02", "fr1_xyz"}) {
    for (const char* figure : {"trajectory_top_", "trajectory_axes_", "error_along_path_", "rpe_boxplots_"}) {
      const std::string png = std::string(figure) + flight + ".png";
      EXPECT_TRUE(std::filesystem::exists(*dir_ + "/out-rigid/figures/" + png)) << png;
      EXPECT_NE(html.find("figures/" + png), std::string::npos) << png;
    }
  }
}

TEST_F(AnalyzeTrials, CompareTabulatesTheEstimatorsPerSequenceAsAnalyzeComputedThem) {
  const nlohmann::json rigid = Analyze("rigid", false), sim3 = Analyze("sim3", false);
  const std::string files = "'" + *dir_ + "/out-rigid/results.h5' '" + *dir_ + "/out-sim3/results.h5'";
  const testing::CliResult r = RunVodoe("compare " + files + " --format json", *dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json c = nlohmann::json::parse(r.out);
  ASSERT_EQ(c["estimators"].size(), 2u);
  EXPECT_EQ(c["estimators"][0]["label"], "rigid");
  EXPECT_EQ(c["estimators"][1]["label"], "sim3");
  ASSERT_EQ(c["sequences"].size(), 4u);
  ASSERT_EQ(c["metrics"].size(), 2u);
  const nlohmann::json& ate = c["metrics"][0];
  EXPECT_EQ(ate["metric"], "ate_rmse");
  EXPECT_EQ(ate["unit"], "m");
  double means[2] = {0.0, 0.0};
  for (std::size_t s = 0; s < 4; ++s) {
    const double a = rigid["flights"][s]["ate"]["rmse"].get<double>(), b = sim3["flights"][s]["ate"]["rmse"].get<double>();
    EXPECT_EQ(ate["rows"][s]["sequence"], rigid["flights"][s]["name"]);
    EXPECT_NEAR(ate["rows"][s]["values"]["rigid"].get<double>(), a, 1e-15);
    EXPECT_NEAR(ate["rows"][s]["values"]["sim3"].get<double>(), b, 1e-15);
    // A similarity alignment has more freedom, so it never fits worse.
    EXPECT_LE(b, a + 1e-15);
    EXPECT_EQ(ate["rows"][s]["best"], b < a ? "sim3" : "rigid");
    means[0] += a / 4.0;
    means[1] += b / 4.0;
  }
  EXPECT_NEAR(ate["mean"]["rigid"].get<double>(), means[0], 1e-15);
  EXPECT_NEAR(ate["mean"]["sim3"].get<double>(), means[1], 1e-15);
  // The table names the best with *; CSV has one row per metric × sequence × estimator.
  // --figures: one box plot per metric, a real PNG.
  const testing::CliResult figures = RunVodoe("compare " + files + " --figures '" + *dir_ + "/compare_figures'", *dir_);
  ASSERT_EQ(figures.status, 0) << figures.err;
  for (const char* png : {"compare_ate_rmse.png", "compare_rot_ape_rmse.png"}) {
    const std::string bytes = testing::ReadWholeFile(*dir_ + "/compare_figures/" + png);
    ASSERT_GT(bytes.size(), 1000u) << png;
    EXPECT_EQ(bytes.substr(1, 3), "PNG") << png;
  }
  const testing::CliResult table = RunVodoe("compare " + files + " --label A --label B --metric sim3_scale", *dir_);
  ASSERT_EQ(table.status, 0) << table.err;
  EXPECT_NE(table.out.find("sim3_scale"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("*"), std::string::npos) << table.out;
  const testing::CliResult csv = RunVodoe("compare " + files + " --format csv", *dir_);
  ASSERT_EQ(csv.status, 0) << csv.err;
  EXPECT_EQ(testing::CountLines(csv.out), 1 + 2 * 4 * 2);
  EXPECT_EQ(csv.out.substr(0, csv.out.find('\n')), "metric,unit,sequence,estimator,value,best");
  // Bad input: one line, the right exit code.
  const testing::CliResult labels = RunVodoe("compare " + files + " --label A", *dir_);
  EXPECT_EQ(labels.status, 2);
  EXPECT_NE(labels.err.find("one label per file"), std::string::npos) << labels.err;
  const testing::CliResult metric = RunVodoe("compare " + files + " --metric ate_rsme", *dir_);
  EXPECT_EQ(metric.status, 1);
  EXPECT_NE(metric.err.find("No flight of the results has the metric 'ate_rsme'; available:"), std::string::npos) << metric.err;
  EXPECT_EQ(testing::CountLines(metric.err), 1);
}

// A keyframe log: 2.8–3.7 Hz with a few gaps of about 2 s, against a 100 Hz MOCAP track.
void WriteKeyframeLogs(const std::string& dir) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> interval(1.0 / 3.7, 1.0 / 2.8);
  std::normal_distribution<double> g(0.0, 1.0);
  const auto at = [](double t) { return std::array<double, 3>{std::cos(0.3 * t), std::sin(0.3 * t), 1.0 + 0.1 * std::sin(t)}; };
  std::ofstream mocap(dir + "/kf_mocap.txt");
  mocap.precision(12);
  for (int i = 0; i <= 12000; ++i) {
    const auto p = at(i / 100.0);
    mocap << i / 100.0 << ' ' << p[0] << ' ' << p[1] << ' ' << p[2] << " 0 0 0 1\n";
  }
  std::ofstream vo(dir + "/kf_vo.txt");
  vo.precision(12);
  int k = 0;
  for (double t = 0.5; t < 119.0; t += interval(rng), ++k) {
    if (k % 40 == 39) t += 1.8;  // a gap: tracking lost
    const auto p = at(t);
    vo << t << ' ' << p[0] + 0.01 * g(rng) << ' ' << p[1] + 0.01 * g(rng) << ' ' << p[2] + 0.01 * g(rng) << " 0 0 0 1\n";
  }
}

TEST_F(AnalyzeTrials, AKeyframeLogThatWouldBeMostlyInterpolatedIsRefusedInOneLine) {
  WriteKeyframeLogs(*dir_);
  const std::string flights = "flights:\n  - {name: keyframes, vo: kf_vo.txt, mocap: kf_mocap.txt}\n";
  testing::WriteFile(*dir_ + "/kf.yaml", "name: kf\n" + flights);
  const testing::CliResult r = RunVodoe("analyze '" + *dir_ + "/kf.yaml' --out '" + *dir_ + "/out-kf' --no-report", *dir_);
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(testing::CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("would be interpolated between VO samples"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("more than ingest.refuse_interpolated_fraction 0.5"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("resample: never"), std::string::npos) << r.err;
  // Allowed, it runs with the warning and the fraction in the JSON; resample: never takes the
  // keyframes as they are (nothing interpolated).
  testing::WriteFile(*dir_ + "/kf_allowed.yaml", "name: kf\ningest: {refuse_interpolated_fraction: 1}\n" + flights);
  const testing::CliResult allowed =
      RunVodoe("analyze '" + *dir_ + "/kf_allowed.yaml' --out '" + *dir_ + "/out-kf' --no-report --format json", *dir_);
  ASSERT_EQ(allowed.status, 0) << allowed.err;
  const nlohmann::json j = nlohmann::json::parse(allowed.out);
  EXPECT_GT(j["flights"][0]["interpolated_fraction"].get<double>(), 0.5);
  EXPECT_TRUE(j["flights"][0]["resampled"].get<bool>());
  testing::WriteFile(*dir_ + "/kf_never.yaml", "name: kf\ningest: {resample: never}\n" + flights);
  const testing::CliResult never =
      RunVodoe("analyze '" + *dir_ + "/kf_never.yaml' --out '" + *dir_ + "/out-kf' --no-report --format json", *dir_);
  ASSERT_EQ(never.status, 0) << never.err;
  EXPECT_EQ(nlohmann::json::parse(never.out)["flights"][0]["interpolated_fraction"].get<double>(), 0.0);
}

}  // namespace
}  // namespace vodoe
