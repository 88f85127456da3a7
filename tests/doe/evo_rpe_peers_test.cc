// evo_rpe's relative pose error and evo_ape's --n_to_align through `vodoe analyze`'s ingest
// (ingest.evo_rpe, ingest.align_frames; doe::IngestFlight) on the public pairs of
// tests/fixtures/ingest, against evo's own code on the same files (peer_evo_rpe.csv, made by
// tests/peers/evo_rpe_peers.py; the fixtures README has the command), and rpg's single-frame
// alignment (align_frames: 1) against its closed forms.
//
// Tolerance: 1e-9 relative, as for evo_ape (trajectory_peers_test.cc): the errors are closed forms
// on the same pairs; a floor of 1e-12 for errors that are zero up to rounding. The point-distance
// relations are differences of two distances, | ‖q_j − q_i‖ − ‖p_j − p_i‖ |: on KITTI (positions
// up to ~500 m, steps of ~1 m) the smallest of them is 2e-5 m, where the rounding of the positions
// (1e-16 × 500 m) is 3e-9 of it — measured 2.8e-14 m apart from evo, 1.3e-9 relative; their floor is
// 1e-12 m, i.e. 1e-10 % of the ~1 m steps for the ratio. The pair counts must be equal: the pairs are
// a discrete choice, so equal counts show the same pairs were formed.
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "doe/logged_campaign.h"
#include "doe/manifest.h"
#include "doe/scenario.h"
#include "estimation/ingest/first_pose_alignment.h"
#include "estimation/ingest/relative_pose_error.h"

