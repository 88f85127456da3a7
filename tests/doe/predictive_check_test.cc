// The posterior predictive check (doe/predictive_check.h) and the spectral model it checks
// (doe/spectral_fit.h, doe/spectral_scenario.h), on the data users have (issue 21):
//  - real VIO: rpg's vislam_rp, ten trials on each of EuRoC MH_04 and V1_02 — the spectral model
//    fitted on five trials of each sequence puts ≥ 85 % of the other five's Allan points inside
//    its simulated 90 % band on every axis, both ways round;
//  - the fit route calibrated on logs of a known spectral model;
//  - calibration: "logs" simulated from the thesis scenario (known models) are covered ≈ 90 % by
//    that scenario, and a scenario with the noise ×2 fails the check;
//  - the fitted scenario loads, flies and names its provenance; the check does not depend on the
//    thread count.
#include "doe/predictive_check.h"

#include <array>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <filesystem>
#include <fstream>
#include <map>

#include <gtest/gtest.h>

#include "doe/design.h"
#include "doe/flight_analysis.h"
#include "estimation/allan/noise_terms.h"
#include "doe/flight_setup.h"
#include "doe/scenario.h"
#include "doe/spectral_scenario.h"
#include "sim/flight_simulator.h"

namespace vodoe::doe {
namespace {

namespace fs = std::filesystem;

bool Quick() { return std::getenv("VODOE_TEST_QUICK") != nullptr; }

// The chance that a value exchangeable with S copies falls between their type-7 5 % and 95 %
// quantiles: the band spans (S − 1)·0.9 of the S + 1 gaps, so 0.891 at 200 copies, 0.856 at 40.
double ExpectedCoverage(int copies, double band = 0.90) { return band * (copies - 1.0) / (copies + 1.0); }

// The first `train` trials of each cell, and the rest.
void SplitTrials(const Manifest& m, std::size_t train, std::vector<std::size_t>& training, std::vector<std::size_t>& held_out) {
  std::map<std::vector<int>, std::size_t> seen;
  for (std::size_t i = 0; i < m.flights.size(); ++i) {
    (seen[m.flights[i].level_index]++ < train ? training : held_out).push_back(i);
  }
}

class RealVioTrials : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    manifest_ = new Manifest(LoadManifestFile(testing::Fixture("vio_trials/manifest.yaml")));
    logged_ = new LoggedCampaign(AnalyzeLoggedCampaignDetailed(*manifest_));
  }
  static void TearDownTestSuite() {
    delete logged_;
    delete manifest_;
  }
  static Manifest* manifest_;
  static LoggedCampaign* logged_;
};
Manifest* RealVioTrials::manifest_ = nullptr;
LoggedCampaign* RealVioTrials::logged_ = nullptr;

