#include "doe/campaign_runner.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <utility>

#include <omp.h>

#include "doe/anova_transforms.h"
#include "doe/campaign_test.h"
#include "doe/flight_analysis.h"
#include "doe/flight_setup.h"
#include "doe/identification_method_registry.h"
#include "estimation/linear_model/factorial_data.h"
#include "estimation/linear_model/model_terms.h"
#include "estimation/linear_model/response_transform.h"

namespace vodoe::doe {
namespace {

bool FlightBefore(const FlightResult& a, const FlightResult& b) {
  return a.campaign != b.campaign ? a.campaign < b.campaign : a.run < b.run;
}

// The run sheet as a factorial table: one categorical factor per design factor, labelled as
// `vodoe design` prints the levels.
estimation::FactorialData DesignTable(const Design& design) {
  estimation::FactorialData data;
  for (std::size_t i = 0; i < design.factors.size(); ++i) {
    std::vector<std::string> labels;
    labels.reserve(design.runs.size());
    for (const DesignRun& run : design.runs) labels.push_back(run.levels[i].label);
    data.AddQualitative(design.factors[i].name, labels);
  }
  return data;
}

estimation::ModelTerms TermsNamed(const std::string& model, std::size_t factors) {
  if (model == "main") return estimation::ModelTerms::MainEffects(factors);
  if (model == "2way") return estimation::ModelTerms::TwoWay(factors);
  return estimation::ModelTerms::Full(factors);
}

estimation::AnovaOptions AnovaOptionsOf(const AnalysisSpec& spec) {
  estimation::AnovaOptions options;
  options.type = static_cast<estimation::SumOfSquares>(spec.anova.sstype);
  return options;
}

// Why response `name` is missing for this flight: the part of its analysis that did not run.
std::string MissingReason(const FlightResult& f, const std::string& name, bool noise_term) {
  std::string why = "the response " + name + " is missing for run " + std::to_string(f.run) + " of campaign " +
                    std::to_string(f.campaign);
  if (noise_term) return why + " (" + f.status + ")";
  return why + " (the identification failed: " + f.ident.error + ")";
}

}  // namespace

std::vector<FlightUnit> CampaignUnits(const Design& design, const CampaignRunOptions& options) {
  if (options.campaigns < 1) {
    throw std::invalid_argument("The number of campaigns must be at least 1, not " +
                                std::to_string(options.campaigns) + ".");
  }
  if (options.shard_count < 1 || options.shard_index < 0 || options.shard_index >= options.shard_count) {
    throw std::invalid_argument("Shard " + std::to_string(options.shard_index) + " of " +
                                std::to_string(options.shard_count) +
                                " does not exist; the shard index must satisfy 0 <= index < count.");
  }
  if (design.runs.empty()) throw std::invalid_argument("The design has no runs to fly.");
  std::vector<FlightUnit> units;
  const auto runs = static_cast<std::int64_t>(design.runs.size());
  units.reserve(static_cast<std::size_t>(options.campaigns * runs / options.shard_count + 1));
  std::int64_t i = 0;
  for (int c = 0; c < options.campaigns; ++c) {
    for (std::int64_t r = 0; r < runs; ++r, ++i) {
      if (i % options.shard_count == options.shard_index) units.push_back({c, static_cast<int>(r)});
    }
  }
  return units;
}

int CampaignReplicateStride(const Design& design) {
  int largest = 0;
  for (const DesignRun& run : design.runs) largest = std::max(largest, run.replicate);
  return largest + 1;
}

sim::FlightSpec CampaignFlightSpec(const Scenario& scenario, const Design& design, const FlightUnit& unit) {
  if (unit.run_index < 0 || unit.run_index >= static_cast<int>(design.runs.size())) {
    throw std::invalid_argument("The run index " + std::to_string(unit.run_index) + " is outside the run sheet of " +
                                std::to_string(design.runs.size()) + " runs.");
  }
  const DesignRun& run = design.runs[static_cast<std::size_t>(unit.run_index)];
  sim::FlightSpec spec = MakeFlightSpec(scenario, design, run);
  const std::uint64_t replicate = static_cast<std::uint64_t>(unit.campaign) * CampaignReplicateStride(design) +
                                  static_cast<std::uint64_t>(run.replicate);
  if (replicate > UINT32_MAX) {
    throw std::invalid_argument("Campaign " + std::to_string(unit.campaign) +
                                " needs a stream replicate beyond 2^32; run fewer campaigns.");
  }
  spec.key.replicate = static_cast<std::uint32_t>(replicate);
  return spec;
}

sim::FlightRecord FlyUnit(const Scenario& scenario, const Design& design, const FlightUnit& unit,
                          SharedFlightPaths* paths, const sim::Trajectory* reference) {
  const sim::FlightSpec spec = CampaignFlightSpec(scenario, design, unit);
  const DesignRun& run = design.runs[static_cast<std::size_t>(unit.run_index)];
  // The run's own flight.cells settings, if an entry matches its levels.
  sim::FlightOptions options = FlightOptionsOf(scenario, run);
  // The analysis never reads the motion-capture series; keeping it only costs memory (it is 16×
  // the VO table). It changes nothing else: the samples are drawn either way.
  options.record_mocap = false;
  if (scenario.simulation.reuse.mode != FlightReuse::kCell) return sim::SimulateFlight(spec, options, reference);
  std::optional<SharedFlightPaths> own;
  if (!paths) paths = &own.emplace(options, scenario.simulation.reuse);
  sim::FlightRecord record = *paths->PathOf(spec, options, CellFlightIndex(scenario, run));
  sim::DrawVoError(record, spec, options);
  return record;
}

std::vector<IdentificationLevel> IdentificationLevelsOf(const Design& design, int run_index) {
  const DesignRun& run = design.runs.at(static_cast<std::size_t>(run_index));
  std::vector<IdentificationLevel> levels;
  for (std::size_t i = 0; i < design.factors.size() && i < run.levels.size(); ++i) {
    levels.push_back({.factor = design.factors[i].name, .value = run.levels[i].value, .unit = design.factors[i].unit,
                      .label = run.levels[i].label});
  }
  return levels;
}

FlightResult SimulateAndAnalyze(const Scenario& scenario, const Design& design, const FlightUnit& unit,
                                SharedFlightPaths* paths, const sim::Trajectory* reference,
                                const std::vector<std::unique_ptr<IdentificationMethod>>* methods) {
  const sim::FlightRecord record = FlyUnit(scenario, design, unit, paths, reference);
  const DesignRun& run = design.runs[static_cast<std::size_t>(unit.run_index)];
  FlightResult labels;
  labels.campaign = unit.campaign;
  labels.run = run.run;
  FlightResult f = AnalyzeFlight(record, scenario.analysis,
                                 {.methods = methods, .flight = FlightName(labels),
                                  .levels = IdentificationLevelsOf(design, unit.run_index)});
  f.campaign = unit.campaign;
  f.run = run.run;
  f.design_point = run.design_point;
  f.replicate = run.replicate;
  return f;
}

void FlyFlights(const Scenario& scenario, const Design& design, const CampaignRunOptions& options,
                const std::set<std::pair<int, int>>& done,
                const std::function<void(const FlightResult&)>& on_flight_done) {
  const std::vector<FlightUnit> units = CampaignUnits(design, options);
  std::vector<FlightUnit> todo;
  for (const FlightUnit& u : units) {
    if (!done.count({u.campaign, design.runs[static_cast<std::size_t>(u.run_index)].run})) todo.push_back(u);
  }
  // Bad input is the same for every campaign: find it before any thread starts. The checked
  // reference of each design point is flown by all its units.
  std::map<int, sim::Trajectory> references;
  for (const FlightUnit& u : todo) {
    if (references.count(u.run_index)) continue;
    references.emplace(u.run_index,
                       sim::BuildFlightTrajectory(CampaignFlightSpec(scenario, design, u),
                                                  FlightOptionsOf(scenario, design.runs[static_cast<std::size_t>(u.run_index)])));
  }

  // Flights are the parallel unit; Eigen does not thread inside them (EIGEN_DONT_PARALLELIZE),
  // which would make the last bits depend on the team size.
  std::vector<std::string> errors(todo.size());
  // One object per identification method for the whole run (external commands get their folder).
  const std::vector<std::unique_ptr<IdentificationMethod>> methods =
      MakeIdentificationMethods(scenario.analysis, {.work_dir = options.ident_work_dir});
  SharedFlightPaths paths(scenario.simulation.flight, scenario.simulation.reuse);
  std::atomic<bool> stop{false};
  std::mutex callback;
  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
  const auto count = static_cast<std::int64_t>(todo.size());
#pragma omp parallel for schedule(dynamic) num_threads(threads)
  for (std::int64_t i = 0; i < count; ++i) {
    if (stop.load(std::memory_order_relaxed)) continue;
    const auto k = static_cast<std::size_t>(i);
    try {
      const FlightResult flight = SimulateAndAnalyze(scenario, design, todo[k], &paths, &references.at(todo[k].run_index), &methods);
      if (on_flight_done) {
        const std::lock_guard<std::mutex> lock(callback);
        on_flight_done(flight);
      }
    } catch (const std::exception& e) {
      errors[k] = "Run " + std::to_string(design.runs[static_cast<std::size_t>(todo[k].run_index)].run) +
                  " of campaign " + std::to_string(todo[k].campaign) + ": " + e.what();
      stop.store(true);
    } catch (...) {
      errors[k] = "Run " + std::to_string(design.runs[static_cast<std::size_t>(todo[k].run_index)].run) +
                  " of campaign " + std::to_string(todo[k].campaign) + " failed with an unknown exception.";
      stop.store(true);
    }
  }
  for (const std::string& e : errors) {
    if (!e.empty()) throw std::runtime_error(e);
  }
}

std::vector<FlightResult> RunFlights(const Scenario& scenario, const Design& design, const CampaignRunOptions& options,
                                     const std::vector<FlightResult>& done,
                                     const std::function<void(const FlightResult&)>& on_flight_done) {
  std::set<std::pair<int, int>> have;
  for (const FlightResult& f : done) {
    if (!have.insert({f.campaign, f.run}).second) {
      throw std::invalid_argument("The finished flights hold run " + std::to_string(f.run) + " of campaign " +
                                  std::to_string(f.campaign) + " twice.");
    }
  }
  std::vector<FlightResult> all = done;
  FlyFlights(scenario, design, options, have, [&](const FlightResult& f) {
    if (on_flight_done) on_flight_done(f);
    all.push_back(f);
  });
  std::sort(all.begin(), all.end(), FlightBefore);
  return all;
}

std::string ResolveAnovaModel(const Scenario& scenario, const Design& design) {
  switch (scenario.analysis.anova.model) {
    case AnovaModelChoice::kMain: return "main";
    case AnovaModelChoice::kTwoWay: return "2way";
    case AnovaModelChoice::kFull: return "full";
    case AnovaModelChoice::kAuto: break;
  }
  try {
    if (CampaignAnovaModel(scenario, design, "2way").ErrorDf() >= 1.0) return "2way";
  } catch (const std::invalid_argument&) {
    // No error degrees of freedom, or interactions aliased in a fraction: main effects only.
  }
  return "main";
}

estimation::AnovaModel CampaignAnovaModel(const Scenario& scenario, const Design& design, const std::string& terms) {
  return estimation::AnovaModel(DesignTable(design), TermsNamed(terms, design.factors.size()),
                                AnovaOptionsOf(scenario.analysis));
}

PooledBoxCox::PooledBoxCox(const Scenario& scenario, const Design& design)
    : noise_model_(scenario.analysis.noise_model), responses_(ResponseNames(noise_model_).size()) {
  for (std::size_t i = 0; i < design.runs.size(); ++i) {
    row_of_run_[design.runs[i].run] = static_cast<Eigen::Index>(i);
    cells_.push_back(design.runs[i].design_point);
  }
  try {
    model_matrix_ = CampaignAnovaModel(scenario, design, ResolveAnovaModel(scenario, design)).Design().matrix;
  } catch (const std::invalid_argument&) {
    // The campaign ANOVA reports why the model cannot be fitted.
  }
}

void PooledBoxCox::Add(const FlightResult& f) {
  const auto it = row_of_run_.find(f.run);
  if (it == row_of_run_.end()) {
    throw std::invalid_argument("A flight of campaign " + std::to_string(f.campaign) + " names run " +
                                std::to_string(f.run) + ", which the run sheet of " + std::to_string(cells_.size()) +
                                " runs does not have.");
  }
  Campaign& c = campaigns_[f.campaign];
  if (c.present.empty()) {
    c.values.setZero(static_cast<Eigen::Index>(responses_), static_cast<Eigen::Index>(cells_.size()));
    c.present.assign(cells_.size(), false);
  }
  c.present[static_cast<std::size_t>(it->second)] = true;
  for (std::size_t j = 0; j < responses_; ++j) {
    c.values(static_cast<Eigen::Index>(j), it->second) = ResponseValue(f, noise_model_, j);
  }
}

BoxCoxLambdas PooledBoxCox::Lambdas() const {
  BoxCoxLambdas out;
  out.lambda.assign(responses_, std::numeric_limits<double>::quiet_NaN());
  out.error.assign(responses_, "");
  for (std::size_t j = 0; j < responses_; ++j) {
    std::vector<Eigen::VectorXd> values;
    for (const auto& [campaign, c] : campaigns_) {
      if (std::find(c.present.begin(), c.present.end(), false) != c.present.end()) continue;
      values.push_back(c.values.row(static_cast<Eigen::Index>(j)).transpose());
    }
    out.lambda[j] = PooledBoxCoxLambda(values, cells_, model_matrix_, &out.error[j]);
  }
  return out;
}

std::vector<CampaignAnova> AnalyzeCampaigns(const Scenario& scenario, const Design& design,
                                            const std::vector<FlightResult>& flights, const BoxCoxLambdas* lambdas) {
  const estimation::NoiseModelKind noise_model = scenario.analysis.noise_model;
  const std::vector<std::string> names = ResponseNames(noise_model);
  const std::size_t noise_responses = names.size() - 5;  // the last five are model characteristics
  std::map<int, std::size_t> row_of_run;
  for (std::size_t i = 0; i < design.runs.size(); ++i) row_of_run[design.runs[i].run] = i;

  std::map<int, std::vector<const FlightResult*>> campaigns;
  for (const FlightResult& f : flights) {
    std::vector<const FlightResult*>& rows = campaigns[f.campaign];
    rows.resize(design.runs.size(), nullptr);
    const auto it = row_of_run.find(f.run);
    if (it == row_of_run.end()) {
      throw std::invalid_argument("A flight of campaign " + std::to_string(f.campaign) + " names run " +
                                  std::to_string(f.run) + ", which the run sheet of " +
                                  std::to_string(design.runs.size()) + " runs does not have.");
    }
    rows[it->second] = &f;
  }

  std::optional<estimation::AnovaModel> model;
  std::optional<CampaignTest> test;  // analysis.anova.test and weights on that model
  std::string model_error;
  bool model_built = false;
  // analysis.anova.transform; Box–Cox λ per response pooled over the complete campaigns (of
  // `flights`, or of the whole run when the caller gives them).
  const estimation::ResponseTransform transform = scenario.analysis.anova.transform;
  BoxCoxLambdas own;
  if (transform == estimation::ResponseTransform::kBoxCox && lambdas == nullptr) {
    PooledBoxCox pooled(scenario, design);
    for (const FlightResult& f : flights) pooled.Add(f);
    own = pooled.Lambdas();
    lambdas = &own;
  }
  if (transform != estimation::ResponseTransform::kBoxCox) lambdas = nullptr;  // λ is NaN unless boxcox
  const std::vector<double> no_lambda(names.size(), std::numeric_limits<double>::quiet_NaN());
  const std::vector<double>& lambda = lambdas ? lambdas->lambda : no_lambda;
  const std::vector<std::string> no_error(names.size());
  const std::vector<std::string>& lambda_error = lambdas ? lambdas->error : no_error;
  if (lambda.size() != names.size() || lambda_error.size() != names.size()) {
    throw std::invalid_argument("The Box-Cox lambdas given are for " + std::to_string(lambda.size()) + " responses, not " +
                                std::to_string(names.size()) + ".");
  }
  std::vector<CampaignAnova> result;
  for (const auto& [campaign, rows] : campaigns) {
    if (std::find(rows.begin(), rows.end(), nullptr) != rows.end()) continue;
    if (!model_built) {
      model_built = true;
      const std::string terms = ResolveAnovaModel(scenario, design);
      try {
        model.emplace(CampaignAnovaModel(scenario, design, terms));
        test.emplace(scenario.analysis.anova, *model, StrataOf(design), scenario.seed);
      } catch (const std::invalid_argument& e) {
        model.reset();
        model_error = "the " + terms + " ANOVA model cannot be fitted to this design: " + e.what();
      }
    }
    CampaignAnova ca;
    ca.campaign = campaign;
    Eigen::VectorXd y(static_cast<Eigen::Index>(rows.size())), se(static_cast<Eigen::Index>(rows.size()));
    for (std::size_t j = 0; j < names.size(); ++j) {
      ResponseAnova ra;
      ra.response = names[j];
      // As the store reads back a response that was not analysed: a Total row of NaN.
      ra.total = {.name = "Total", .ss = std::nan(""), .df = std::nan(""), .ms = std::nan(""), .f = std::nan(""),
                  .p = std::nan("")};
      if (!model) {
        ra.error = model_error;
        ca.responses.push_back(std::move(ra));
        continue;
      }
      for (std::size_t i = 0; i < rows.size(); ++i) {
        y[static_cast<Eigen::Index>(i)] = ResponseValue(*rows[i], noise_model, j);
        se[static_cast<Eigen::Index>(i)] = ResponseStandardError(*rows[i], noise_model, j);
        if (!std::isfinite(y[static_cast<Eigen::Index>(i)]) && ra.error.empty()) {
          ra.error = MissingReason(*rows[i], names[j], j < noise_responses);
        }
      }
      if (ra.error.empty() && transform != estimation::ResponseTransform::kNone) {
        if (transform == estimation::ResponseTransform::kBoxCox && std::isnan(lambda[j])) {
          ra.error = "no Box-Cox transform of " + names[j] + ": " + lambda_error[j];
        } else {
          try {
            y = estimation::ApplyTransform(transform, y, lambda[j]);
            ra.lambda = lambda[j];
          } catch (const std::invalid_argument& e) {
            ra.error = "no " + estimation::ResponseTransformName(transform) + " transform of " + names[j] +
                       " in campaign " + std::to_string(campaign) + ": " + e.what();
          }
        }
      }
      if (ra.error.empty() && y.maxCoeff() == y.minCoeff()) {
        // E.g. T_B held at the same bound in every run: F would be 0/0.
        ra.error = "the response " + names[j] + " has the same value in every run of campaign " +
                   std::to_string(campaign) + "; there is no variation to analyse";
      }
      if (ra.error.empty()) {
        try {
          const CampaignTestResult r = test->Analyze(
              y, se, {}, {.response = static_cast<std::uint32_t>(j), .campaign = static_cast<std::uint32_t>(campaign)});
          if (r.ok) {
            ra.sources = r.table.sources;
            ra.residual = r.table.error;
            ra.total = r.table.total;
            ra.ok = true;
          } else {
            ra.error = "no " + AnovaTestName(scenario.analysis.anova.test) + " test of " + names[j] + " in campaign " +
                       std::to_string(campaign) + ": " + r.error;
          }
        } catch (const std::invalid_argument& e) {
          ra.error = e.what();
        }
      }
      ca.responses.push_back(std::move(ra));
    }
    result.push_back(std::move(ca));
  }
  return result;
}

}  // namespace vodoe::doe