namespace vodoe::doe {
namespace {

constexpr double kEvoTolerance = 1e-9;
constexpr double kZeroFloor = 1e-12;

std::string Fixture(const std::string& name) { return std::string(VODOE_SOURCE_DIR) + "/tests/fixtures/ingest/" + name; }

using Row = std::map<std::string, std::string>;

std::vector<Row> ReadPeerCsv(const std::string& name) {
  std::ifstream in(Fixture(name));
  EXPECT_TRUE(in.good()) << "missing fixture " << Fixture(name);
  std::vector<Row> rows;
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
    Row row;
    for (std::size_t i = 0; i < header.size() && i < fields.size(); ++i) row[header[i]] = fields[i];
    rows.push_back(row);
  }
  return rows;
}

std::string CaseLogs(const std::string& name) {
  const std::string d = Fixture("");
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

IngestedFlight IngestWith(const std::string& name, const std::string& ingest) {
  const std::string text = "name: peers\ningest: {" + ingest + "}\nflights:\n  - {name: " + name + ", " + CaseLogs(name) + "}\n";
  const Manifest m = LoadManifestText(text, "peers.yaml", "");
  return IngestFlight(m, m.flights[0]);
}

constexpr double kPointDistanceRatioFloor = 1e-10;  // %

double worst_relative = 0.0;  // the largest |ours − evo| / |evo| over the figures compared

void ExpectClose(double ours, const std::string& peer, const std::string& what, double floor = kZeroFloor) {
  const double p = std::stod(peer);
  EXPECT_NEAR(ours, p, std::max(kEvoTolerance * std::abs(p), floor)) << what;
  if (p != 0.0) worst_relative = std::max(worst_relative, std::abs(ours - p) / std::abs(p));
}

void ExpectEvoStatistics(const estimation::ErrorStatistics& s, const Row& row, const std::string& what) {
  const double floor = row.at("relation") == "point_distance_error_ratio" ? kPointDistanceRatioFloor : kZeroFloor;
  EXPECT_EQ(s.count, std::stol(row.at("pairs"))) << what << ": evo formed another number of pairs";
  for (const char* stat : {"rmse", "mean", "median", "std", "min", "max"}) {
    const double ours = std::string(stat) == "rmse" ? s.rmse : std::string(stat) == "mean" ? s.mean
                      : std::string(stat) == "median" ? s.median : std::string(stat) == "std" ? s.std
                      : std::string(stat) == "min" ? s.min : s.max;
    ExpectClose(ours, row.at(stat), what + " " + stat, floor);
  }
}

// The ingest keys of a fixture row's alignment (n_to_align −1: every pair).
std::string AlignmentKeys(const Row& row) {
  std::string keys = "preset: evo, alignment: " + row.at("alignment");
  if (row.at("n_to_align") != "-1") keys += ", align_frames: " + row.at("n_to_align");
  return keys;
}

std::string DeltaKey(const Row& row) {
  return row.at("delta") + "|" + row.at("delta_unit") + "|" + row.at("all_pairs") + "|" + row.at("pairs_from_reference");
}

TEST(EvoRpe, EveryDeltaAndPoseRelationEqualsEvoRpeOnEveryPublicPair) {
  const std::vector<Row> rows = ReadPeerCsv("peer_evo_rpe.csv");
  // One ingest per case and alignment, with every delta setting and relation of its rows.
  std::map<std::string, std::vector<Row>> groups;
  for (const Row& row : rows) {
    if (row.at("metric") == "rpe") groups[row.at("case") + " " + AlignmentKeys(row)].push_back(row);
  }
  ASSERT_EQ(groups.size(), 30u) << "peer_evo_rpe.csv should hold 5 cases × 6 alignments";
  std::size_t compared = 0;
  for (const auto& [key, group] : groups) {
    std::map<std::string, std::vector<std::string>> relations;  // delta setting -> relations, in order
    std::vector<std::string> settings;
    for (const Row& row : group) {
      if (!relations.count(DeltaKey(row))) settings.push_back(DeltaKey(row));
      relations[DeltaKey(row)].push_back(row.at("relation"));
    }
    std::string entries;
    for (const std::string& s : settings) {
      const Row& row = *std::find_if(group.begin(), group.end(), [&](const Row& r) { return DeltaKey(r) == s; });
      std::string list;
      for (const std::string& r : relations[s]) list += (list.empty() ? "" : ", ") + r;
      entries += (entries.empty() ? "" : ", ") + std::string("{delta: ") + row.at("delta") + ", delta_unit: " +
                 row.at("delta_unit") + ", all_pairs: " + (row.at("all_pairs") == "1" ? "true" : "false") +
                 ", pairs_from_reference: " + (row.at("pairs_from_reference") == "1" ? "true" : "false") +
                 ", relations: [" + list + "]}";
    }
    const IngestedFlight f = IngestWith(group[0].at("case"), AlignmentKeys(group[0]) + ", evo_rpe: [" + entries + "]");
    ASSERT_EQ(f.trajectory.evo_rpe.size(), group.size()) << key;
    // Results come in the manifest's order: settings, then relations.
    std::size_t k = 0;
    for (const std::string& s : settings) {
      for (const Row& row : group) {
        if (DeltaKey(row) != s) continue;
        const estimation::RelativePoseErrorResult& r = f.trajectory.evo_rpe[k++];
        ASSERT_EQ(estimation::PoseRelationName(r.relation), row.at("relation")) << key;
        ExpectEvoStatistics(r.statistics, row, key + " delta " + s + " " + row.at("relation"));
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 550u);
  std::cout << "worst relative difference from evo_rpe over 550 × 6 statistics: " << worst_relative << "\n";
}

TEST(EvoApe, AlignmentOnTheFirstFramesEqualsEvoApeNToAlign) {
  std::size_t compared = 0;
  for (const Row& row : ReadPeerCsv("peer_evo_rpe.csv")) {
    if (row.at("metric") != "ape") continue;
    const std::string what = row.at("case") + " evo_ape --n_to_align " + row.at("n_to_align") + " " + row.at("alignment");
    const IngestedFlight f = IngestWith(row.at("case"), AlignmentKeys(row));
    EXPECT_EQ(f.aligned_on, std::stol(row.at("n_to_align"))) << what;
    ExpectEvoStatistics(row.at("relation") == "trans_part" ? f.trajectory.ate : f.trajectory.rotation_deg, row,
                        what + " " + row.at("relation"));
    ++compared;
  }
  EXPECT_EQ(compared, 20u);
  std::cout << "worst relative difference from evo so far (RPE and --n_to_align APE): " << worst_relative << "\n";
}

TEST(EvoRpe, TheRigidPartOfTheAlignmentCancelsAndTheSimilarityScaleDoesNot) {
  // E = (Q_i⁻¹ Q_j)⁻¹ (P_i⁻¹ P_j): a rigid T applied to every P cancels; a scale multiplies the
  // estimate's relative translations.
  const std::string rpe = ", evo_rpe: {delta: 5, delta_unit: f, relations: [trans_part, angle_deg]}";
  const IngestedFlight none = IngestWith("V102", "preset: evo, alignment: none" + rpe);
  const IngestedFlight rigid = IngestWith("V102", "preset: evo, alignment: rigid" + rpe);
  const IngestedFlight sim = IngestWith("V102", "preset: evo, alignment: similarity" + rpe);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_NEAR(none.trajectory.evo_rpe[k].statistics.rmse, rigid.trajectory.evo_rpe[k].statistics.rmse, 1e-12);
  }
  EXPECT_NE(none.trajectory.evo_rpe[0].statistics.rmse, sim.trajectory.evo_rpe[0].statistics.rmse);
  EXPECT_NEAR(none.trajectory.evo_rpe[1].statistics.rmse, sim.trajectory.evo_rpe[1].statistics.rmse, 1e-12)
      << "a scale does not change rotations";
}

TEST(FirstPoseAlignment, RigidOnOneFrameIsTheOriginAlignmentAndPosYawKeepsRollAndPitch) {
  // rpg's alignSE3Single is evo's align_origin: the same transform, so the same errors.
  const IngestedFlight one = IngestWith("rpg_V1_02", "preset: evo, alignment: rigid, align_frames: 1");
  const IngestedFlight origin = IngestWith("rpg_V1_02", "preset: evo, alignment: origin");
  EXPECT_EQ(one.aligned_on, 1);
  EXPECT_NEAR(one.trajectory.ate.rmse, origin.trajectory.ate.rmse, 1e-12);
  EXPECT_NEAR(one.trajectory.rotation_deg.rmse, origin.trajectory.rotation_deg.rmse, 1e-10);
  EXPECT_LT(one.error.row(0).norm(), 1e-12) << "the first VO pose is put onto the first MOCAP pose";
  // posyaw on one frame: a pure yaw about z that also puts the first position on the first.
  const IngestedFlight yaw = IngestWith("rpg_V1_02", "preset: evo, alignment: posyaw, align_frames: 1");
  const Eigen::Matrix3d r = yaw.alignment.rotation;
  EXPECT_NEAR(r(2, 2), 1.0, 1e-12);
  EXPECT_NEAR((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_LT(yaw.error.row(0).norm(), 1e-12);
}

TEST(FirstPoseAlignment, PosYawYawIsTheAngleThatMaximisesTheTraceAsRpgsGetBestYaw) {
  // A known case: the estimate's first orientation is the truth's turned by 30° about z and tilted
  // by 5° about x; the best yaw is 30° back (rpg: θ maximising tr(R_z(θ) R_es R_gtᵀ)).
  const Eigen::Matrix3d truth = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const double yaw = 30.0 * std::numbers::pi / 180.0;
  const Eigen::Matrix3d est = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * truth;
  const estimation::Alignment a = estimation::AlignFirstPose(estimation::AlignmentKind::kPosYaw, Eigen::Vector3d(1, 2, 3), est,
                                                             Eigen::Vector3d(0, 0, 1), truth);
  const Eigen::Matrix3d expected = Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_NEAR((a.rotation - expected).norm(), 0.0, 1e-12);
  EXPECT_NEAR((a.Apply(Eigen::Vector3d(1, 2, 3)) - Eigen::Vector3d(0, 0, 1)).norm(), 0.0, 1e-12);
  // The trace is maximal there: a small yaw either way lowers it.
  const auto trace = [&](double t) {
    return (Eigen::AngleAxisd(t, Eigen::Vector3d::UnitZ()).toRotationMatrix() * est * truth.transpose()).trace();
  };
  EXPECT_GT(trace(-yaw), trace(-yaw + 1e-3));
  EXPECT_GT(trace(-yaw), trace(-yaw - 1e-3));
  EXPECT_THROW(estimation::AlignFirstPose(estimation::AlignmentKind::kSimilarity, Eigen::Vector3d::Zero(), est,
                                          Eigen::Vector3d::Zero(), truth),
               std::invalid_argument);
}

TEST(EvoRpe, BadSettingsAreOneLineErrorsNamingTheKey) {
  const auto message = [](const std::string& ingest) {
    try {
      IngestWith("V102", ingest);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("evo_rpe: {delta: 1.5, delta_unit: f}").find("evo_rpe.delta"), std::string::npos)
      << message("evo_rpe: {delta: 1.5, delta_unit: f}");
  EXPECT_NE(message("evo_rpe: {delta: 1, delta_unit: d}").find("angle units"), std::string::npos);
  EXPECT_NE(message("evo_rpe: {relations: [angle]}").find("unknown pose relation 'angle'"), std::string::npos);
  EXPECT_NE(message("align_frames: 5, align_seconds: 2").find("not both"), std::string::npos);
  EXPECT_NE(message("alignment: similarity, align_frames: 1").find("2 or more pairs"), std::string::npos)
      << message("alignment: similarity, align_frames: 1");
  EXPECT_NE(message("align_frames: 100000").find("only 121 pairs"), std::string::npos);
  // A delta longer than the flight is a note, not a failure: the other figures stand.
  const IngestedFlight f = IngestWith("V102", "evo_rpe: {delta: 1000, delta_unit: m}");
  ASSERT_EQ(f.trajectory.evo_rpe.size(), 2u);
  EXPECT_EQ(f.trajectory.evo_rpe[0].statistics.count, 0);
  bool noted = false;
  for (const std::string& n : f.notes) noted = noted || n.find("evo RPE not computed") != std::string::npos;
  EXPECT_TRUE(noted);
}

}  // namespace
}  // namespace vodoe::doe