// Two-fold: fitted on trials 0–4 of each sequence and checked on 5–9, then the other way round.
// Measured (200 copies): fold 1 85 %, 91 %, 88 % (x, y, z) — MH_04's trials 5–9 lie ≈ 0.8
// predictive sd above trials 0–4 on x at every τ —, fold 2 87 %, 92 %, 92 %. (Before the scale's
// uncertainty widened the sampling part too: 79 %, 84 %, 84 % and 84 %, 91 %, 90 %.) The issue's
// ≥ 85 % on every axis in each fold at 200 copies; the sanitizer run's fewer copies hold the
// pooled coverage to 80 % (scaled to their narrower band) — it checks memory, not statistics.
TEST_F(RealVioTrials, SpectralModelFittedOnHalfTheTrialsCoversTheOtherHalf) {
  std::vector<std::size_t> first, second;
  SplitTrials(*manifest_, 5, first, second);
  ASSERT_EQ(second.size(), 10u);
  PredictiveCheckOptions options;
  options.simulations = Quick() ? 60 : 200;
  std::array<double, 3> pooled{};
  for (int fold = 0; fold < 2; ++fold) {
    const std::vector<std::size_t>& train = fold == 0 ? first : second;
    const std::vector<std::size_t>& test = fold == 0 ? second : first;
    const SpectralScenario fitted = FitSpectralScenario(*manifest_, *logged_, train);
    ASSERT_EQ(fitted.cells.size(), 2u);
    const Scenario scenario = LoadScenarioText(fitted.yaml, "fitted");
    const PredictiveCheck check = RunPredictiveCheck(*manifest_, *logged_, test, scenario, options);
    for (int a = 0; a < 3; ++a) {
      pooled[static_cast<std::size_t>(a)] += check.coverage[static_cast<std::size_t>(a)] / 2.0;
      EXPECT_GT(check.points[static_cast<std::size_t>(a)], 80);
      if (!Quick()) {
        EXPECT_GE(check.coverage[static_cast<std::size_t>(a)] + 1e-9, 0.85) << "fold " << fold + 1 << " axis " << a;
      }
    }
    if (!Quick()) {
      EXPECT_TRUE(check.passed) << check.verdict;
    }
    std::cout << "fold " << fold + 1 << ": " << check.verdict << "; ATE inside " << check.ate_coverage << "; terms inside "
              << check.terms_coverage[0] << " " << check.terms_coverage[1] << " " << check.terms_coverage[2] << "\n";
    if (fold == 0) {
      EXPECT_NEAR(fitted.duration, 68.0, 5.0);
      EXPECT_NEAR(fitted.rate, 20.0, 0.1);
      for (const SpectralCell& c : fitted.cells) {
        ASSERT_EQ(c.model.variation_frequencies.size(), 3u);
        EXPECT_EQ(c.model.variation_dof, 4);
        for (const auto& sd : c.model.variation_sd) {
          for (double v : sd) EXPECT_GT(v, 0.0);
        }
      }
    }
  }
  // Quick sizes (the sanitizer run) have a narrower band in expectation (ExpectedCoverage): the
  // thresholds scale with it.
  const double scale = ExpectedCoverage(options.simulations) / ExpectedCoverage(200);
  for (int a = 0; a < 3; ++a) EXPECT_GE(pooled[static_cast<std::size_t>(a)], (Quick() ? 0.80 : 0.86) * scale) << "axis " << a;
}

TEST_F(RealVioTrials, FittedScenarioFliesWithItsDurationAndNamesItsProvenance) {
  const SpectralScenario fitted = FitSpectralScenario(*manifest_, *logged_, AllFlights(*logged_));
  EXPECT_NE(fitted.yaml.find("provenance:"), std::string::npos);
  EXPECT_NE(fitted.yaml.find("rms_log_ratio"), std::string::npos);
  EXPECT_NE(fitted.yaml.find("MH_04/stamped_traj_estimate3.txt"), std::string::npos);
  const Scenario scenario = LoadScenarioText(fitted.yaml, "fitted");
  const Design d = BuildScenarioDesign(scenario);
  const sim::FlightSpec spec = MakeFlightSpec(scenario, d, d.runs[0]);
  EXPECT_TRUE(spec.error.use_spectral);
  EXPECT_FALSE(spec.error.use_noise);
  const sim::FlightRecord r = sim::SimulateFlight(spec, scenario.simulation.flight);
  EXPECT_EQ(r.status, sim::FlightStatus::kCompleted) << r.status_message;
  EXPECT_NEAR(r.duration, fitted.duration, 0.1 * fitted.duration);
  EXPECT_NEAR(static_cast<double>(r.vo_t.size()) / r.duration, fitted.rate, 0.5);
  // The simulated error's Allan level is that of the cell's logs (within their spread).
  double logged_level = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < logged_->flights.size(); ++i) {
    if (LoggedCellLabel(*manifest_, manifest_->flights[i]).find(fitted.cells[0].levels.begin()->second) == std::string::npos) continue;
    logged_level += LogAllanLevel(logged_->flights[i].analysed_error, logged_->flights[i].rate_hz);
    ++n;
  }
  EXPECT_NEAR(LogAllanLevel(r.vo_error, fitted.rate), logged_level / n, 1.5);
}

