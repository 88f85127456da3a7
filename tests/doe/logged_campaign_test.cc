// The known-truth check of `vodoe analyze` (doe/logged_campaign.h): four thesis flights are
// simulated, their VO positions written as TUM logs on a VO clock that lags the MOCAP clock by a
// known offset — once in the MOCAP frame, once in a frame rotated and translated by a known
// rigid transform — with the simulator's 240 Hz MOCAP series as the ground-truth TUM log. The
// ingest must give back the simulator's own VO error series: exactly up to the MOCAP noise with
// no alignment, and with rigid alignment up to the rigid part of the error that the fit over the
// flight absorbs (checked against the reported transform). The fitted N per axis must agree with
// the fit to the simulated flight's own error series. Bad paths and malformed lines are errors
// naming the flight, file and line.
//
// Bounds. The MOCAP samples are truth + white noise of σ_m = 0.2 mm per axis; the simulator's
// VO and MOCAP truths are both the linear interpolant of the 500 Hz physics states, so the
// MOCAP interpolated at a VO time differs from the VO truth by the interpolated noise (RMS ≤ σ_m)
// plus the chord error a·h²/8 (h = 1/240 s, a ≤ 5 m/s²: 1.1e-5 m). Per sample the difference is
// within 6 σ_m + that (a 6σ event has probability 2e-9 per value; the test compares ~2e4).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <utility>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <unistd.h>

#include "doe/design.h"
#include "doe/flight_analysis.h"
#include "doe/flight_setup.h"
#include "doe/logged_campaign.h"
#include "doe/manifest.h"
#include "doe/scenario.h"
#include "doe/yaml_reader.h"

namespace vodoe::doe {
namespace {

constexpr double kMocapNoise = 2e-4;  // m, the thesis scenario's flight.mocap.position_noise
constexpr double kChordError = 5.0 / (240.0 * 240.0) / 8.0;
constexpr double kSampleBound = 6.0 * kMocapNoise + kChordError;
constexpr double kRmsBound = 1.25 * kMocapNoise;
constexpr double kRigidAngleBound = 1e-4;        // rad
constexpr double kRigidTranslationBound = 2e-4;  // m
constexpr double kSeTolerance = 3.0;             // standard errors of a fitted N
constexpr double kClockOffset = 0.137;  // s: VO clock + offset = MOCAP clock
constexpr int kFlights = 4;

namespace fs = std::filesystem;

struct Flight {
  sim::FlightRecord record;
  FlightResult own;  // AnalyzeFlight on the simulated record
};

class LoggedCampaignTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("vodoe_logged_campaign_" + std::to_string(::getpid())));
    fs::create_directories(*dir_);
    const Scenario s = LoadEmbeddedScenario("thesis");
    const Design d = BuildScenarioDesign(s);
    rotation_ = new Eigen::Matrix3d(Eigen::AngleAxisd(0.5, Eigen::Vector3d(0.2, 0.3, 1.0).normalized()).toRotationMatrix());
    translation_ = new Eigen::Vector3d(2.0, -1.0, 0.5);
    flights_ = new std::vector<Flight>;
    // Runs 1–4 of the thesis' standard order: height × TAV at yf = no, light = 100 lx — a full
    // 2² factorial in the manifest's two factors.
    for (int k = 0; k < kFlights; ++k) {
      sim::FlightOptions options = s.simulation.flight;
      options.record_mocap = true;
      // Flight 2 with timestamp jitter, so that the VO times fall between MOCAP samples.
      if (k == 1) options.vo.jitter = 0.004;
      const sim::FlightSpec spec = MakeFlightSpec(s, d, d.runs[static_cast<std::size_t>(k)]);
      Flight f{sim::SimulateFlight(spec, options), {}};
      f.own = AnalyzeFlight(f.record, s.analysis);
      const std::string n = "run0" + std::to_string(k + 1);
      WriteTum(*dir_ / (n + "_vo.txt"), f.record.vo_t, f.record.vo_position, -kClockOffset,
               Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
      WriteTum(*dir_ / (n + "_vo_rotated.txt"), f.record.vo_t, f.record.vo_position, -kClockOffset, *rotation_,
               *translation_);
      WriteTum(*dir_ / (n + "_mocap.txt"), f.record.mocap_t, f.record.mocap_position, 0.0, Eigen::Matrix3d::Identity(),
               Eigen::Vector3d::Zero());
      flights_->push_back(std::move(f));
    }
    same_frame_ = new LoggedCampaign(AnalyzeLoggedCampaignDetailed(ManifestFor("none", "")));
    rotated_ = new LoggedCampaign(AnalyzeLoggedCampaignDetailed(ManifestFor("rigid", "_rotated")));
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(*dir_, ec);
    delete same_frame_;
    delete rotated_;
    delete flights_;
    delete rotation_;
    delete translation_;
    delete dir_;
  }

