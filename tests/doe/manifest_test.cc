// Campaign manifests (doe/manifest.h): the defaults of the ingest section are the documented
// ones, the factors are parsed as a scenario's (same checks, manifest line numbers), paths are
// resolved against the manifest's directory, and every unknown key, bad value, missing or unknown
// level is an error naming file:line:column, the flight and the factor.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "doe/manifest.h"
#include "doe/yaml_reader.h"

namespace vodoe::doe {
namespace {

const char* const kFactors =
    "name: bench\n"                                          // 1
    "factors:\n"                                             // 2
    "  - {name: height, unit: m, levels: [1, 2]}\n"          // 3
    "  - {name: yf, levels: [\"no\", \"yes\"]}\n";           // 4

const char* const kFlights =
    "flights:\n"
    "  - {name: run01, vo: logs/run01_vo.txt, mocap: logs/run01_mocap.txt, levels: {height: 1, yf: \"no\"}}\n"
    "  - {name: run02, vo: /data/run02_vo.txt, mocap: run02_mocap.txt, levels: {height: 2.0, yf: \"yes\"},\n"
    "     time_offset: -0.25}\n";

std::string ErrorOf(const std::string& text) {
  try {
    LoadManifestText(text, "campaign.yaml", "/work/c");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(Manifest, DefaultsAreTheDocumentedOnes) {
  const Manifest m = LoadManifestText(std::string(kFactors) + kFlights, "campaign.yaml", "/work/c");
  EXPECT_EQ(m.name, "bench");
  ASSERT_EQ(m.factors.size(), 2u);
  EXPECT_TRUE(m.factors[0].IsQuantitative());
  EXPECT_FALSE(m.factors[1].IsQuantitative());
  EXPECT_EQ(m.ingest.format, LogFormat::kTum);
  EXPECT_EQ(m.ingest.columns.t, "t");
  EXPECT_EQ(m.ingest.columns.z, "z");
  EXPECT_EQ(m.ingest.alignment, estimation::AlignmentKind::kNone);
  EXPECT_EQ(m.ingest.association.method, estimation::AssociationMethod::kInterpolate);
  EXPECT_EQ(m.ingest.association.time_offset, 0.0);
  EXPECT_EQ(m.ingest.association.max_difference, 0.02);
  EXPECT_EQ(m.ingest.association.max_gap, 0.1);
  EXPECT_EQ(m.ingest.resample, estimation::ResamplePolicy::kAuto);
  EXPECT_EQ(m.ingest.resample_tolerance, 0.5);
  EXPECT_NO_THROW(m.ingest.association.Validate());
  EXPECT_EQ(DescribeAnalysis(m.analysis), DescribeAnalysis(AnalysisSpec{}));
  ASSERT_EQ(m.flights.size(), 2u);
  EXPECT_EQ(m.flights[0].vo_path, "/work/c/logs/run01_vo.txt");
  EXPECT_EQ(m.flights[1].vo_path, "/data/run02_vo.txt");
  EXPECT_EQ(m.flights[1].mocap_path, "/work/c/run02_mocap.txt");
  EXPECT_EQ(m.flights[0].level_index, (std::vector<int>{0, 0}));
  EXPECT_EQ(m.flights[1].level_index, (std::vector<int>{1, 1}));  // 2.0 names the level written 2
  EXPECT_EQ(m.flights[0].time_offset, 0.0);
  EXPECT_EQ(m.flights[1].time_offset, -0.25);
  EXPECT_EQ(m.flights[0].where, "campaign.yaml:6:5: flights[0]");
}

TEST(Manifest, IngestAndAnalysisSectionsAreRead) {
  const Manifest m = LoadManifestText(std::string(kFactors) +
                                          "ingest: {format: csv, columns: {t: time, x: px}, time_offset: 0.5,\n"
                                          "         alignment: rigid, association: nearest, max_difference: 0.01,\n"
                                          "         max_gap: 0.05, resample: never, resample_tolerance: 0.3}\n"
                                          "analysis: {noise_model: nk}\n" +
                                          kFlights,
                                      "campaign.yaml", "");
  EXPECT_EQ(m.ingest.format, LogFormat::kCsv);
  EXPECT_EQ(m.ingest.columns.t, "time");
  EXPECT_EQ(m.ingest.columns.x, "px");
  EXPECT_EQ(m.ingest.columns.y, "y");
  EXPECT_EQ(m.ingest.alignment, estimation::AlignmentKind::kRigid);
  EXPECT_EQ(m.ingest.association.method, estimation::AssociationMethod::kNearest);
  EXPECT_EQ(m.ingest.association.max_difference, 0.01);
  EXPECT_EQ(m.ingest.association.max_gap, 0.05);
  EXPECT_EQ(m.ingest.resample, estimation::ResamplePolicy::kNever);
  EXPECT_EQ(m.ingest.resample_tolerance, 0.3);
  EXPECT_EQ(m.analysis.noise_model, estimation::NoiseModelKind::kNK);
  EXPECT_EQ(m.flights[0].time_offset, 0.5);    // the ingest default
  EXPECT_EQ(m.flights[1].time_offset, -0.25);  // the flight's own
  EXPECT_EQ(m.flights[0].vo_path, "logs/run01_vo.txt");
}

TEST(Manifest, LogsMayGiveTheirOwnFormatAndTheNewIngestKeysAreRead) {
  const Manifest m = LoadManifestText(
      std::string(kFactors) +
          "ingest: {format: tum, duplicate_times: average, alignment: posyaw, align_seconds: 10,\n"  // 5
          "         rpe_lengths: [1, 2.5], rpe_max_length_difference: 0.1,\n"                     // 6
          "         columns: {qx: a, qy: b, qz: c, qw: d}}\n"                                       // 7
          "flights:\n"                                                                              // 8
          "  - name: run01\n"                                                                       // 9
          "    vo: {path: kitti/00.txt, format: kitti, times: kitti/times.txt}\n"                  // 10
          "    mocap: {path: mav0/data.csv, format: euroc}\n"
          "    levels: {height: 1, yf: \"no\"}\n"
          "  - {name: run02, vo: v.txt, mocap: {path: m.txt}, levels: {height: 2, yf: \"no\"}}\n",
      "campaign.yaml", "/work/c");
  EXPECT_EQ(m.ingest.duplicate_times, DuplicateTimes::kAverage);
  EXPECT_EQ(m.ingest.alignment, estimation::AlignmentKind::kPosYaw);
  EXPECT_EQ(m.ingest.align_seconds, 10.0);
  EXPECT_EQ(m.ingest.rpe_lengths, (std::vector<double>{1.0, 2.5}));
  EXPECT_EQ(m.ingest.rpe_max_length_difference, 0.1);
  EXPECT_TRUE(m.ingest.columns.quaternion_required);
  EXPECT_EQ(m.ingest.columns.qw, "d");
  EXPECT_EQ(m.flights[0].vo.format, LogFormat::kKitti);
  EXPECT_EQ(m.flights[0].vo.path, "/work/c/kitti/00.txt");
  EXPECT_EQ(m.flights[0].vo.times_path, "/work/c/kitti/times.txt");
  EXPECT_EQ(m.flights[0].mocap.format, LogFormat::kEuroc);
  EXPECT_EQ(m.flights[1].vo.format, LogFormat::kTum);
  EXPECT_EQ(m.flights[1].mocap.format, LogFormat::kTum);
  EXPECT_EQ(m.flights[1].mocap_path, "/work/c/m.txt");
  EXPECT_TRUE(LoadManifestText(std::string(kFactors) + kFlights, "c.yaml", "").ingest.rpe_lengths.empty());  // auto
}

TEST(Manifest, BadLogEntriesAreErrorsNamingTheKey) {
  const std::string f = std::string(kFactors) + "flights:\n  - {name: a, levels: {height: 1, yf: \"no\"}, mocap: m.txt, vo: ";
  EXPECT_NE(ErrorOf(f + "{path: v.txt, format: kitti}}\n").find("campaign.yaml:6:") , std::string::npos);
  EXPECT_NE(ErrorOf(f + "{path: v.txt, format: kitti}}\n").find("a kitti log needs its times file"), std::string::npos);
  EXPECT_NE(ErrorOf(f + "{path: v.txt, format: rosbag}}\n").find("vo.format: Unknown log format 'rosbag'; expected tum, euroc, kitti or csv"),
            std::string::npos)
      << ErrorOf(f + "{path: v.txt, format: rosbag}}\n");
  EXPECT_NE(ErrorOf(f + "{path: v.txt, times: t.txt}}\n").find("a times file belongs to a kitti log only"), std::string::npos);
  EXPECT_NE(ErrorOf(f + "{path: v.txt, fmt: tum}}\n").find("unknown key 'fmt'"), std::string::npos);
  EXPECT_NE(ErrorOf(f + "m.txt}\n").find("names the same file for its VO and its MOCAP log"), std::string::npos);
  EXPECT_NE(ErrorOf(std::string(kFactors) + "ingest: {duplicate_times: keep_middle}\n" + kFlights)
                .find("campaign.yaml:5:27: ingest.duplicate_times: Unknown duplicate_times policy 'keep_middle'"),
            std::string::npos)
      << ErrorOf(std::string(kFactors) + "ingest: {duplicate_times: keep_middle}\n" + kFlights);
  EXPECT_NE(ErrorOf(std::string(kFactors) + "ingest: {rpe_lengths: [1, -2]}\n" + kFlights).find("ingest.rpe_lengths: expected positive"),
            std::string::npos);
  EXPECT_NE(ErrorOf(std::string(kFactors) + "ingest: {align_seconds: -1}\n" + kFlights).find("ingest.align_seconds"),
            std::string::npos);
  EXPECT_NE(ErrorOf(std::string(kFactors) + "ingest: {columns: {qx: a}}\n" + kFlights).find("all four quaternion columns"),
            std::string::npos);
}

TEST(Manifest, UnknownKeysAreErrorsWithLineAndColumn) {
  EXPECT_NE(ErrorOf(std::string(kFactors) + "seed: 3\n" + kFlights).find("campaign.yaml:5:1: unknown key 'seed'"),
            std::string::npos)
      << ErrorOf(std::string(kFactors) + "seed: 3\n" + kFlights);
  EXPECT_NE(ErrorOf(std::string(kFactors) + "ingest:\n  format: tum\n  offset: 0.1\n" + kFlights)
                .find("campaign.yaml:7:3: ingest: unknown key 'offset'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(std::string(kFactors) + "ingest: {alignment: affine}\n" + kFlights)
                .find("campaign.yaml:5:21: ingest.alignment: Unknown alignment 'affine'"),
            std::string::npos)
      << ErrorOf(std::string(kFactors) + "ingest: {alignment: affine}\n" + kFlights);
  EXPECT_NE(ErrorOf(std::string(kFactors) + "ingest: {max_gap: -1}\n" + kFlights).find("ingest.max_gap: expected a positive"),
            std::string::npos);
  EXPECT_NE(ErrorOf(std::string(kFactors) +
                    "flights:\n  - {name: a, vo: v, mocap: m, level: {height: 1, yf: \"no\"}}\n")
                .find("campaign.yaml:6:32: flights[0]: unknown key 'level'"),
            std::string::npos)
      << ErrorOf(std::string(kFactors) + "flights:\n  - {name: a, vo: v, mocap: m, level: {height: 1, yf: \"no\"}}\n");
  EXPECT_NE(ErrorOf(std::string(kFactors) + "analysis: {noise: nk}\n" + kFlights).find("campaign.yaml:5:12"),
            std::string::npos);
}

TEST(Manifest, FactorErrorsKeepTheManifestsLineNumbers) {
  // The factors go through the scenario parser; its messages must point into the manifest.
  const std::string text =
      "name: bench\n"
      "ingest: {format: tum}\n"
      "factors:\n"
      "  - {name: height, unit: m, levels: [1, 2]}\n"
      "  - {name: yf, levels: []}\n" +
      std::string(kFlights);
  EXPECT_NE(ErrorOf(text).find("campaign.yaml:5:"), std::string::npos) << ErrorOf(text);
  // A manifest's factor may have one level (trials of one condition), not none.
  EXPECT_NE(ErrorOf(text).find("a factor needs one or more"), std::string::npos) << ErrorOf(text);
  // Without factors, a flight that names levels is told the manifest has none.
  const std::string none = ErrorOf("name: x\n" + std::string(kFlights));
  EXPECT_NE(none.find("campaign.yaml:3:"), std::string::npos) << none;
  EXPECT_NE(none.find("flight 'run01' names a level of factor 'height', but the manifest has no factors"), std::string::npos)
      << none;
}

TEST(Manifest, MissingAndUnknownLevelsNameTheFlightAndFactor) {
  const std::string missing = ErrorOf(std::string(kFactors) +
                                      "flights:\n"
                                      "  - {name: run01, vo: v, mocap: m, levels: {height: 1}}\n");
  EXPECT_NE(missing.find("campaign.yaml:6:"), std::string::npos) << missing;
  EXPECT_NE(missing.find("flight 'run01' does not name its level of factor 'yf'"), std::string::npos) << missing;
  const std::string wrong = ErrorOf(std::string(kFactors) +
                                    "flights:\n"
                                    "  - {name: run01, vo: v, mocap: m, levels: {height: 1.5, yf: \"no\"}}\n");
  EXPECT_NE(wrong.find("flight 'run01' names the level '1.5' of factor 'height', which is not one of its levels (1, 2)"),
            std::string::npos)
      << wrong;
  const std::string unknown = ErrorOf(std::string(kFactors) +
                                      "flights:\n"
                                      "  - {name: run01, vo: v, mocap: m, levels: {height: 1, yf: \"no\", light: 100}}\n");
  EXPECT_NE(unknown.find("unknown key 'light'; the keys allowed here are: height, yf"), std::string::npos) << unknown;
  const std::string twice = ErrorOf(std::string(kFactors) +
                                    "flights:\n"
                                    "  - {name: r, vo: v, mocap: m, levels: {height: 1, yf: \"no\"}}\n"
                                    "  - {name: r, vo: v, mocap: m, levels: {height: 2, yf: \"no\"}}\n");
  EXPECT_NE(twice.find("campaign.yaml:7:"), std::string::npos) << twice;
  EXPECT_NE(twice.find("the flight 'r' is listed twice"), std::string::npos) << twice;
  EXPECT_NE(ErrorOf(std::string(kFactors) + "flights:\n  - {name: a/b, vo: v, mocap: m, levels: {height: 1, yf: \"no\"}}\n")
                .find("may contain only letters"),
            std::string::npos);
  EXPECT_NE(ErrorOf(std::string(kFactors) + "flights:\n  - {name: a, mocap: m, levels: {height: 1, yf: \"no\"}}\n")
                .find("the required key 'vo' is missing"),
            std::string::npos);
  EXPECT_NE(ErrorOf(std::string(kFactors) + "flights: []\n").find("one or more flights"), std::string::npos);
}

}  // namespace
}  // namespace vodoe::doe