TEST_F(RealVioTrials, CheckIsTheSameOnOneAndTwoThreads) {
  std::vector<std::size_t> training, held_out;
  SplitTrials(*manifest_, 8, training, held_out);
  const Scenario scenario = LoadScenarioText(FitSpectralScenario(*manifest_, *logged_, training).yaml, "fitted");
  PredictiveCheckOptions options;
  options.simulations = 20;
  options.threads = 1;
  const PredictiveCheck one = RunPredictiveCheck(*manifest_, *logged_, held_out, scenario, options);
  options.threads = 2;
  const PredictiveCheck two = RunPredictiveCheck(*manifest_, *logged_, held_out, scenario, options);
  ASSERT_EQ(one.flights.size(), two.flights.size());
  for (std::size_t j = 0; j < one.flights.size(); ++j) {
    for (int a = 0; a < 3; ++a) {
      ASSERT_EQ(one.flights[j].allan[a].size(), two.flights[j].allan[a].size());
      for (std::size_t i = 0; i < one.flights[j].allan[a].size(); ++i) {
        EXPECT_EQ(one.flights[j].allan[a][i].low, two.flights[j].allan[a][i].low);
        EXPECT_EQ(one.flights[j].allan[a][i].high, two.flights[j].allan[a][i].high);
      }
    }
  }
  EXPECT_EQ(one.verdict, two.verdict);
}

// Fits that do what they say, on the real VIO errors: a model never fits worse than one it
// contains, and a fitted curve far off the data (σ 8× at some τ) is always flagged.
TEST_F(RealVioTrials, NestedFitsAreOrderedAndCurvesFarOffTheDataAreFlagged) {
  int axes = 0, flagged_far = 0, far = 0, point_misfits = 0;
  for (const IngestedFlight& f : logged_->flights) {
    for (int a = 0; a < 3; ++a) {
      AnalysisSpec spec = manifest_->analysis;
      double chi2[3];
      const estimation::NoiseModelKind kinds[3] = {estimation::NoiseModelKind::kNK, estimation::NoiseModelKind::kNKGM,
                                                   estimation::NoiseModelKind::kNKGMR};
      for (int m = 0; m < 3; ++m) {
        spec.noise_model = kinds[m];
        const AxisNoiseResult r = AnalyzeAxisNoise(f.analysed_error.col(a), f.rate_hz, spec);
        chi2[m] = r.chi2;
        // Before the last τ (where a 65 s flight has ≥ 3 averages): a curve 8× off the estimate is
        // far outside any estimate's interval and must be flagged. At the last τ the estimate has
        // about one degree of freedom, and a correct curve lies 8× above it in ≈ 10 % of flights
        // (P(χ²₁ < 1/64)), so no test on the data alone can flag it there.
        for (std::size_t i = 0; i + 1 < r.tau.size(); ++i) {
          const double off = std::abs(std::log(std::sqrt(estimation::ModelAvar(r.fit, r.tau[i])) / r.adev[i]));
          if (off > std::log(8.0)) {
            ++far;
            flagged_far += r.misfit ? 1 : 0;
            EXPECT_TRUE(r.misfit) << f.name << " axis " << a << " " << estimation::NoiseModelName(kinds[m]) << ": σ off by "
                                  << std::exp(off) << "× at τ " << r.tau[i];
            break;
          }
        }
        // Point misfits name where: the warning carries the τ and the ratio.
        if (r.point_misfit) {
          EXPECT_NE(estimation::NoiseFitWarning(r.model, r.reduced_chi2, r.misfit_threshold, true, r.worst_point_ratio,
                                                r.worst_point_tau)
                        .find("outside its 99.9 % interval"),
                    std::string::npos);
          ++point_misfits;
        }
      }
      EXPECT_LE(chi2[1], chi2[0] * (1.0 + 1e-9)) << f.name << " axis " << a;
      EXPECT_LE(chi2[2], chi2[1] * (1.0 + 1e-9)) << f.name << " axis " << a;
      ++axes;
    }
  }
  EXPECT_EQ(axes, 60);
  std::cout << far << " fits with σ more than 8× off the data before the last τ, " << flagged_far << " flagged; "
            << point_misfits << " of 180 fits outside the pointwise envelope\n";
  EXPECT_GT(point_misfits, 0);  // the smooth VIO errors: nk and nkgm leave the envelope at short τ
}

// Logs of flights simulated from a scenario: VO and truth as TUM files, `replicates` flights per cell.
struct SimulatedLogs {
  fs::path dir;
  Manifest manifest;
};