  // A TUM log of positions R p + t at times t_i + clock (identity attitude: only the position is read).
  static void WriteTum(const fs::path& path, const Eigen::VectorXd& t, const Eigen::MatrixX3d& p, double clock,
                       const Eigen::Matrix3d& r, const Eigen::Vector3d& shift) {
    std::ofstream out(path);
    out.precision(17);
    out << "# timestamp tx ty tz qx qy qz qw\n";
    for (Eigen::Index i = 0; i < t.size(); ++i) {
      const Eigen::Vector3d q = r * p.row(i).transpose() + shift;
      out << t[i] + clock << ' ' << q.x() << ' ' << q.y() << ' ' << q.z() << " 0 0 0 1\n";
    }
  }

  static std::string ManifestText(const std::string& alignment, const std::string& vo_suffix) {
    std::string text =
        "name: logged-test\n"
        "factors:\n"
        "  - {name: height, unit: m, levels: [1, 2]}\n"
        "  - {name: tav, unit: rad/s, levels: [0.2, 0.6]}\n"
        "ingest: {format: tum, time_offset: " + std::to_string(kClockOffset) + ", alignment: " + alignment + "}\n"
        "flights:\n";
    const char* levels[kFlights] = {"{height: 1, tav: 0.2}", "{height: 2, tav: 0.2}", "{height: 1, tav: 0.6}",
                                    "{height: 2, tav: 0.6}"};
    for (int k = 0; k < kFlights; ++k) {
      const std::string n = "run0" + std::to_string(k + 1);
      text += "  - {name: " + n + ", vo: " + n + "_vo" + vo_suffix + ".txt, mocap: " + n + "_mocap.txt, levels: " +
              levels[k] + "}\n";
    }
    return text;
  }
  static Manifest ManifestFor(const std::string& alignment, const std::string& vo_suffix) {
    return LoadManifestText(ManifestText(alignment, vo_suffix), (*dir_ / "campaign.yaml").string(), dir_->string());
  }

  static std::string ErrorOf(const Manifest& m) {
    try {
      AnalyzeLoggedCampaign(m);
    } catch (const LoggedFlightError& e) {
      return e.what();
    }
    return "";
  }

  static fs::path* dir_;
  static Eigen::Matrix3d* rotation_;
  static Eigen::Vector3d* translation_;
  static std::vector<Flight>* flights_;
  static LoggedCampaign* same_frame_;
  static LoggedCampaign* rotated_;
};

fs::path* LoggedCampaignTest::dir_ = nullptr;
Eigen::Matrix3d* LoggedCampaignTest::rotation_ = nullptr;
Eigen::Vector3d* LoggedCampaignTest::translation_ = nullptr;
std::vector<Flight>* LoggedCampaignTest::flights_ = nullptr;
LoggedCampaign* LoggedCampaignTest::same_frame_ = nullptr;
LoggedCampaign* LoggedCampaignTest::rotated_ = nullptr;

TEST_F(LoggedCampaignTest, SameFrameRecoversTheSimulatedErrorUpToMocapNoise) {
  for (int k = 0; k < kFlights; ++k) {
    const Flight& f = (*flights_)[static_cast<std::size_t>(k)];
    const IngestedFlight& in = same_frame_->flights[static_cast<std::size_t>(k)];
    // Every VO sample lies in the MOCAP span once the offset is applied (rounding may lose the last).
    EXPECT_GE(in.associated, f.record.vo_t.size() - 1) << in.name;
    EXPECT_EQ(in.dropped_in_gap, 0);
    EXPECT_FALSE(in.resampled) << in.name << ": max relative interval deviation " << in.timing.max_relative_deviation;
    double sum_sq = 0.0, worst = 0.0;
    for (Eigen::Index i = 0; i < in.associated; ++i) {
      const Eigen::Index row = in.vo_index[static_cast<std::size_t>(i)];
      EXPECT_NEAR(in.t[i], f.record.vo_t[row], 1e-9);
      const double d = (in.error.row(i) - f.record.vo_error.row(row)).cwiseAbs().maxCoeff();
      worst = std::max(worst, d);
      sum_sq += (in.error.row(i) - f.record.vo_error.row(row)).squaredNorm();
    }
    const double rms = std::sqrt(sum_sq / (3.0 * static_cast<double>(in.associated)));
    EXPECT_LE(worst, kSampleBound) << in.name;
    EXPECT_LE(rms, kRmsBound) << in.name;
    // The difference is the MOCAP noise, not nothing: the comparison is not vacuous.
    EXPECT_GE(rms, 0.5 * kMocapNoise) << in.name;
    EXPECT_EQ(in.alignment.kind, estimation::AlignmentKind::kNone);
    EXPECT_TRUE(in.alignment.rotation.isIdentity(0.0));
    // The rate: eq. 1.3 on the kept times, the simulator's 15 Hz.
    EXPECT_NEAR(in.rate_hz, 15.0, 15.0 * 1e-3) << in.name;
  }
}

