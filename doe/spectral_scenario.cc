#include "doe/spectral_scenario.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "doe/fitted_scenario_text.h"
#include "doe/predictive_check.h"
#include "estimation/allan/allan_variance.h"
#include "sim/vo_error/spectral_error.h"
#include "sim/trajectory/thesis_trajectory.h"

namespace vodoe::doe {
namespace {

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The laps of the default thesis trajectory (height 1 m, TAV 0.2 rad/s, no yaw following) whose
// planned flight lasts `duration`: the duration is affine in the laps.
double LapsFor(double duration) {
  sim::ThesisTrajectoryOptions o;
  o.laps = 1.0;
  const double one = sim::BuildThesisTrajectory(1.0, 0.2, false, o).Duration();
  o.laps = 2.0;
  const double two = sim::BuildThesisTrajectory(1.0, 0.2, false, o).Duration();
  const double laps = 1.0 + (duration - one) / (two - one);
  return std::max(0.25, std::round(laps * 100.0) / 100.0);
}

bool HasNumericFactor(const Manifest& m, const std::string& name) {
  for (const Factor& f : m.factors) {
    if (f.name == name && f.IsQuantitative()) return true;
  }
  return false;
}

std::string List(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v[i]);
    s += (i ? ", " : "") + std::string(b);
  }
  return s + "]";
}

}  // namespace