SimulatedLogs WriteSimulatedLogs(const Scenario& scenario, const fs::path& dir, int replicates, std::uint64_t seed = 4242) {
  const Design d = BuildScenarioDesign(scenario);
  fs::create_directories(dir);
  std::ofstream m(dir / "manifest.yaml");
  m << "name: simulated-thesis\nfactors:\n";
  for (const Factor& f : d.factors) {
    m << "  - {name: " << f.name << ", levels: [";
    for (std::size_t i = 0; i < f.labels.size(); ++i) m << (i ? ", " : "") << '"' << f.labels[i] << '"';
    m << "]" << (f.IsQuantitative() ? "" : ", kind: qualitative") << "}\n";
  }
  m << "flights:\n";
  std::map<int, int> done;
  for (const DesignRun& run : d.runs) {
    if (done[run.design_point] >= replicates) continue;
    const int rep = done[run.design_point]++;
    sim::FlightSpec spec = MakeFlightSpec(scenario, d, run);
    spec.key.seed = seed;  // not the check's streams
    spec.key.replicate = static_cast<std::uint32_t>(rep);
    const sim::FlightRecord r = sim::SimulateFlight(spec, scenario.simulation.flight);
    const std::string name = "cell" + std::to_string(run.design_point) + "_r" + std::to_string(rep);
    std::ofstream vo(dir / (name + "_vo.txt")), gt(dir / (name + "_gt.txt"));
    vo.precision(17);
    gt.precision(17);
    for (Eigen::Index i = 0; i < r.vo_t.size(); ++i) {
      vo << r.vo_t[i] << " " << r.vo_position(i, 0) << " " << r.vo_position(i, 1) << " " << r.vo_position(i, 2) << " 0 0 0 1\n";
      gt << r.vo_t[i] << " " << r.vo_truth(i, 0) << " " << r.vo_truth(i, 1) << " " << r.vo_truth(i, 2) << " 0 0 0 1\n";
    }
    m << "  - {name: " << name << ", vo: " << name << "_vo.txt, mocap: " << name << "_gt.txt, levels: {";
    for (std::size_t i = 0; i < d.factors.size(); ++i) m << (i ? ", " : "") << d.factors[i].name << ": \"" << run.levels[i].label << '"';
    m << "}}\n";
  }
  m.close();
  return {dir, LoadManifestFile((dir / "manifest.yaml").string())};
}

TEST(PredictiveCheckCalibration, KnownModelsAreCoveredAndAWrongScenarioFails) {
  const fs::path dir = fs::path(testing::BuildDir()) / "tests" / "predictive_check_logs";
  fs::remove_all(dir);
  const SimulatedLogs logs = WriteSimulatedLogs(LoadEmbeddedScenario("thesis"), dir, 1);
  const LoggedCampaign logged = AnalyzeLoggedCampaignDetailed(logs.manifest);
  ASSERT_EQ(logged.flights.size(), 16u);
  PredictiveCheckOptions options;
  options.simulations = Quick() ? 40 : 120;
  const Scenario thesis = LoadEmbeddedScenario("thesis");
  const PredictiveCheck right = RunPredictiveCheck(logs.manifest, logged, AllFlights(logged), thesis, options);
  // 16 flights × ≈ 9 τ per axis, correlated within a flight: ≈ 90 % within a few points.
  const double mean = (right.coverage[0] + right.coverage[1] + right.coverage[2]) / 3.0;
  // The per-axis verdict (≥ 85 %) is a one-sided rule a right model fails on one axis now and then
  // at this size (coverage sd ≈ 3–4 % per axis), so it is the mean that is held to the band's
  // expected coverage for this many copies (0.885 at 120, 0.856 at 40).
  const double expected = ExpectedCoverage(options.simulations);
  EXPECT_NEAR(mean, expected, 0.05) << right.verdict;
  for (int a = 0; a < 3; ++a) EXPECT_GT(right.coverage[static_cast<std::size_t>(a)], expected - 0.10) << right.verdict;
  EXPECT_NEAR(right.ate_coverage, 0.90, 0.15);
  std::cout << "calibration: " << right.verdict << "\n";

  std::string text = thesis.text;
  const std::string key = "non_positive_policy: thesis";
  const std::size_t at = text.find(key);
  ASSERT_NE(at, std::string::npos) << "the embedded thesis scenario names its noise policy";
  text.insert(at + key.size(), "\n    scale: 2");
  const Scenario doubled = LoadScenarioText(text, "thesis, noise × 2");
  const PredictiveCheck wrong = RunPredictiveCheck(logs.manifest, logged, AllFlights(logged), doubled, options);
  EXPECT_FALSE(wrong.passed) << wrong.verdict;
  for (int a = 0; a < 3; ++a) EXPECT_LT(wrong.coverage[static_cast<std::size_t>(a)], 0.5) << wrong.verdict;
  EXPECT_NE(wrong.verdict.find("below"), std::string::npos) << wrong.verdict;  // the logs lie below the doubled noise
  fs::remove_all(dir);
}