TEST_F(LoggedCampaignTest, RigidAlignmentRecoversTheFrameAndTheErrorUpToItsRigidPart) {
  const Eigen::Matrix3d& r0 = *rotation_;
  const Eigen::Vector3d& t0 = *translation_;
  for (int k = 0; k < kFlights; ++k) {
    const Flight& f = (*flights_)[static_cast<std::size_t>(k)];
    const IngestedFlight& in = rotated_->flights[static_cast<std::size_t>(k)];
    // The estimated VO → MOCAP transform undoes the known one up to a small rigid motion
    // (r*, t*) that the least-squares fit takes from the error itself.
    const Eigen::Matrix3d r_star = in.alignment.rotation * r0;
    const Eigen::Vector3d t_star = in.alignment.rotation * t0 + in.alignment.translation;
    // That rigid part is the least-squares rigid fit of the VO track onto the true track —
    // centimetres and degrees on the thesis' drifting errors (printed below) — and the MOCAP
    // noise moves it only by about σ_m/√n (6 µm, 1e-5 rad at n ≈ 1000): bounds at 10 times that.
    Eigen::MatrixX3d vo_rows(in.associated, 3), truth_rows(in.associated, 3);
    for (Eigen::Index i = 0; i < in.associated; ++i) {
      vo_rows.row(i) = f.record.vo_position.row(in.vo_index[static_cast<std::size_t>(i)]);
      truth_rows.row(i) = f.record.vo_truth.row(in.vo_index[static_cast<std::size_t>(i)]);
    }
    const estimation::Alignment ref = estimation::AlignPointSets(vo_rows, truth_rows, estimation::AlignmentKind::kRigid);
    EXPECT_LT(Eigen::AngleAxisd(r_star * ref.rotation.transpose()).angle(), kRigidAngleBound) << in.name;
    EXPECT_LT((t_star - ref.translation).norm(), kRigidTranslationBound) << in.name;
    std::printf("%s: rigid part of the VO error absorbed by the alignment: %.3g rad, %.3g m\n", in.name.c_str(),
                Eigen::AngleAxisd(r_star).angle(), t_star.norm());
    // With that rigid part removed, the error is the simulator's, up to the MOCAP noise.
    double worst = 0.0;
    for (Eigen::Index i = 0; i < in.associated; ++i) {
      const Eigen::Index row = in.vo_index[static_cast<std::size_t>(i)];
      const Eigen::Vector3d v = f.record.vo_position.row(row).transpose();
      const Eigen::Vector3d rigid_part = (r_star - Eigen::Matrix3d::Identity()) * v + t_star;
      const Eigen::Vector3d d = in.error.row(i).transpose() - rigid_part - f.record.vo_error.row(row).transpose();
      worst = std::max(worst, d.cwiseAbs().maxCoeff());
    }
    EXPECT_LE(worst, kSampleBound) << in.name;
    // The fit is a least-squares minimum: its residual is no larger than with the true frame.
    const IngestedFlight& same = same_frame_->flights[static_cast<std::size_t>(k)];
    const double rms_true_frame = std::sqrt(same.error.squaredNorm() / static_cast<double>(same.associated));
    EXPECT_LE(in.alignment.rms, rms_true_frame * (1.0 + 1e-12)) << in.name;
  }
}

