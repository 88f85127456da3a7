#include "doe/predictor_cross_validation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>

#include <omp.h>

#include "doe/campaign_runner.h"
#include "doe/flight_analysis.h"
#include "doe/flight_reuse.h"
#include "doe/flight_setup.h"
#include "estimation/subspace/kalman_predictor.h"

namespace vodoe::doe {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kResponses = 1 + kAxes;  // E_abs, E_abs_x, E_abs_y, E_abs_z
const char* const kResponseNames[kResponses] = {"E_abs", "E_abs_x", "E_abs_y", "E_abs_z"};

// One (model, flight) comparison: E_abs of the held-out, in-sample and true predictors.
struct Pair {
  std::vector<double> held_out, in_sample, truth;
};

struct Sums {
  std::array<double, kResponses> held_out{}, in_sample{}, truth{};
  int pairs = 0, unstable = 0, truth_pairs = 0;
  std::vector<int> campaigns;
};

void Add(Sums& s, const Pair& p, int campaign) {
  if (p.in_sample.empty() || !std::isfinite(p.in_sample[0])) return;
  if (p.held_out.empty() || !std::isfinite(p.held_out[0])) {
    ++s.unstable;
    return;
  }
  ++s.pairs;
  for (int r = 0; r < kResponses; ++r) {
    s.held_out[static_cast<std::size_t>(r)] += p.held_out[static_cast<std::size_t>(r)];
    s.in_sample[static_cast<std::size_t>(r)] += p.in_sample[static_cast<std::size_t>(r)];
  }
  if (!p.truth.empty() && std::isfinite(p.truth[0])) {
    ++s.truth_pairs;
    for (int r = 0; r < kResponses; ++r) s.truth[static_cast<std::size_t>(r)] += p.truth[static_cast<std::size_t>(r)];
  }
  if (std::find(s.campaigns.begin(), s.campaigns.end(), campaign) == s.campaigns.end()) s.campaigns.push_back(campaign);
}

void Emit(PredictorCrossValidation& cv, const Sums& s, const std::string& scheme, int k) {
  for (int r = 0; r < kResponses; ++r) {
    PredictorValidation v;
    v.response = kResponseNames[r];
    v.scheme = scheme;
    v.k = k;
    v.pairs = s.pairs;
    v.unstable = s.unstable;
    v.campaigns = static_cast<int>(s.campaigns.size());
    v.held_out = s.pairs ? s.held_out[static_cast<std::size_t>(r)] / s.pairs : kNaN;
    v.in_sample = s.pairs ? s.in_sample[static_cast<std::size_t>(r)] / s.pairs : kNaN;
    // The truth's mean only when every pair has it, so that the three compare like with like.
    v.truth = s.pairs && s.truth_pairs == s.pairs ? s.truth[static_cast<std::size_t>(r)] / s.pairs : kNaN;
    cv.rows.push_back(v);
  }
}

}  // namespace

std::vector<double> PredictorAbsoluteErrors(const estimation::InnovationForm& model, const Eigen::MatrixXd& u,
                                            const Eigen::MatrixXd& y) {
  const Eigen::Index l = y.cols();
  std::vector<double> out(static_cast<std::size_t>(1 + l), kNaN);
  estimation::PredictorSystem p;
  try {
    p = estimation::CompletePredictor(model.model, model.K);  // eq. 3.59–3.63; throws when unstable
  } catch (const std::exception&) {
    return out;
  }
  const Eigen::MatrixXd y_hat = estimation::PredictOneStep(p, u, y, Eigen::VectorXd::Zero(p.A.rows()));
  out[0] = estimation::AbsoluteErrorStatistics(y, y_hat).mean;  // eq. 3.70: ‖y(t) − ŷ(t)‖₂
  for (Eigen::Index k = 0; k < l; ++k) {
    out[static_cast<std::size_t>(1 + k)] = estimation::AbsoluteErrorStatistics(y.col(k), y_hat.col(k)).mean;
  }
  return out;
}

PredictorCrossValidation RunPredictorCrossValidation(const CampaignResults& results, const Scenario& scenario,
                                                     const PredictorCrossValidationOptions& options) {
  if (options.max_campaigns < 0) {
    throw std::invalid_argument("The predictor cross-validation's max_campaigns must be >= 0 (0: all), not " +
                                std::to_string(options.max_campaigns) + ".");
  }
  PredictorCrossValidation cv;
  const Design& design = results.design;
  const std::size_t runs = design.runs.size();
  if (runs == 0) return cv;

  // Complete campaigns, flights in run order.
  const std::vector<std::vector<const FlightResult*>> complete = CompleteCampaigns(results, false);
  const int stride = CampaignReplicateStride(design);
  cv.held_out_flight = stride >= 2 ? "replicate" : "previous campaign";
  const std::size_t first_test = stride >= 2 ? 0 : 1;
  if (complete.size() <= first_test) {
    cv.notes.push_back("no predictor cross-validation: the design has one flight per cell and the run " +
                       std::to_string(complete.size()) + " complete campaign(s); a held-out flight needs two");
    return cv;
  }
  std::size_t last_test = complete.size();
  if (options.max_campaigns > 0) last_test = std::min(last_test, first_test + static_cast<std::size_t>(options.max_campaigns));
  cv.campaigns = static_cast<int>(last_test - first_test);
  const PrimaryIdentification primary = PrimaryIdentificationOf(*complete.front().front(), scenario);
  cv.method = primary.method;
  cv.input = primary.input;
  const IdentInput input = ParseIdentInput(cv.input);

  // Fly the test campaigns again: (u, y) of every flight.
  struct Series {
    Eigen::MatrixXd u, y;
  };
  std::vector<FlightUnit> units;
  for (std::size_t t = first_test; t < last_test; ++t) {
    for (std::size_t k = 0; k < runs; ++k) units.push_back({complete[t][k]->campaign, static_cast<int>(k)});
  }
  std::vector<Series> series(units.size());
  std::vector<std::string> errors(units.size());
  {
    sim::FlightOptions flight_options = scenario.simulation.flight;
    flight_options.record_mocap = false;
    SharedFlightPaths paths(flight_options, scenario.simulation.reuse);
    const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic) num_threads(threads)
    for (std::size_t i = 0; i < units.size(); ++i) {
      try {
        const sim::FlightRecord record = FlyUnit(scenario, design, units[i], &paths);
        series[i].u = input == IdentInput::kTruePosition ? Eigen::MatrixXd(record.vo_truth) : Eigen::MatrixXd(record.vo_position);
        series[i].y = record.vo_error;
      } catch (const std::exception& e) {
        errors[i] = e.what();
      }
    }
  }
  for (std::size_t i = 0; i < units.size(); ++i) {
    if (!errors[i].empty()) {
      throw std::invalid_argument("The predictor cross-validation could not fly run " + std::to_string(units[i].run_index + 1) +
                                  " of campaign " + std::to_string(units[i].campaign) + " again: " + errors[i]);
    }
  }
  cv.flights_flown = static_cast<int>(units.size());

  const auto truth_errors = [&](const FlightResult& f, const Series& s) {
    if (!f.state_space_truth.alone) return std::vector<double>{};
    return PredictorAbsoluteErrors(ReachableModelForInput(f.state_space_truth, input), s.u, s.y);
  };

  // "flight": the model of another flight of the cell on this flight.
  Sums flight_sums;
  std::vector<Pair> pairs(units.size());
