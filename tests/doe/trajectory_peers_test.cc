// The ingest of `vodoe analyze` (doe::IngestFlight: read, associate, align, ATE and RPE) on the
// public logs of tests/fixtures/ingest against what evo and rpg_trajectory_evaluation compute on
// the same files (peer_ate.csv, peer_rpe.csv; tests/fixtures/ingest/README.md has their source
// and the command that produced them).
//
// Tolerances: the ATE statistics to 1e-6 relative (the brief's figure; the closed forms agree to
// ~1e-12, the rest is the peers' 17-digit CSV). The RPE to 1e-6 relative as well, with the same
// pair counts and lengths: the pairs are a discrete choice (the end whose path distance is
// closest to d_i + L), so equal counts show the same pairs were formed, and the errors on them are
// then the same closed forms; a one-ulp difference in the cumulative distance could in principle
// flip one pair, which would show as a count mismatch rather than a silent bias.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "doe/logged_campaign.h"
#include "doe/manifest.h"
#include "doe/yaml_reader.h"

namespace vodoe::doe {
namespace {

constexpr double kRelativeTolerance = 1e-6;

std::string Fixture(const std::string& name) { return std::string(VODOE_SOURCE_DIR) + "/tests/fixtures/ingest/" + name; }

// The rows of a peer CSV as maps column → text.
std::vector<std::map<std::string, std::string>> ReadPeerCsv(const std::string& name) {
  std::ifstream in(Fixture(name));
  EXPECT_TRUE(in.good()) << "missing fixture " << Fixture(name);
  std::vector<std::map<std::string, std::string>> rows;
  std::string line;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream s(line);
    std::string f;
    while (std::getline(s, f, ',')) fields.push_back(f);
    if (header.empty()) {
      header = fields;
      continue;
    }
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < fields.size(); ++i) row[header[i]] = fields[i];
    rows.push_back(row);
  }
  return rows;
}

struct Case {
  LogSpec vo, mocap;
};

Case CaseFiles(const std::string& name) {
  auto log = [](const std::string& file, LogFormat format, const std::string& times = "") {
    return LogSpec{.path = Fixture(file), .format = format, .times_path = times.empty() ? "" : Fixture(times)};
  };
  if (name == "fr1_xyz") return {log("fr1_xyz_rgbdslam.txt", LogFormat::kTum), log("fr1_xyz_groundtruth.txt", LogFormat::kTum)};
  if (name == "V102") return {log("V102_estimate.txt", LogFormat::kTum), log("V102_groundtruth.csv", LogFormat::kEuroc)};
  if (name == "KITTI_00") {
    return {log("KITTI_00_ORB.txt", LogFormat::kKitti, "KITTI_00_times.txt"),
            log("KITTI_00_gt.txt", LogFormat::kKitti, "KITTI_00_times.txt")};
  }
  if (name == "rpg_V1_02") return {log("rpg_V1_02_estimate.txt", LogFormat::kTum), log("rpg_V1_02_groundtruth.txt", LogFormat::kTum)};
  ADD_FAILURE() << "unknown peer case " << name;
  return {};
}

IngestedFlight Ingest(const std::string& name, const std::string& alignment, double max_difference) {
  Manifest m;
  m.name = "peers";
  m.ingest.alignment = estimation::ParseAlignmentKind(alignment);
  m.ingest.association.method = estimation::AssociationMethod::kNearest;
  m.ingest.association.max_difference = max_difference;
  ManifestFlight f;
  f.name = name;
  const Case c = CaseFiles(name);
  f.vo = c.vo;
  f.mocap = c.mocap;
  f.vo_path = f.vo.path;
  f.mocap_path = f.mocap.path;
  f.where = "test";
  return IngestFlight(m, f);
}

void ExpectRelative(double ours, const std::string& peer, const std::string& what) {
  const double p = std::stod(peer);
  EXPECT_NEAR(ours, p, kRelativeTolerance * std::abs(p)) << what;
}

void ExpectStatistics(const estimation::ErrorStatistics& s, const std::map<std::string, std::string>& row,
                      const std::string& prefix, const std::string& what) {
  ExpectRelative(s.rmse, row.at(prefix + "rmse"), what + " rmse");
  ExpectRelative(s.mean, row.at(prefix + "mean"), what + " mean");
  ExpectRelative(s.median, row.at(prefix + "median"), what + " median");
  ExpectRelative(s.std, row.at(prefix + "std"), what + " std");
  ExpectRelative(s.min, row.at(prefix + "min"), what + " min");
  ExpectRelative(s.max, row.at(prefix + "max"), what + " max");
}