TEST_F(LoggedCampaignTest, FittedNoiseAgreesWithTheSimulatedFlightsOwnFit) {
  // The MOCAP noise adds white noise N_m = σ_m / sqrt(15 Hz) in quadrature to the error; the rest
  // is the difference between two fits of nearly the same series (rigid: with its rigid part
  // removed), judged by the larger standard error of the two fits. Where N is resolved (N above
  // 10 SE in both fits, the y axes of some runs) that is a tight test; elsewhere only a consistency check.
  int resolved = 0;
  for (const LoggedCampaign* campaign : {same_frame_, rotated_}) {
    for (int k = 0; k < kFlights; ++k) {
      const Flight& f = (*flights_)[static_cast<std::size_t>(k)];
      const FlightResult& r = campaign->results.flights[static_cast<std::size_t>(k)];
      for (int a = 0; a < kAxes; ++a) {
        const double own = f.own.noise[a].fit.n, got = r.noise[a].fit.n;
        const double expected = std::sqrt(own * own + kMocapNoise * kMocapNoise / 15.0);
        double se = 0.0;
        for (double e : {f.own.noise[a].se.n, r.noise[a].se.n}) {
          if (std::isfinite(e)) se = std::max(se, e);
        }
        const std::string where = "run " + std::to_string(k + 1) + " axis " + kAxisNames[a] + ": own fit " +
                                  std::to_string(own) + ", ingested " + std::to_string(got);
        if (se == 0.0) {
          // Both fits hold N at its bound 0: the white noise is not resolved next to the others.
          EXPECT_LE(got, 1.05 * expected) << where;
        } else if (!(own > 10.0 * f.own.noise[a].se.n && got > 10.0 * r.noise[a].se.n)) {
          // Not resolved in one of the fits (within 10 SE of the bound 0; e.g. the rigid
          // alignment took part of a white noise of 1e-4 next to a random walk of 1e-2): the
          // estimate's distribution is cut at 0 and its SE bounds an excess, not a shortfall.
          EXPECT_LE(got, 1.05 * expected + kSeTolerance * se) << where;
        } else {
          EXPECT_NEAR(got, expected, 0.05 * expected + kSeTolerance * se) << where;
          ++resolved;
        }
        EXPECT_FALSE(r.noise[a].truth_known);
        EXPECT_EQ(r.noise[a].truth.n, 0.0);
      }
    }
  }
  EXPECT_GE(resolved, 2);  // tight comparisons happened (N resolved in both fits)
}

TEST_F(LoggedCampaignTest, RunsAreTheFlightsAndTheCampaignIsAnalysed) {
  const CampaignResults& r = rotated_->results;
  EXPECT_EQ(r.scenario_name, "logged-test");
  EXPECT_EQ(r.campaigns, 1);
  ASSERT_EQ(r.flights.size(), static_cast<std::size_t>(kFlights));
  ASSERT_EQ(r.design.runs.size(), static_cast<std::size_t>(kFlights));
  EXPECT_EQ(r.design.design_points, 4);
  for (int k = 0; k < kFlights; ++k) {
    const FlightResult& f = r.flights[static_cast<std::size_t>(k)];
    EXPECT_EQ(f.run, k + 1);
    EXPECT_EQ(f.design_point, k);  // height fastest, as Table 1.1's standard order
    EXPECT_EQ(f.replicate, 0);
    EXPECT_EQ(f.status, "logged");
    EXPECT_TRUE(std::isnan(f.tracking_rms));
    EXPECT_EQ(f.vo_samples, rotated_->flights[static_cast<std::size_t>(k)].associated);
    EXPECT_TRUE(f.ident.ok) << f.ident.error;
  }
  EXPECT_EQ(r.design.runs[1].levels[0].label, "2");
  EXPECT_EQ(r.design.runs[2].levels[1].label, "0.6");
  // 4 runs, 2 two-level factors: 2way leaves no error d.f., so auto picks main effects.
  EXPECT_EQ(r.anova_model, "main");
  ASSERT_EQ(r.anova.size(), 1u);
  EXPECT_EQ(r.anova[0].responses.size(), ResponseNames(r.noise_model).size());
  int analysed = 0;
  for (const ResponseAnova& a : r.anova[0].responses) analysed += a.ok;
  EXPECT_GT(analysed, 0);
}

