// `vodoe analyze` end to end on the example manifest docs/example_manifest.yaml, with synthetic
// logs written at the paths it names: a circle flown at each cell's height and TAV, MOCAP at
// 240 Hz (σ 0.2 mm), VO at 15 Hz with white error of known N on a clock and in a frame that
// differ from the MOCAP's by the manifest's offsets and a known rotation. Checks: the table run
// writes results.h5 (read back: one logged flight per manifest entry), the report and the error
// files, with the flight names and ATE/RPE; the JSON gives the known N back, the inverse of the
// known rotation and the ATE of the known error (run04's MOCAP is read as EuRoC); a missing log
// and a missing manifest are one-line errors with the right exit codes.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_test_support.h"
#include "doe/campaign_result.h"
#include "results/campaign_store.h"

namespace vodoe {
namespace {

using testing::ReadWholeFile;
using testing::RunVodoe;

constexpr double kVoRate = 15.0, kMocapRate = 240.0;
constexpr double kVoNoise = 2e-3;     // m, white, per axis: N = σ / sqrt(15 Hz)
constexpr double kMocapNoise = 2e-4;  // m
constexpr double kDuration = 60.0;    // s of VO
constexpr double kNTolerance = 0.15;  // relative: a white-noise fit on 900 samples has SE ≈ 5 %

const Eigen::Matrix3d& VoFrame() {
  static const Eigen::Matrix3d r = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return r;
}

Eigen::Vector3d Path(double t, double height, double tav) {
  return {std::cos(tav * t), std::sin(tav * t), height + 0.1 * std::sin(0.5 * t)};
}

// The four flights of the example manifest: (height, tav, time offset).
struct Cell {
  const char* name;
  double height, tav, offset;
};
constexpr Cell kCells[] = {{"run01", 1, 0.2, 0.05}, {"run02", 2, 0.2, 0.05}, {"run03", 1, 0.6, 0.05}, {"run04", 2, 0.6, 0.08}};

class AnalyzeCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(testing::ScratchDir("analyze_cli"));
    std::filesystem::create_directories(*dir_ + "/logs");
    testing::WriteFile(*dir_ + "/campaign.yaml", ReadWholeFile(std::string(vodoe::testing::SourceDir()) + "/docs/example_manifest.yaml"));
    std::mt19937_64 rng(42);
    std::normal_distribution<double> g(0.0, 1.0);
    for (const Cell& c : kCells) {
      // run04's MOCAP is a EuRoC data.csv (the manifest gives it its own format).
      const bool euroc = std::string(c.name) == "run04";
      std::ofstream mocap(*dir_ + "/logs/" + c.name + (euroc ? "_mocap.csv" : "_mocap.txt"));
      mocap.precision(12);
      mocap << (euroc ? "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z []\n"
                      : "# OptiTrack rigid body, MOCAP clock\n");
      for (int i = 0; i <= static_cast<int>((kDuration + 1.0) * kMocapRate); ++i) {
        const double t = i / kMocapRate;
        const Eigen::Vector3d p = Path(t, c.height, c.tav);
        const double x = p.x() + kMocapNoise * g(rng), y = p.y() + kMocapNoise * g(rng), z = p.z() + kMocapNoise * g(rng);
        if (euroc) {
          mocap << static_cast<long long>(std::llround(t * 1e9)) << ',' << x << ',' << y << ',' << z << ",1,0,0,0\n";
        } else {
          mocap << t << ' ' << x << ' ' << y << ' ' << z << " 0 0 0 1\n";
        }
      }
      std::ofstream vo(*dir_ + "/logs/" + c.name + "_vo.txt");
      vo.precision(12);
      vo << "# ZED VO, onboard clock, odometry frame\n";
      for (int j = 0; j <= static_cast<int>(kDuration * kVoRate); ++j) {
        const double t = j / kVoRate;  // VO clock; MOCAP time = t + offset
        const Eigen::Vector3d e(kVoNoise * g(rng), kVoNoise * g(rng), kVoNoise * g(rng));
        const Eigen::Vector3d p = VoFrame() * (Path(t + c.offset, c.height, c.tav) + e) + Eigen::Vector3d(0.5, -2.0, 0.1);
        // The body keeps the MOCAP frame's attitude, so in the VO frame its orientation is VoFrame().
        vo << t << ' ' << p.x() << ' ' << p.y() << ' ' << p.z() << " 0 0 " << std::sin(0.15) << ' ' << std::cos(0.15) << "\n";
      }
    }
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string* dir_;
};

std::string* AnalyzeCli::dir_ = nullptr;

TEST_F(AnalyzeCli, TableRunWritesResultsReportAndErrorFiles) {
  const std::string out = *dir_ + "/out-table";
  const testing::CliResult r = RunVodoe("analyze '" + *dir_ + "/campaign.yaml' --out '" + out + "' --write-errors", *dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const Cell& c : kCells) EXPECT_NE(r.out.find(c.name), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("vodoe analyze: example-campaign, 4 logged flights, preset thesis: alignment rigid"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("wrote " + out + "/results.h5"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(out + "/report.html"));
  const doe::CampaignResults back = results::ReadCampaignHdf5(out + "/results.h5");
  ASSERT_EQ(back.flights.size(), 4u);
  EXPECT_EQ(back.scenario_name, "example-campaign");
  for (std::size_t k = 0; k < back.flights.size(); ++k) {
    const doe::FlightResult& f = back.flights[k];
    EXPECT_EQ(f.status, "logged");
    EXPECT_EQ(f.name, kCells[k].name);
    EXPECT_TRUE(f.trajectory.computed);
    EXPECT_EQ(f.trajectory.ate.count, 901);
    EXPECT_EQ(f.trajectory.rpe.size(), 5u);
  }
  EXPECT_NE(r.out.find("Trajectory error (rigid alignment)"), std::string::npos) << r.out;
  EXPECT_NE(ReadWholeFile(out + "/report.html").find("Trajectory error of the logged flights"), std::string::npos);
  // The raw errors: a header and one row per associated VO sample (all 901 lie in the MOCAP span).
  const std::string csv = ReadWholeFile(out + "/errors/run02.at_vo_times.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t,vo_row,vo_x,vo_y,vo_z,mocap_x,mocap_y,mocap_z,err_x,err_y,err_z");
  EXPECT_EQ(testing::CountLines(csv), 1 + 901);
  // The analysed series: regular 15 Hz frames are not resampled, so the same 901 samples, none
  // interpolated (last column 0), and the results file says so.
  const std::string analysed = ReadWholeFile(out + "/errors/run02.analysed.csv");
  EXPECT_EQ(analysed.substr(0, analysed.find('\n')), "t,vo_x,vo_y,vo_z,err_x,err_y,err_z,interpolated");
  EXPECT_EQ(testing::CountLines(analysed), 1 + back.flights[1].vo_samples);
  EXPECT_EQ(analysed.find(",1\n"), std::string::npos);
  EXPECT_EQ(back.flights[1].trajectory.interpolated_fraction, 0.0);
  EXPECT_FALSE(std::filesystem::exists(out + "/errors/run02.csv"));
}

TEST_F(AnalyzeCli, JsonGivesTheKnownNoiseAndFrameBack) {
  const testing::CliResult r =
      RunVodoe("analyze '" + *dir_ + "/campaign.yaml' --out '" + *dir_ + "/out-json' --no-report --format json", *dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["flights"].size(), 4u);
  EXPECT_TRUE(j["paths"]["report"].is_null());
  // VO error (σ_v) plus MOCAP noise interpolated at the VO times (RMS ≤ σ_m), both white.
  const double n_expected = std::sqrt(kVoNoise * kVoNoise + kMocapNoise * kMocapNoise) / std::sqrt(kVoRate);
  const Eigen::Matrix3d r_expected = VoFrame().transpose();
  for (std::size_t k = 0; k < 4; ++k) {
    const nlohmann::json& f = j["flights"][k];
    EXPECT_EQ(f["name"], kCells[k].name);
    EXPECT_EQ(f["time_offset"].get<double>(), kCells[k].offset);
    EXPECT_EQ(f["associated"].get<int>(), 901);
    EXPECT_FALSE(f["resampled"].get<bool>());
    EXPECT_NEAR(f["rate_hz"].get<double>(), kVoRate, 1e-6);
    EXPECT_EQ(f["alignment"]["kind"], "rigid");
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(f["N"][a].get<double>(), n_expected, kNTolerance * n_expected) << kCells[k].name << " axis " << a;
      for (int b = 0; b < 3; ++b) {
        EXPECT_NEAR(f["alignment"]["rotation"][a][b].get<double>(), r_expected(a, b), 1e-3) << kCells[k].name;
      }
    }
    // The RMS of VO − MOCAP after alignment is the error's: sqrt(3) σ_v (3-D), to a few percent.
    EXPECT_NEAR(f["alignment"]["rms"].get<double>(), std::sqrt(3.0) * kVoNoise, 0.1 * std::sqrt(3.0) * kVoNoise);
    // ... and so is the ATE, over the same pairs. The RPE at rpg's five default lengths: the
    // orientations are exact (VoFrame() in the VO frame, identity in the MOCAP's), so the
    // rotation error is rounding and the relative translation error is e_j − e_i − (m_j − m_i),
    // white of s² = 2 (σ_v² + σ_m²) per axis, whose norm has mean 2 sqrt(2/π) s.
    EXPECT_EQ(f["ate"]["pairs"].get<int>(), 901);
    EXPECT_NEAR(f["ate"]["rmse"].get<double>(), f["alignment"]["rms"].get<double>(), 1e-12);
    ASSERT_EQ(f["rpe"].size(), 5u);
    const double s_rel = std::sqrt(2.0 * (kVoNoise * kVoNoise + kMocapNoise * kMocapNoise));
    for (const auto& e : f["rpe"]) {
      EXPECT_GT(e["pairs"].get<int>(), 100);
      EXPECT_LT(e["rot_deg"]["max"].get<double>(), 1e-5);
      EXPECT_NEAR(e["trans"]["mean"].get<double>(), 2.0 * std::sqrt(2.0 / M_PI) * s_rel, 0.15 * 2.0 * std::sqrt(2.0 / M_PI) * s_rel)
          << kCells[k].name << " L = " << e["length"];
    }
    EXPECT_EQ(f["mocap_format"], k == 3 ? "euroc" : "tum");
  }
  EXPECT_EQ(j["anova"]["model"], "main");
  EXPECT_EQ(j["anova"]["responses"].size(), doe::ResponseNames(estimation::NoiseModelKind::kNKGM).size());
}

TEST_F(AnalyzeCli, MissingLogAndManifestAreOneLineErrors) {
  std::string manifest = ReadWholeFile(*dir_ + "/campaign.yaml");
  const std::string from = "logs/run03_vo.txt";
  manifest.replace(manifest.find(from), from.size(), "logs/nowhere.txt");
  testing::WriteFile(*dir_ + "/broken.yaml", manifest);
  const testing::CliResult r = RunVodoe("analyze '" + *dir_ + "/broken.yaml' --out '" + *dir_ + "/out-broken'", *dir_);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("vodoe analyze: error: Flight 'run03'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("logs/nowhere.txt: cannot open the log file"), std::string::npos) << r.err;
  EXPECT_EQ(testing::CountLines(r.err), 1) << r.err;
  const testing::CliResult none = RunVodoe("analyze '" + *dir_ + "/absent.yaml'", *dir_);
  EXPECT_EQ(none.status, 1);
  EXPECT_NE(none.err.find("cannot open manifest file"), std::string::npos) << none.err;
  EXPECT_EQ(RunVodoe("analyze", *dir_).status, 2);
}

TEST_F(AnalyzeCli, OnePublicPairWithoutFactorsIsAnalysedWithoutAnAnova) {
  // evo's fr1/xyz pair, no factors: exit 0, every per-flight figure, pooled statistics, no ANOVA,
  // and no hint naming an option analyze lacks.
  const std::string fixtures = std::string(vodoe::testing::SourceDir()) + "/tests/fixtures/ingest/";
  testing::WriteFile(*dir_ + "/one.yaml", "name: one\ningest: {preset: evo}\nflights:\n  - {name: fr1_xyz, vo: " + fixtures +
                                              "fr1_xyz_rgbdslam.txt, mocap: " + fixtures + "fr1_xyz_groundtruth.txt}\n");
  const testing::CliResult r = RunVodoe("analyze '" + *dir_ + "/one.yaml' --out '" + *dir_ + "/out-one'", *dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("1 logged flight without a design (one condition), preset evo: alignment rigid, association evo"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("No ANOVA: the flights are trials of one condition"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Pooled over the 1 flight (one condition)"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("--model"), std::string::npos) << r.out;
  EXPECT_EQ(ReadWholeFile(*dir_ + "/out-one/report.html").find("ANOVA of campaign"), std::string::npos);
  const testing::CliResult j = RunVodoe("analyze '" + *dir_ + "/one.yaml' --out '" + *dir_ + "/out-one' --no-report --format json", *dir_);
  ASSERT_EQ(j.status, 0) << j.err;
  const nlohmann::json v = nlohmann::json::parse(j.out);
  EXPECT_TRUE(v["anova"].is_null());
  ASSERT_EQ(v["flights"].size(), 1u);
  EXPECT_EQ(v["flights"][0]["ate"]["pairs"], 785);  // evo_ape -a on this pair (peer_evo_ape.csv)
  EXPECT_NEAR(v["flights"][0]["ate"]["rmse"].get<double>(), 0.013470088849733684, 1e-12);
  EXPECT_NEAR(v["flights"][0]["rotation_ape_deg"]["rmse"].get<double>(), 2.0576996020154494, 1e-9);
  EXPECT_TRUE(v["flights"][0]["sim3_scale"].is_number());
  // vodoe fit needs factors to model over: one clear line, exit 1.
  const testing::CliResult fit = RunVodoe("fit '" + *dir_ + "/one.yaml' --out '" + *dir_ + "/one_fit.yaml'", *dir_);
  EXPECT_EQ(fit.status, 1);
  EXPECT_NE(fit.err.find("has no factor with two or more levels (trials of one condition)"), std::string::npos) << fit.err;
  bool ate_pooled = false;
  for (const auto& p : v["pooled"]) ate_pooled = ate_pooled || (p["quantity"] == "ate_rmse" && p["flights"] == 1);
  EXPECT_TRUE(ate_pooled) << v["pooled"].dump();
}

}  // namespace
}  // namespace vodoe
