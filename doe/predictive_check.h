// The posterior predictive check of a scenario against logged flights (`vodoe check MANIFEST
// SCENARIO`): does the simulator, driven by the scenario's error model, produce flights that look
// like the flights that were logged? Every logged flight is simulated `simulations` times at its
// own cell's levels, on its own pairs — the same times, the same MOCAP positions, so the same
// duration, rate, gaps and trajectory — with the error drawn from the scenario's generator
// (doe/flight_setup.h), and each simulated flight is analysed exactly as the logged one was: the
// alignment of the manifest re-fitted on the same pairs, the error resampled as the logged error
// was (doe::FormAnalysedSeries), the Allan deviation and the noise-term fit of the manifest's
// analysis (doe::AnalyzeAxisNoise), the ATE. Then, per logged flight, axis and τ:
//  - inside: whether the real Allan deviation lies in the central `band` (90 %) of its simulated
//    copies' — the coverage over all points is ≈ band when the generator is right (tested on
//    flights simulated from known models), and the verdict needs ≥ min_coverage on every axis;
//  - z = (log σ_real − mean log σ_sim) / sd log σ_sim, the standardized distance, averaged per
//    cell and τ (positive: the real flights lie above the simulated ones);
// and the same band test for every fitted coefficient of the analysis' model and for the ATE RMSE.
//
//   LoggedCampaign real = AnalyzeLoggedCampaignDetailed(manifest);
//   PredictiveCheck c = RunPredictiveCheck(manifest, real, AllFlights(real), scenario, {});
//   c.coverage[1];  c.passed;  c.verdict;
//
// Streams: simulation s of checked flight j draws from seed `options.seed`, design point j,
// replicate s, so the check does not depend on the thread count. The generator's rate is each
// logged flight's analysis rate (its error is drawn on a uniform grid at that rate and read at
// the flight's pair times by linear interpolation). The physical error component is refused (it
// needs the flight's yaw, which the ingest does not keep); the state-space component is drawn
// with u = the MOCAP position, its discrete matrices taken at the logged rate.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "doe/logged_campaign.h"
#include "doe/manifest.h"
#include "doe/scenario.h"

namespace vodoe::doe {

struct PredictiveCheckOptions {
  int simulations = 200;       // per logged flight
  double band = 0.90;          // central band of the simulated values
  double min_coverage = 0.85;  // of the real Allan points, on every axis, for the verdict
  std::uint64_t seed = 1;
  int threads = 0;             // OpenMP threads (0: the default); no result depends on it
};

// One real value against its simulated copies.
struct CheckedValue {
  double real = 0.0;
  double low = 0.0, median = 0.0, high = 0.0;  // the band's ends and the median of the copies
  double z = 0.0;                              // on log scale (see above); 0 when the copies agree exactly
  bool inside = false;
  int simulated = 0;                           // copies with a value (a fit can fail on one)
};

struct CheckedFlight {
  std::string name;
  std::string cell;                                 // "sequence=MH_04"
  std::array<std::vector<double>, 3> tau;           // s, per axis
  std::array<std::vector<CheckedValue>, 3> allan;   // the Allan deviation (m) at tau
  std::array<std::array<CheckedValue, 5>, 3> terms; // N, K, T_B, Q_B, R of the analysis' fit
  std::array<std::array<bool, 5>, 3> term_checked{};// false where neither real nor copies fit the term
  CheckedValue ate;                                  // ATE RMSE, m
};

// Per cell and axis: the mean z at each τ of the octave grid (over the cell's flights that reach
// it; tau the mean of their τ, which differ with the flights' rates) and the coverage.
struct CheckedCell {
  std::string cell;
  int axis = 0;
  std::vector<double> tau, mean_z, coverage;  // per τ
  double coverage_all = 0.0;
  int points = 0;
};

struct PredictiveCheck {
  PredictiveCheckOptions options;
  std::string scenario;  // its name
  std::vector<CheckedFlight> flights;
  std::vector<CheckedCell> cells;
  std::array<double, 3> coverage{};      // of the real Allan points, per axis
  std::array<int, 3> points{};
  std::array<double, 3> terms_coverage{};// of the real fitted terms, per axis (over the terms checked)
  double ate_coverage = 0.0;
  bool passed = false;
  std::string verdict;                   // one line
};

// The indices 0 … n−1 of a campaign's flights.
std::vector<std::size_t> AllFlights(const LoggedCampaign& campaign);

// Throws std::invalid_argument when a checked flight's levels match no run of the scenario (a
// factor of the scenario the manifest lacks, or a level it does not have), the scenario uses the
// physical component, or `flights` is empty.
PredictiveCheck RunPredictiveCheck(const Manifest& manifest, const LoggedCampaign& logged,
                                   const std::vector<std::size_t>& flights, const Scenario& scenario,
                                   const PredictiveCheckOptions& options = {});

// "name=level, …" of a logged flight.
std::string LoggedCellLabel(const Manifest& manifest, const ManifestFlight& flight);

}  // namespace vodoe::doe