TEST(LoggedDesign, TwoFlightsAtOneCellAreReplicates) {
  // No logs are read to build the run sheet, so this needs no simulated flights.
  const Manifest m = LoadManifestText(
      "factors:\n"
      "  - {name: height, unit: m, levels: [1, 2]}\n"
      "  - {name: tav, unit: rad/s, levels: [0.2, 0.6]}\n"
      "flights:\n"
      "  - {name: a, vo: a_vo.txt, mocap: a_mocap.txt, levels: {height: 1, tav: 0.6}}\n"
      "  - {name: b, vo: b_vo.txt, mocap: b_mocap.txt, levels: {height: 2, tav: 0.2}}\n"
      "  - {name: c, vo: c_vo.txt, mocap: c_mocap.txt, levels: {height: 1, tav: 0.6}}\n",
      "campaign.yaml", "");
  const Design d = LoggedDesign(m);
  ASSERT_EQ(d.runs.size(), 3u);
  EXPECT_EQ(d.design_points, 4);
  EXPECT_EQ(d.runs[0].design_point, 2);  // (height 1, tav 0.6): index 0 + 1 · 2
  EXPECT_EQ(d.runs[1].design_point, 1);
  EXPECT_EQ(d.runs[2].design_point, 2);
  EXPECT_EQ(d.runs[0].replicate, 0);
  EXPECT_EQ(d.runs[1].replicate, 0);
  EXPECT_EQ(d.runs[2].replicate, 1);
  EXPECT_EQ(d.runs[2].run, 3);
  EXPECT_EQ(d.runs[2].levels[1].label, "0.6");
  EXPECT_EQ(d.runs[2].levels[1].value, 0.6);
}

// The flights are analysed on threads; each is a pure function of its logs, so one thread and
// two give the same numbers bit for bit (same_frame_ used the OpenMP default).
TEST_F(LoggedCampaignTest, OneThreadAndTwoGiveTheSameAnalysis) {
  const LoggedCampaign one = AnalyzeLoggedCampaignDetailed(ManifestFor("none", ""), 1);
  const LoggedCampaign two = AnalyzeLoggedCampaignDetailed(ManifestFor("none", ""), 2);
  ASSERT_EQ(one.results.flights.size(), static_cast<std::size_t>(kFlights));
  ASSERT_EQ(two.results.flights.size(), one.results.flights.size());
  for (std::size_t k = 0; k < one.results.flights.size(); ++k) {
    const FlightResult& a = one.results.flights[k];
    const FlightResult& b = two.results.flights[k];
    const FlightResult& c = same_frame_->results.flights[k];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.run, b.run);
    for (int axis = 0; axis < kAxes; ++axis) {
      EXPECT_EQ(a.noise[axis].fit.n, b.noise[axis].fit.n) << k << " " << axis;
      EXPECT_EQ(a.noise[axis].fit.k, b.noise[axis].fit.k) << k << " " << axis;
      EXPECT_EQ(a.noise[axis].fit.n, c.noise[axis].fit.n) << k << " " << axis;
      EXPECT_EQ(a.noise[axis].adev, b.noise[axis].adev) << k << " " << axis;
    }
    ASSERT_EQ(a.ident.ok, b.ident.ok) << k;
    EXPECT_EQ(a.ident.A, b.ident.A) << k;
    EXPECT_EQ(a.ident.K, b.ident.K) << k;
    EXPECT_EQ(a.ident.dsigma_B, b.ident.dsigma_B) << k;
  }
  ASSERT_EQ(one.results.anova.size(), two.results.anova.size());
  for (std::size_t r = 0; r < one.results.anova.front().responses.size(); ++r) {
    const ResponseAnova& x = one.results.anova.front().responses[r];
    const ResponseAnova& y = two.results.anova.front().responses[r];
    ASSERT_EQ(x.ok, y.ok) << x.response;
    if (!x.ok) continue;
    ASSERT_EQ(x.sources.size(), y.sources.size());
    for (std::size_t j = 0; j < x.sources.size(); ++j) EXPECT_EQ(x.sources[j].p, y.sources[j].p) << x.response;
  }
}