// The fit route calibrated: "logs" of a known spectral model with a known flight-to-flight
// variation (the model fitted to all twenty real trials, its variation normal), ten trials a cell;
// fitted on five, checked on the other five, over several campaigns of logs. A right predictive
// law covers the held-out points as often as the band promises; the law that lets the scale's
// uncertainty widen only the level part of the spread (no sampling_sd) covers fewer.
TEST(PredictiveCheckCalibration, FiveFittedTrialsPredictFiveMoreOfAKnownSpectralModel) {
  const Manifest real = LoadManifestFile(testing::Fixture("vio_trials/manifest.yaml"));
  const LoggedCampaign real_logs = AnalyzeLoggedCampaignDetailed(real);
  Scenario truth = LoadScenarioText(FitSpectralScenario(real, real_logs, AllFlights(real_logs)).yaml, "truth");
  for (SpectralCell& c : truth.simulation.error_model.spectral_cells) {
    c.model.variation_dof = 0;
    for (auto& s : c.model.variation_sampling_sd) s.clear();
    c.model.variation_sampling_duration = 0.0;
  }
  // Measured (6 campaigns, 100 copies): 0.896 with the sampling part, 0.869 without, 0.882 promised.
  const int campaigns = Quick() ? 1 : 4;
  PredictiveCheckOptions options;
  options.simulations = Quick() ? 20 : 60;
  double with_sampling = 0.0, without_sampling = 0.0;
  for (int k = 0; k < campaigns; ++k) {
    const fs::path dir = fs::path(testing::BuildDir()) / "tests" / ("check_fit_calibration_" + std::to_string(k));
    fs::remove_all(dir);
    const SimulatedLogs logs = WriteSimulatedLogs(truth, dir, 10, 7000 + static_cast<std::uint64_t>(k));
    const LoggedCampaign logged = AnalyzeLoggedCampaignDetailed(logs.manifest);
    std::vector<std::size_t> training, held_out;
    SplitTrials(logs.manifest, 5, training, held_out);
    ASSERT_EQ(held_out.size(), 10u);
    Scenario fitted = LoadScenarioText(FitSpectralScenario(logs.manifest, logged, training).yaml, "fitted");
    const PredictiveCheck check = RunPredictiveCheck(logs.manifest, logged, held_out, fitted, options);
    for (SpectralCell& c : fitted.simulation.error_model.spectral_cells) {
      ASSERT_FALSE(c.model.variation_sampling_sd[0].empty());
      for (auto& s : c.model.variation_sampling_sd) s.clear();
      c.model.variation_sampling_duration = 0.0;
    }
    const PredictiveCheck level_only = RunPredictiveCheck(logs.manifest, logged, held_out, fitted, options);
    for (int a = 0; a < 3; ++a) {
      with_sampling += check.coverage[static_cast<std::size_t>(a)] / (3.0 * campaigns);
      without_sampling += level_only.coverage[static_cast<std::size_t>(a)] / (3.0 * campaigns);
    }
    fs::remove_all(dir);
  }
  std::cout << "held-out coverage of a known model, fitted on 5 trials: " << with_sampling << " (the t on the level part alone: "
            << without_sampling << "; a right law " << ExpectedCoverage(options.simulations) << ")\n";
  EXPECT_NEAR(with_sampling, ExpectedCoverage(options.simulations), Quick() ? 0.08 : 0.04);
  if (!Quick()) {
    EXPECT_LT(without_sampling, with_sampling);
  }
}

TEST(PredictiveCheckCalibration, RefusesAScenarioWhoseCellsTheLogsDoNotHave) {
  const Manifest manifest = LoadManifestFile(testing::Fixture("vio_trials/manifest.yaml"));
  LoggedCampaign logged;
  logged.flights.resize(manifest.flights.size());
  const Scenario thesis = LoadEmbeddedScenario("thesis");
  try {
    RunPredictiveCheck(manifest, logged, {0}, thesis, {});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'height' is not a factor of the manifest"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vodoe::doe