TEST(TrajectoryPeers, AteStatisticsEqualEvoAndRpgForRigidSimilarityAndPosYaw) {
  const auto rows = ReadPeerCsv("peer_ate.csv");
  ASSERT_EQ(rows.size(), 12u) << "peer_ate.csv should hold 8 evo and 4 rpg cases";
  int posyaw = 0;
  for (const auto& row : rows) {
    const std::string what = row.at("case") + " " + row.at("peer") + " " + row.at("alignment");
    const IngestedFlight f = Ingest(row.at("case"), row.at("alignment"), std::stod(row.at("max_difference")));
    ASSERT_TRUE(f.trajectory.computed) << what;
    EXPECT_EQ(f.trajectory.ate.count, std::stol(row.at("pairs"))) << what << ": the association paired other samples";
    ExpectStatistics(f.trajectory.ate, row, "", what);
    posyaw += row.at("alignment") == "posyaw";
  }
  EXPECT_EQ(posyaw, 2);
}

TEST(TrajectoryPeers, RelativeErrorEqualsRpgAtItsDefaultLengths) {
  const auto rows = ReadPeerCsv("peer_rpe.csv");
  ASSERT_EQ(rows.size(), 10u) << "peer_rpe.csv should hold 5 lengths of 2 cases";
  std::map<std::string, IngestedFlight> flights;
  std::map<std::string, std::size_t> next;
  for (const auto& row : rows) {
    const std::string name = row.at("case");
    if (!flights.count(name)) flights.emplace(name, Ingest(name, "rigid", 0.02));
    const IngestedFlight& f = flights.at(name);
    const std::size_t j = next[name]++;
    ASSERT_LT(j, f.trajectory.rpe.size()) << name;
    const estimation::RelativeError& e = f.trajectory.rpe[j];
    const std::string what = name + " L=" + row.at("length");
    EXPECT_NEAR(e.length, std::stod(row.at("length")), 1e-9) << what;
    EXPECT_EQ(e.translation.count, std::stol(row.at("pairs"))) << what;
    ExpectStatistics(e.translation, row, "trans_", what + " translation");
    ExpectStatistics(e.translation_percent, row, "trans_perc_", what + " translation %");
    ExpectStatistics(e.rotation_deg, row, "rot_deg_", what + " rotation");
  }
  for (const auto& [name, f] : flights) EXPECT_EQ(f.trajectory.rpe.size(), next[name]) << name;
}

TEST(TrajectoryPeers, AlignmentOnTheFirstSecondsLeavesTheLaterDriftInTheError) {
  const IngestedFlight all = Ingest("rpg_V1_02", "posyaw", 0.02);
  Manifest m;
  m.ingest.alignment = estimation::AlignmentKind::kPosYaw;
  m.ingest.association.method = estimation::AssociationMethod::kNearest;
  m.ingest.align_seconds = 3.0;
  ManifestFlight f;
  f.name = "rpg_V1_02";
  const Case c = CaseFiles(f.name);
  f.vo = c.vo;
  f.mocap = c.mocap;
  const IngestedFlight first = IngestFlight(m, f);
  EXPECT_EQ(first.associated, all.associated);
  EXPECT_LT(first.aligned_on, all.aligned_on / 3);
  EXPECT_GT(first.aligned_on, 10);
  // Fitted on its own pairs the short alignment fits them better, and the whole flight worse.
  EXPECT_GT(first.trajectory.ate.rmse, all.trajectory.ate.rmse);
  // The RPE does not depend on the rigid part of the alignment.
  ASSERT_EQ(first.trajectory.rpe.size(), all.trajectory.rpe.size());
  EXPECT_NEAR(first.trajectory.rpe[0].translation.mean, all.trajectory.rpe[0].translation.mean, 1e-12);
}

}  // namespace
}  // namespace vodoe::doe