SpectralScenario FitSpectralScenario(const Manifest& manifest, const LoggedCampaign& campaign,
                                     const std::vector<std::size_t>& flights, const SpectralFitOptions& options) {
  if (!HasDesign(manifest)) {
    throw std::invalid_argument("The fitted scenario needs a design: " + manifest.source +
                                " has no factor with two or more levels (trials of one condition); vodoe analyze gives the "
                                "per-flight and pooled figures.");
  }
  if (flights.empty()) throw std::invalid_argument("The spectral model needs at least one logged flight.");
  // The trials of each condition, in manifest order.
  std::map<std::vector<int>, std::vector<std::size_t>> cells;
  for (std::size_t i : flights) cells[manifest.flights[i].level_index].push_back(i);
  SpectralScenario out;
  std::vector<double> durations, rates;
  int replicates = 1;
  for (const auto& [levels, members] : cells) {
    std::map<std::string, std::string> named;
    for (std::size_t k = 0; k < manifest.factors.size(); ++k) {
      const Factor& f = manifest.factors[k];
      if (f.LevelCount() < 2) continue;  // a one-level factor is not in the design
      const std::size_t l = static_cast<std::size_t>(levels[k]);
      named[f.name] = f.IsQuantitative() ? YamlNumber(f.values[l]) : f.labels[l];
    }
    std::vector<const IngestedFlight*> trials;
    for (std::size_t i : members) {
      trials.push_back(&campaign.flights[i]);
      durations.push_back(static_cast<double>(campaign.flights[i].analysed_error.rows() - 1) / campaign.flights[i].rate_hz);
      rates.push_back(campaign.flights[i].rate_hz);
    }
    SpectralFitOptions o = options;
    o.seed = options.seed + out.cells.size();
    out.cells.push_back(FitSpectralCell(trials, named, o));
    replicates = std::max(replicates, static_cast<int>(members.size()));
  }
  out.duration = Median(durations);
  out.rate = Median(rates);
  out.laps = LapsFor(out.duration);

  std::ostringstream y;
  y << "# Written by `vodoe fit` from the logged campaign '" << manifest.name << "' (" << manifest.source << ", "
    << flights.size() << " flights): per logged condition the pooled PSD of the VO error per axis and\n"
       "# the spread of its level between trials (error_model.spectral), so that `vodoe run` simulates flights\n"
       "# whose errors look like the logged ones; `vodoe check` measures how well they do.\n";
  y << "name: " << YamlQuoted(manifest.name + "-fitted") << "\n";
  y << "description: " << YamlQuoted("spectral VO error model fitted by vodoe fit to the logged campaign " + manifest.name)
    << "\n";
  y << "seed: 1\n";
  y << FactorsYaml(manifest);
  y << "design: {type: full, replicates: " << replicates << ", randomize: true}\n";
  y << "flight:\n  factors: {height: " << (HasNumericFactor(manifest, "height") ? "height" : "\"\"")
    << ", tav: " << (HasNumericFactor(manifest, "tav") ? "tav" : "\"\"") << ", yaw_following: \"\"}\n";
  y << "  # laps: the planned flight lasts the logged flights' median " << YamlNumber(std::round(out.duration * 10) / 10)
    << " s (at the default height and TAV)\n";
  y << "  trajectory: {laps: " << YamlNumber(out.laps) << "}\n";
  y << "  vo: {rate: " << YamlNumber(std::round(out.rate * 1000.0) / 1000.0) << "}\n";
  y << "error_model:\n  components: [spectral]\n  spectral:\n    cells:\n";
  for (const SpectralCell& c : out.cells) {
    y << "      - levels: {";
    std::size_t k = 0;
    for (const auto& [name, level] : c.levels) y << (k++ ? ", " : "") << YamlQuoted(name) << ": " << YamlQuoted(level);
    y << "}\n        frequencies: " << List(c.model.frequencies) << "\n        psd:\n";
    for (int a = 0; a < 3; ++a) y << "          " << sim::kAxisNames[static_cast<std::size_t>(a)] << ": " << List(c.model.psd[static_cast<std::size_t>(a)]) << "\n";
    y << "        flight_to_flight:  # sd of each flight's log-amplitude at these frequencies\n          frequencies: "
      << List(c.model.variation_frequencies) << "\n          sd: {";
    const auto per_axis = [&y](const std::array<std::vector<double>, 3>& v) {
      for (int a = 0; a < 3; ++a) y << (a ? ", " : "") << sim::kAxisNames[static_cast<std::size_t>(a)] << ": " << List(v[static_cast<std::size_t>(a)]);
    };
    per_axis(c.model.variation_sd);
    y << "}\n          dof: " << c.model.variation_dof << "\n";
    if (!c.model.variation_sampling_sd[0].empty()) {
      y << "          # the part of a flight's spread that sampling alone gives a flight of sampling_duration s\n"
           "          sampling_sd: {";
      per_axis(c.model.variation_sampling_sd);
      y << "}\n          sampling_duration: " << YamlNumber(std::round(c.model.variation_sampling_duration * 100) / 100) << "\n";
    }
    y << "        logged: {flights: " << c.logged_flights
      << ", duration: " << YamlNumber(std::round(c.logged_duration * 100) / 100) << ", rate: "
      << YamlNumber(std::round(c.logged_rate * 1000) / 1000) << "}\n";
  }
  y << AnalysisYaml(manifest.analysis);
  y << "provenance:\n  tool: \"vodoe fit\"\n  manifest: " << YamlQuoted(manifest.source) << "\n  model: "
    << YamlQuoted("spectral: pooled prewhitened Hann periodogram per axis, " + std::to_string(options.bins_per_decade) +
                  " bins per decade; flight-to-flight log-amplitude per axis at 3 frequency nodes, by the method of moments")
    << "\n  flights:\n";
  for (std::size_t i : flights) {
    const IngestedFlight& f = campaign.flights[i];
    y << "    - {name: " << YamlQuoted(f.name) << ", vo: " << YamlQuoted(f.vo_path) << ", mocap: " << YamlQuoted(f.mocap_path)
      << ", cell: " << YamlQuoted(LoggedCellLabel(manifest, manifest.flights[i])) << "}\n";
  }
  // Goodness of fit: per cell and axis, the RMS over the octave τ (m ≤ n/8) of the log ratio of
  // the model's closed-form Allan deviation to the trials' (root mean Allan variance).
  y << "  fit:  # rms_log_ratio: RMS over tau of ln(model ADEV / logged ADEV)\n";
  std::size_t c = 0;
  for (const auto& [levels, members] : cells) {
    const SpectralCell& cell = out.cells[c++];
    for (int a = 0; a < 3; ++a) {
      const IngestedFlight& shortest = campaign.flights[*std::min_element(members.begin(), members.end(), [&](std::size_t p, std::size_t q) {
        return campaign.flights[p].analysed_error.rows() < campaign.flights[q].analysed_error.rows();
      })];
      std::vector<std::int64_t> m;
      for (std::int64_t k = 1; 8 * k <= shortest.analysed_error.rows(); k *= 2) m.push_back(k);
      double ss = 0.0;
      for (std::int64_t k : m) {
        double mean = 0.0;
        for (std::size_t i : members) {
          const IngestedFlight& f = campaign.flights[i];
          mean += estimation::ComputeAllanVarianceAt(f.analysed_error.col(a), f.rate_hz, estimation::AllanEstimator::kOverlapping, {k}).avar[0];
        }
        mean /= static_cast<double>(members.size());
        const double model = sim::SpectralAllanVariance(cell.model, a, static_cast<double>(k) / shortest.rate_hz, shortest.rate_hz);
        ss += std::pow(0.5 * std::log(model / mean), 2);
      }
      char b[64];
      std::snprintf(b, sizeof b, "%.3g", std::sqrt(ss / static_cast<double>(std::max<std::size_t>(1, m.size()))));
      y << "    - {cell: " << YamlQuoted(LoggedCellLabel(manifest, manifest.flights[members.front()])) << ", axis: "
        << sim::kAxisNames[static_cast<std::size_t>(a)] << ", rms_log_ratio: " << b << "}\n";
    }
  }
  out.yaml = y.str();
  return out;
}

}  // namespace vodoe::doe