TEST_F(LoggedCampaignTest, DroppedFramesAndMocapGapsAreCountedAndResampled) {
  // run01 without VO frames 300–302 (file lines 302–304 after the comment line) and without the
  // MOCAP samples strictly inside (30.0, 30.3) s: a 0.3 s occlusion, longer than max_gap 0.1 s.
  const auto filter = [](const fs::path& from, const fs::path& to, const auto& keep) {
    std::ifstream in(from);
    std::ofstream out(to);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      if (keep(n)) out << line << '\n';
    }
  };
  filter(*dir_ / "run01_vo.txt", *dir_ / "run01_vo_dropped.txt", [](int n) { return n < 302 || n > 304; });
  filter(*dir_ / "run01_mocap.txt", *dir_ / "run01_mocap_gap.txt", [](int n) {
    const int i = n - 2;  // sample i at t = i / 240
    return n == 1 || i <= 7200 || i >= 7272;
  });
  std::string text = ManifestText("none", "");
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"run01_vo.txt", "run01_vo_dropped.txt"},
                                 std::pair<std::string, std::string>{"run01_mocap.txt", "run01_mocap_gap.txt"}}) {
    text.replace(text.find(from), from.size(), to);
  }
  const LoggedCampaign c = AnalyzeLoggedCampaignDetailed(LoadManifestText(text, "campaign.yaml", dir_->string()));
  const IngestedFlight& in = c.flights[0];
  const Flight& f = (*flights_)[0];
  EXPECT_EQ(in.vo_rows, f.record.vo_t.size() - 3);
  // The VO times 30 + 1/15 … 30 + 4/15 fall in the occlusion (30.0 itself is a MOCAP sample,
  // which the round trip of the clock offset may land a rounding error either side of).
  EXPECT_GE(in.dropped_in_gap, 4);
  EXPECT_LE(in.dropped_in_gap, 5);
  EXPECT_NEAR(in.largest_mocap_interval, 72.0 / 240.0, 1e-9);
  // Missing frames: the error is resampled at the median rate, the simulator's 15 Hz.
  EXPECT_TRUE(in.resampled);
  EXPECT_NEAR(in.rate_hz, 15.0, 1e-9);
  for (Eigen::Index k = 1; k < in.analysed_t.size(); ++k) {
    ASSERT_NEAR(in.analysed_t[k] - in.analysed_t[k - 1], 1.0 / 15.0, 1e-9) << k;
  }
  EXPECT_EQ(c.results.flights[0].vo_samples, in.analysed_t.size());
  EXPECT_GE(in.analysed_t.size(), f.record.vo_t.size() - 1);  // the grid fills the holes
  // The grid points in the two holes (3 dropped frames; the 4–5 VO times in the occlusion) are
  // the interpolated ones; every other lies on a VO sample. Their share is stored per flight.
  const auto interpolated = std::count(in.analysed_interpolated.begin(), in.analysed_interpolated.end(), true);
  EXPECT_GE(interpolated, 7);
  EXPECT_LE(interpolated, 8);
  EXPECT_DOUBLE_EQ(in.trajectory.interpolated_fraction,
                   static_cast<double>(interpolated) / static_cast<double>(in.analysed_t.size()));
  EXPECT_EQ(c.results.flights[0].trajectory.interpolated_fraction, in.trajectory.interpolated_fraction);
  EXPECT_EQ(c.results.flights[1].trajectory.interpolated_fraction, 0.0);  // not resampled
  // Below the default threshold (0.25): no warning; with a threshold of 0.1 % one.
  for (const std::string& n : in.notes) EXPECT_EQ(n.find("are interpolated between VO samples"), std::string::npos) << n;
  text.replace(text.find("alignment: none"), 15, "alignment: none, max_interpolated_fraction: 0.001");
  const IngestedFlight strict = IngestFlight(LoadManifestText(text, "campaign.yaml", dir_->string()),
                                             LoadManifestText(text, "campaign.yaml", dir_->string()).flights[0]);
  bool warned = false;
  for (const std::string& n : strict.notes) warned = warned || n.find("are interpolated between VO samples") != std::string::npos;
  EXPECT_TRUE(warned);
  // The few interpolated samples leave the well-resolved white noise (y axis) unchanged.
  const double own = f.own.noise[1].fit.n;
  ASSERT_GT(own, 10.0 * f.own.noise[1].se.n);
  const double expected = std::sqrt(own * own + kMocapNoise * kMocapNoise / 15.0);
  EXPECT_NEAR(c.results.flights[0].noise[1].fit.n, expected, 0.05 * expected + kSeTolerance * f.own.noise[1].se.n);
}

TEST_F(LoggedCampaignTest, BadLogsAreErrorsNamingFlightFileAndLine) {
  // A path that does not exist.
  std::string text = ManifestText("none", "");
  const std::string vo3 = "run03_vo.txt";
  text.replace(text.find(vo3), vo3.size(), "missing_vo.txt");
  std::string e = ErrorOf(LoadManifestText(text, "campaign.yaml", dir_->string()));
  EXPECT_NE(e.find("Flight 'run03' (campaign.yaml:9:5: flights[2])"), std::string::npos) << e;
  EXPECT_NE(e.find((*dir_ / "missing_vo.txt").string() + ": cannot open the log file"), std::string::npos) << e;

  // A malformed line in a MOCAP log: copy one and break its line 5.
  const fs::path broken = *dir_ / "broken_mocap.txt";
  {
    std::ifstream in(*dir_ / "run01_mocap.txt");
    std::ofstream out(broken);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) out << (n == 5 ? "0.0125 1.0 oops 0.0 0 0 0 1" : line) << '\n';
  }
  text = ManifestText("none", "");
  const std::string mocap1 = "run01_mocap.txt";
  text.replace(text.find(mocap1), mocap1.size(), "broken_mocap.txt");
  e = ErrorOf(LoadManifestText(text, "campaign.yaml", dir_->string()));
  EXPECT_NE(e.find("Flight 'run01'"), std::string::npos) << e;
  EXPECT_NE(e.find(broken.string() + ":5: the value ty 'oops' is not a number"), std::string::npos) << e;

  // A clock offset that leaves no overlap.
  text = ManifestText("none", "");
  const std::string offset = "time_offset: " + std::to_string(kClockOffset);
  text.replace(text.find(offset), offset.size(), "time_offset: 1000");
  e = ErrorOf(LoadManifestText(text, "campaign.yaml", dir_->string()));
  EXPECT_NE(e.find("Flight 'run01'"), std::string::npos) << e;
  EXPECT_NE(e.find("could be associated with"), std::string::npos) << e;
  EXPECT_NE(e.find("check the time_offset"), std::string::npos) << e;
}

