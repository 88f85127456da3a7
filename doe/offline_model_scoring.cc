#include "doe/offline_model_scoring.h"

#include <stdexcept>

#include "doe/analysis_spec.h"
#include "doe/flight_analysis.h"

namespace vodoe::doe {

std::vector<ModelVariant> ModelVariantsOf(const std::vector<OfflineModel>& models) {
  std::vector<ModelVariant> variants;
  for (const OfflineModel& m : models) {
    try {
      ParseIdentInput(m.input);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("In " + m.where + ", flight " + m.flight + ": " + e.what());
    }
    const ModelVariant v{.method = m.method, .input = m.input};
    bool seen = false;
    for (const ModelVariant& w : variants) seen = seen || w == v;
    if (!seen) variants.push_back(v);
  }
  return variants;
}

std::map<std::string, std::vector<const OfflineModel*>> ModelsByFlight(const std::vector<OfflineModel>& models,
                                                                        const std::vector<ModelVariant>& variants) {
  std::map<std::string, std::vector<const OfflineModel*>> by_flight;
  for (const OfflineModel& m : models) {
    std::vector<const OfflineModel*>& slots = by_flight[m.flight];
    slots.resize(variants.size(), nullptr);
    for (std::size_t k = 0; k < variants.size(); ++k) {
      if (variants[k] != ModelVariant{.method = m.method, .input = m.input}) continue;
      if (slots[k] != nullptr) {
        throw std::invalid_argument("In " + m.where + ", flight " + m.flight + " has a second model by " + m.method + " from " +
                                    m.input + " (the first is " + slots[k]->where + "); give one model per flight, "
                                    "method and input.");
      }
      slots[k] = &m;
    }
  }
  return by_flight;
}

namespace {

IdentResult FailedIdent(const std::string& why) {
  IdentResult r;
  r.ok = false;
  r.error = why;
  return r;
}

}  // namespace

FlightResult ScoreFlightModels(const FlightWithTruth& flight, const std::vector<const OfflineModel*>& models,
                               const std::vector<ModelVariant>& variants, const ModelScoringOptions& options) {
  if (models.size() != variants.size()) {
    throw std::invalid_argument("ScoreFlightModels: " + std::to_string(models.size()) + " models for " +
                                std::to_string(variants.size()) + " variants");
  }
  // The labels AnalyzeFlight and SimulateAndAnalyze give a flight of the runner.
  FlightResult f;
  f.campaign = flight.campaign;
  f.run = flight.run;
  f.design_point = flight.design_point;
  f.replicate = flight.replicate;
  f.status = flight.status;
  f.vo_samples = static_cast<int>(flight.vo_error.rows());
  f.state_space_truth = flight.truth;
  const Eigen::MatrixXd& y = flight.vo_error;
  for (std::size_t k = 0; k < variants.size(); ++k) {
    IdentVariant v;
    v.method = variants[k].method;
    v.input = variants[k].input;
    const IdentInput input = ParseIdentInput(v.input);
    const Eigen::MatrixXd& u = input == IdentInput::kTruePosition ? flight.true_position : flight.vo_position;
    const OfflineModel* m = models[k];
    if (m == nullptr) {
      v.ident = FailedIdent("MODELS.json has no model of this flight by " + v.method + " from " + v.input);
    } else if (!m->model) {
      v.ident = FailedIdent("the method reports: " + m->error);
    } else {
      // The invariants the runner checks of a method's answer: here they are the file's errors.
      try {
        CheckIdentifiedModel(*m->model, u.cols(), y.cols(), options.order, options.feedthrough);
      } catch (const std::exception& e) {
        throw std::invalid_argument("In " + m->where + ", flight " + flight.name + ": " + e.what());
      }
      // As IdentifyWith in doe/flight_analysis.cc: what DescribeIdentifiedModel throws (an
      // unstable predictor A − K C) is the identification's failure.
      try {
        v.ident = DescribeIdentifiedModel(*m->model, u, y);
      } catch (const std::exception& e) {
        v.ident = FailedIdent(e.what());
      }
    }
    if (f.state_space_truth.alone && v.ident.ok) CompareWithTruth(v, f.state_space_truth, input, y);
    if (!v.ident.ok) {
      f.notes += (f.notes.empty() ? "" : "\n") + flight.name + ": the identification " + v.method + "." + v.input +
                 " failed: " + v.ident.error;
    }
    f.ident_variants.push_back(std::move(v));
  }
  if (!f.ident_variants.empty()) f.ident = f.ident_variants.front().ident;
  return f;
}

}  // namespace vodoe::doe
