// The scoring of models identified offline, by any tool, against the truth of simulated flights
// (`vodoe score FLIGHTS.h5 MODELS.json`): each model goes through exactly the steps the campaign
// runner takes for a model an identification method returned — the invariants (doe::
// CheckIdentifiedModel), the characteristics, noise-model checks and Kalman predictor on the flight
// (doe::DescribeIdentifiedModel), the state-basis-free comparison with the true model for its input
// (doe::CompareWithTruth) — so that the bias table (doe::IdentificationBias) of the scored flights
// is the one `vodoe run` gives the same models from its own flights.
//
//   std::vector<ModelVariant> variants = ModelVariantsOf(models);     // method × input, first seen first
//   auto by_flight = ModelsByFlight(models, variants);
//   FlightResult f = ScoreFlightModels(flight, by_flight.at(flight.name), variants, {});
//   results.flights.push_back(f);  …  doe::IdentificationBias(results);
//
// Failures: a model with wrong sizes, a value that is not finite, a Σe that is not positive
// definite, or a D when feedthrough is off, is bad input (std::invalid_argument naming the model's
// place in MODELS.json, the flight and the reason). A model the runner would also fail on — an
// unstable predictor A − K C — and an entry that reports the method's own error are that
// variant's failure (ident.ok false, counted in the bias rows' dropped_failed), as in the runner.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "doe/campaign_result.h"
#include "doe/identification_method.h"

namespace vodoe::doe {

// A simulated flight as its flight file stores it: labels, the identification series, the truth.
struct FlightWithTruth {
  std::string name;            // "c0-r3" (FlightName)
  int campaign = 0, run = 0, design_point = 0, replicate = 0;  // README, "Files and indices"
  std::string status;          // sim::FlightStatusName
  double rate_hz = 0.0;        // the VO rate
  Eigen::MatrixXd vo_position, true_position, vo_error;  // T × 3: u (either input) and y
  StateSpaceTruth truth;       // as doe::StateSpaceTruthOf gives it for the generator
};

// One model of MODELS.json: a flight's identification by one method from one input.
struct OfflineModel {
  std::string flight, method, input;      // "c0-r3", "mine", "vo_position" | "true_position"
  std::optional<IdentifiedModel> model;   // empty: the method reported `error` instead
  std::string error;
  std::string where;                      // its place, for messages: "'models.json', models[4]"
};

// A method × input of the scored flights, in the order their models first appear.
struct ModelVariant {
  std::string method, input;
  bool operator==(const ModelVariant&) const = default;
};

struct ModelScoringOptions {
  // The order every model must have (CheckIdentifiedModel); 0: any.
  int order = 0;
  // analysis.ident.feedthrough: false requires D empty or 0, as the runner does.
  bool feedthrough = false;
};

// The variants of `models`, in order of first appearance. Throws std::invalid_argument naming
// the entry for an input that is not vo_position or true_position.
std::vector<ModelVariant> ModelVariantsOf(const std::vector<OfflineModel>& models);

// Per flight named in `models`, the model of each variant (null where MODELS.json has none).
// Throws std::invalid_argument naming both entries when a flight has two models of one variant.
std::map<std::string, std::vector<const OfflineModel*>> ModelsByFlight(const std::vector<OfflineModel>& models,
                                                                        const std::vector<ModelVariant>& variants);

// The flight's result with one IdentVariant per variant (a variant without a model: failed, "no
// model in MODELS.json"), ident the first; no Allan analysis (noise truth_known false). Throws
// std::invalid_argument for bad models (see above).
FlightResult ScoreFlightModels(const FlightWithTruth& flight, const std::vector<const OfflineModel*>& models,
                               const std::vector<ModelVariant>& variants, const ModelScoringOptions& options);

}  // namespace vodoe::doe