TEST_F(LoggedCampaignTest, MocapFileAsVoIsWarnedACopyAndTheSameFileAreRefused) {
  // Another flight's 240 Hz MOCAP track as run01's VO: it runs, with the warning in the notes.
  std::string text = ManifestText("none", "");
  const std::string vo1 = "run01_vo.txt";
  text.replace(text.find(vo1), vo1.size(), "run02_mocap.txt");
  const LoggedCampaign c = AnalyzeLoggedCampaignDetailed(LoadManifestText(text, "campaign.yaml", dir_->string()));
  const auto& notes = c.flights[0].notes;
  EXPECT_NEAR(c.flights[0].vo_rate_hz, 240.0, 1.0);
  EXPECT_TRUE(std::any_of(notes.begin(), notes.end(), [](const std::string& n) {
    return n.find("warning: the VO log samples at 240") != std::string::npos && n.find("not a MOCAP file") != std::string::npos;
  })) << (notes.empty() ? "no notes" : notes[0]);
  EXPECT_NE(c.results.flights[0].notes.find("warning: the VO log samples at 240"), std::string::npos);
  EXPECT_EQ(c.results.flights[0].name, "run01");
  for (const std::string& n : c.flights[1].notes) EXPECT_EQ(n.find("warning"), std::string::npos) << n;

  // run02's logs swapped: the VO log (240 Hz) samples faster than the MOCAP log (15 Hz).
  text = ManifestText("none", "");
  const std::string pair2 = "vo: run02_vo.txt, mocap: run02_mocap.txt";
  text.replace(text.find(pair2), pair2.size(), "vo: run02_mocap.txt, mocap: run02_vo.txt");
  const LoggedCampaign swapped = AnalyzeLoggedCampaignDetailed(LoadManifestText(text, "campaign.yaml", dir_->string()));
  EXPECT_NE(swapped.results.flights[1].notes.find("samples faster than the MOCAP log"), std::string::npos)
      << swapped.results.flights[1].notes;
  EXPECT_NE(swapped.results.flights[1].notes.find("are vo and mocap swapped?"), std::string::npos);

  // A copy of run01's own MOCAP track (the clock offset shifts it, so the error is not zero).
  fs::copy_file(*dir_ / "run01_mocap.txt", *dir_ / "copy_of_mocap.txt", fs::copy_options::overwrite_existing);
  text = ManifestText("none", "");
  text.replace(text.find(vo1), vo1.size(), "copy_of_mocap.txt");
  const std::string e = ErrorOf(LoadManifestText(text, "campaign.yaml", dir_->string()));
  EXPECT_NE(e.find("Flight 'run01'"), std::string::npos) << e;
  EXPECT_NE(e.find("holds the same"), std::string::npos) << e;
  EXPECT_NE(e.find("names a copy of the MOCAP track"), std::string::npos) << e;

  // The same file for both.
  text = ManifestText("none", "");
  text.replace(text.find(vo1), vo1.size(), "run01_mocap.txt");
  try {
    LoadManifestText(text, "campaign.yaml", dir_->string());
    ADD_FAILURE() << "a flight with one file for VO and MOCAP was accepted";
  } catch (const ScenarioError& x) {
    EXPECT_NE(std::string(x.what()).find("campaign.yaml:7:"), std::string::npos) << x.what();
    EXPECT_NE(std::string(x.what()).find("names the same file for its VO and its MOCAP log"), std::string::npos) << x.what();
  }
}