#pragma omp parallel for schedule(dynamic) num_threads(options.threads > 0 ? options.threads : omp_get_max_threads())
  for (std::size_t i = 0; i < units.size(); ++i) {
    const std::size_t t = first_test + i / runs, k = i % runs;
    const FlightResult& f = *complete[t][k];
    const FlightResult* other = nullptr;
    if (stride >= 2) {
      for (const FlightResult* g : complete[t]) {
        if (g->design_point == f.design_point && g->replicate == (f.replicate + 1) % stride) other = g;
      }
    } else {
      other = complete[t - 1][k];
    }
    if (!other || other == &f || !f.ident.ok || !other->ident.ok) continue;
    pairs[i].in_sample = PredictorAbsoluteErrors(InnovationFormOf(f.ident), series[i].u, series[i].y);
    pairs[i].held_out = PredictorAbsoluteErrors(InnovationFormOf(other->ident), series[i].u, series[i].y);
    pairs[i].truth = truth_errors(f, series[i]);
  }
  for (std::size_t i = 0; i < units.size(); ++i) Add(flight_sums, pairs[i], units[i].campaign);
  Emit(cv, flight_sums, "flight", 1);

  // "tav_level": the campaign's interpolation without one TAV level, at that level.
  const std::string& tav_name = scenario.simulation.factors.tav;
  std::vector<double> levels;
  for (const Factor& factor : design.factors) {
    if (factor.name == tav_name && factor.IsQuantitative()) levels = factor.values;
  }
  std::sort(levels.begin(), levels.end());
  levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
  if (levels.size() < 3) {
    cv.notes.push_back("no held-out TAV level: the design has " + std::to_string(levels.size()) +
                       " TAV levels, and a line fitted without one needs at least 3");
    return cv;
  }
  Sums level_sums;
  bool output_basis = true;
  for (std::size_t t = first_test; t < last_test; ++t) {
    for (const FlightResult* f : complete[t]) {
      if (!f->ident.ok) continue;
      try {
        ToOutputBasis(f->ident);
      } catch (const std::invalid_argument&) {
        output_basis = false;
      }
    }
  }
  cv.tav_basis = output_basis ? "output" : "identified";
  for (std::size_t t = first_test; t < last_test; ++t) {
    std::vector<IdentResult> models;
    std::vector<double> tav;
    std::vector<std::size_t> index;  // into series
    for (std::size_t k = 0; k < runs; ++k) {
      const FlightResult& f = *complete[t][k];
      if (!f.ident.ok) continue;
      models.push_back(output_basis ? ToOutputBasis(f.ident) : f.ident);
      tav.push_back(FactorValues(design, design.runs[k]).at(tav_name));
      index.push_back((t - first_test) * runs + k);
    }
    std::optional<InterpolatedModels> all;
    try {
      all = InterpolateModels(models, tav, options.interpolation);
    } catch (const std::invalid_argument&) {
      continue;
    }
    for (const double level : levels) {
      std::vector<IdentResult> fit;
      std::vector<double> fit_tav;
      for (std::size_t m = 0; m < models.size(); ++m) {
        if (tav[m] != level) {
          fit.push_back(models[m]);
          fit_tav.push_back(tav[m]);
        }
      }
      std::optional<InterpolatedModels> without;
      try {
        without = InterpolateModels(fit, fit_tav, options.interpolation);
      } catch (const std::invalid_argument&) {
        continue;
      }
      const estimation::InnovationForm held = without->At(level), in = all->At(level);
      for (std::size_t m = 0; m < models.size(); ++m) {
        if (tav[m] != level) continue;
        const Series& s = series[index[m]];
        Pair p;
        p.in_sample = PredictorAbsoluteErrors(in, s.u, s.y);
        p.held_out = PredictorAbsoluteErrors(held, s.u, s.y);
        p.truth = truth_errors(*complete[t][index[m] % runs], s);
        Add(level_sums, p, complete[t].front()->campaign);
      }
    }
  }
  Emit(cv, level_sums, "tav_level", static_cast<int>(levels.size()));
  return cv;
}

}  // namespace vodoe::doe