namespace vodoe::doe {
namespace {

// evo's own code is the peer here (peer_evo_ape.csv, tests/peers/evo_ape_peers.py): the figures
// are closed forms on the same pairs, so they agree to rounding; 1e-9 relative is the brief's
// figure and leaves room only for the last digits of an SVD.
constexpr double kEvoTolerance = 1e-9;

std::string CaseLogs(const std::string& name) {
  const std::string d = std::string(VODOE_SOURCE_DIR) + "/tests/fixtures/ingest/";
  if (name == "fr1_xyz") return "vo: " + d + "fr1_xyz_rgbdslam.txt, mocap: " + d + "fr1_xyz_groundtruth.txt";
  if (name == "V102") return "vo: " + d + "V102_estimate.txt, mocap: {path: " + d + "V102_groundtruth.csv, format: euroc}";
  if (name == "V102_full") {
    return "vo: " + d + "V102_full_estimate.txt, mocap: {path: " + d + "V102_full_groundtruth.csv, format: euroc}";
  }
  if (name == "KITTI_00") {
    return "vo: {path: " + d + "KITTI_00_ORB.txt, format: kitti, times: " + d + "KITTI_00_times.txt}, mocap: {path: " + d +
           "KITTI_00_gt.txt, format: kitti, times: " + d + "KITTI_00_times.txt}";
  }
  if (name == "rpg_V1_02") return "vo: " + d + "rpg_V1_02_estimate.txt, mocap: " + d + "rpg_V1_02_groundtruth.txt";
  ADD_FAILURE() << "unknown peer case " << name;
  return "";
}

// One flight of a manifest whose ingest section is `ingest`, read as a user writes it.
IngestedFlight IngestWith(const std::string& name, const std::string& ingest) {
  const std::string text = "name: peers\ningest: {" + ingest + "}\nflights:\n  - {name: " + name + ", " + CaseLogs(name) + "}\n";
  const Manifest m = LoadManifestText(text, "peers.yaml", "");
  return IngestFlight(m, m.flights[0]);
}

// The origin alignment's first pair has zero error up to rounding (evo: 6e-16 m, 4e-25 m, 0):
// no relative figure exists there, so an absolute floor far below any real error applies.
constexpr double kZeroFloor = 1e-12;  // m or deg

void ExpectClose(double ours, const std::string& peer, const std::string& what) {
  const double p = std::stod(peer);
  EXPECT_NEAR(ours, p, std::max(kEvoTolerance * std::abs(p), kZeroFloor)) << what;
}

void ExpectEvoStatistics(const estimation::ErrorStatistics& s, const std::map<std::string, std::string>& row,
                         const std::string& prefix, const std::string& what) {
  ExpectClose(s.rmse, row.at(prefix + "rmse"), what + " rmse");
  ExpectClose(s.mean, row.at(prefix + "mean"), what + " mean");
  ExpectClose(s.median, row.at(prefix + "median"), what + " median");
  ExpectClose(s.std, row.at(prefix + "std"), what + " std");
  ExpectClose(s.min, row.at(prefix + "min"), what + " min");
  ExpectClose(s.max, row.at(prefix + "max"), what + " max");
}

TEST(EvoPreset, TranslationAndRotationApeAndScaleEqualEvoApeOnEveryPublicPair) {
  const auto rows = ReadPeerCsv("peer_evo_ape.csv");
  ASSERT_EQ(rows.size(), 20u) << "peer_evo_ape.csv should hold 5 cases × none, rigid, similarity, origin";
  for (const auto& row : rows) {
    const std::string what = row.at("case") + " evo_ape " + row.at("alignment");
    const IngestedFlight f = IngestWith(row.at("case"), "preset: evo, alignment: " + row.at("alignment"));
    EXPECT_EQ(f.trajectory.ate.count, std::stol(row.at("pairs"))) << what << ": evo paired other samples";
    ExpectEvoStatistics(f.trajectory.ate, row, "trans_", what + " translation");
    ASSERT_EQ(f.trajectory.rotation_deg.count, f.trajectory.ate.count) << what;
    ExpectEvoStatistics(f.trajectory.rotation_deg, row, "rot_deg_", what + " rotation angle");
    ExpectClose(f.trajectory.sim3_scale, row.at("sim3_scale"), what + " Sim(3) scale");
  }
}

TEST(EvoPreset, RepeatedEstimateStampsArePairsAsInEvoAndLeftOutOfTheNoiseAnalysis) {
  // evo's V102.txt repeats 4 stamps: evo keeps every row and pairs each (798 pairs); keeping the
  // first of each, as the thesis preset does, gives 794 — the figures.
  const IngestedFlight evo = IngestWith("V102_full", "preset: evo");
  EXPECT_EQ(evo.vo_duplicates, 4);
  EXPECT_EQ(evo.trajectory.ate.count, 798);
  EXPECT_EQ(evo.repeated_times_left_out, 4);
  EXPECT_EQ(evo.timing.samples, 794) << "the noise analysis takes one sample per time";
  const IngestedFlight first = IngestWith("V102_full", "preset: evo, duplicate_times: keep_first");
  EXPECT_EQ(first.trajectory.ate.count, 794);
  EXPECT_EQ(first.repeated_times_left_out, 0);
  const IngestedFlight last = IngestWith("V102_full", "preset: evo, duplicate_times: keep_last");
  EXPECT_EQ(last.trajectory.ate.count, 794);
  EXPECT_NE(last.trajectory.ate.rmse, first.trajectory.ate.rmse) << "keep_last must keep other rows than keep_first";
}

TEST(RpgPreset, AteEqualsRpgWithItsAssociationAndDuplicateRule) {
  for (const auto& row : ReadPeerCsv("peer_ate.csv")) {
    if (row.at("peer") != "rpg") continue;
    const std::string what = row.at("case") + " rpg " + row.at("alignment");
    const IngestedFlight f = IngestWith(row.at("case"), "preset: rpg, alignment: " + row.at("alignment"));
    EXPECT_EQ(f.trajectory.ate.count, std::stol(row.at("pairs"))) << what;
    ExpectStatistics(f.trajectory.ate, row, "", what);
  }
  const Manifest m = LoadManifestText("name: p\ningest: {preset: rpg}\nflights:\n  - {name: a, " + CaseLogs("fr1_xyz") + "}\n",
                                      "p.yaml", "");
  EXPECT_EQ(m.ingest.alignment, estimation::AlignmentKind::kSimilarity);  // rpg's default align_type sim3
  EXPECT_EQ(m.ingest.association.method, estimation::AssociationMethod::kNearest);
  EXPECT_EQ(m.ingest.association.max_difference, 0.02);
  EXPECT_EQ(m.ingest.duplicate_times, DuplicateTimes::kKeepAll);
}

TEST(EvoPreset, ThePresetIsOnlyDefaultsAndTheThesisPresetIsTheOldDefault) {
  const auto load = [](const std::string& ingest) {
    return LoadManifestText("name: p\ningest: {" + ingest + "}\nflights:\n  - {name: a, " + CaseLogs("fr1_xyz") + "}\n",
                            "p.yaml", "")
        .ingest;
  };
  const IngestSpec evo = load("preset: evo, max_difference: 0.02");
  EXPECT_EQ(evo.association.method, estimation::AssociationMethod::kEvo);
  EXPECT_EQ(evo.association.max_difference, 0.02);
  EXPECT_EQ(evo.alignment, estimation::AlignmentKind::kRigid);
  const IngestSpec thesis = load("preset: thesis");
  const IngestSpec none = load("");
  EXPECT_EQ(thesis.association.method, estimation::AssociationMethod::kInterpolate);
  EXPECT_EQ(none.alignment, estimation::AlignmentKind::kNone);
  EXPECT_EQ(none.duplicate_times, DuplicateTimes::kKeepFirst);
  try {
    load("preset: evo_ape");
    ADD_FAILURE() << "an unknown preset was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("preset: unknown preset 'evo_ape'; expected thesis, evo or rpg"), std::string::npos)
        << e.what();
  }
}

TEST(PosYawGravity, WarnedOnKittisCameraFrameNotOnEuroc) {
  const auto warned = [](const IngestedFlight& f) {
    for (const std::string& n : f.notes) {
      if (n.rfind("warning: posyaw", 0) == 0) return n;
    }
    return std::string();
  };
  const IngestedFlight kitti = IngestWith("KITTI_00", "preset: evo, alignment: posyaw");
  EXPECT_NE(warned(kitti).find("KITTI pose file, whose camera frame has gravity along y"), std::string::npos)
      << warned(kitti);
  const IngestedFlight euroc = IngestWith("V102_full", "preset: evo, alignment: posyaw");
  EXPECT_EQ(warned(euroc), "") << "EuRoC's Vicon frame and this VIO's have z up";
  const IngestedFlight rpg = IngestWith("rpg_V1_02", "preset: rpg, alignment: posyaw");
  EXPECT_EQ(warned(rpg), "");
  // Stated, gravity along y makes posyaw yaw about y: KITTI's frames then align by a rotation
  // about y only (leaving y where it is), without the warning. (On these 500 frames the ORB
  // estimate is tilted against the ground truth by its drift, which no yaw about either axis
  // absorbs: both posyaw variants stay 3 times the rigid ATE.)
  const IngestedFlight about_y = IngestWith("KITTI_00", "preset: evo, alignment: posyaw, gravity: y");
  EXPECT_EQ(warned(about_y), "");
  const Eigen::Vector3d y = about_y.alignment.rotation * Eigen::Vector3d::UnitY();
  EXPECT_NEAR(y.y(), 1.0, 1e-12);
  const IngestedFlight rigid = IngestWith("KITTI_00", "preset: evo, alignment: rigid");
  EXPECT_GT(kitti.trajectory.ate.rmse, 2.0 * rigid.trajectory.ate.rmse) << "posyaw about z on KITTI is the issue's failure";
  std::cout << "KITTI 00 ATE RMSE: posyaw about z " << kitti.trajectory.ate.rmse << " m, about y "
            << about_y.trajectory.ate.rmse << " m, rigid " << rigid.trajectory.ate.rmse << " m\n";
}

}  // namespace
}  // namespace vodoe::doe