TEST_F(LoggedCampaignTest, RepeatedMocapTimestampsAreKeptFirstAndNoted) {
  const fs::path doubled = *dir_ / "doubled_mocap.txt";
  {
    std::ifstream in(*dir_ / "run01_mocap.txt");
    std::ofstream out(doubled);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      out << line << '\n';
      if (n == 7 || n == 300) out << line << '\n';  // lines 8 and 302 repeat the time before them
    }
  }
  std::string text = ManifestText("none", "");
  const std::string mocap1 = "run01_mocap.txt";
  text.replace(text.find(mocap1), mocap1.size(), "doubled_mocap.txt");
  const LoggedCampaign c = AnalyzeLoggedCampaignDetailed(LoadManifestText(text, "campaign.yaml", dir_->string()));
  EXPECT_EQ(c.flights[0].mocap_duplicates, 2);
  EXPECT_EQ(c.flights[0].mocap_rows, same_frame_->flights[0].mocap_rows);
  EXPECT_NE(c.results.flights[0].notes.find("repeats 2 timestamps (lines 8, 302): kept the first line of each, dropped 2"),
            std::string::npos)
      << c.results.flights[0].notes;
  EXPECT_EQ(c.results.flights[0].trajectory.ate.rmse, same_frame_->results.flights[0].trajectory.ate.rmse);
  text.replace(text.find("alignment: none"), 15, "alignment: none, duplicate_times: error");
  const std::string e = ErrorOf(LoadManifestText(text, "campaign.yaml", dir_->string()));
  EXPECT_NE(e.find(doubled.string() + ":8: the time"), std::string::npos) << e;
  EXPECT_NE(e.find("repeats the time of line 7"), std::string::npos) << e;
}

TEST_F(LoggedCampaignTest, TrialsOfOneConditionAreAnalysedWithoutAnAnova) {
  // No factors: every flight a trial of one condition; every per-flight analysis, no ANOVA.
  std::string text = "name: trials\ningest: {format: tum, time_offset: " + std::to_string(kClockOffset) + "}\nflights:\n";
  for (int k = 0; k < 2; ++k) {
    const std::string n = "run0" + std::to_string(k + 1);
    text += "  - {name: " + n + ", vo: " + n + "_vo.txt, mocap: " + n + "_mocap.txt}\n";
  }
  const Manifest m = LoadManifestText(text, "trials.yaml", dir_->string());
  EXPECT_FALSE(HasDesign(m));
  const LoggedCampaign c = AnalyzeLoggedCampaignDetailed(m);
  ASSERT_EQ(c.results.flights.size(), 2u);
  EXPECT_TRUE(c.results.anova.empty());
  EXPECT_EQ(c.results.anova_model, "none");
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(c.results.flights[static_cast<std::size_t>(k)].noise[1].fit.n,
              same_frame_->results.flights[static_cast<std::size_t>(k)].noise[1].fit.n);
    EXPECT_TRUE(c.results.flights[static_cast<std::size_t>(k)].ident.ok);
  }
  // One flight alone, and a factor with one level, are the same kind of campaign.
  const std::string one = "name: one\nfactors:\n  - {name: height, unit: m, levels: [1]}\n"
                          "ingest: {time_offset: " + std::to_string(kClockOffset) + "}\n"
                          "flights:\n  - {name: run01, vo: run01_vo.txt, mocap: run01_mocap.txt, levels: {height: 1}}\n";
  const Manifest single = LoadManifestText(one, "one.yaml", dir_->string());
  EXPECT_FALSE(HasDesign(single));
  EXPECT_TRUE(AnalyzeLoggedCampaignDetailed(single).results.anova.empty());
  // A one-level factor beside a two-level one is left out of the ANOVA, which analyses the other.
  std::string mixed = ManifestText("none", "");
  mixed.replace(mixed.find("factors:\n"), 9, "factors:\n  - {name: site, levels: [lab]}\n");
  for (std::size_t at = mixed.find("levels: {height"); at != std::string::npos; at = mixed.find("levels: {height", at + 1)) {
    mixed.replace(at, 9, "levels: {site: lab, ");
  }
  const LoggedCampaign m2 = AnalyzeLoggedCampaignDetailed(LoadManifestText(mixed, "mixed.yaml", dir_->string()));
  ASSERT_EQ(m2.results.anova.size(), 1u);
  EXPECT_EQ(m2.results.anova[0].responses[0].sources.size(), same_frame_->results.anova[0].responses[0].sources.size());
  EXPECT_EQ(m2.results.anova[0].responses[0].sources[0].p, same_frame_->results.anova[0].responses[0].sources[0].p);
}

}  // namespace
}  // namespace vodoe::doe
