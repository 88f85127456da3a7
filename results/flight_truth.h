// The truth the generator used for simulated flights, for users who validate their own
// identification or noise-fitting code (`vodoe simulate --out F.csv` writes it beside the CSV as
// F.truth.json; the HDF5 flight file holds the same under /replicate_R/generator): per replicate
// the noise coefficients (3 axes × N, K, T_B, Q_B, R), and when the state-space component is used
// the matrices at the flight's TAV, Σe, the generator's input and the true innovation model seen
// from either identification input (doe::TrueModelForInput: u = VO position or true position).
//
//   nlohmann::json truth = FlightTruthJson(records);   // [{"replicate": 1, …}, …]
//   WriteFlightTruthSidecar("flight.csv", records);      // flight.truth.json
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/flight_simulator.h"

namespace vodoe::results {

// {"replicates": [{"replicate" (1-based), "design_point", "tav", "components", "noise_coefficients":
// {"axes": ["x","y","z"], "terms": ["N","K","T_B","Q_B","R"], "values": 3 × 5},
// "state_space": {"used", "alone", "generator_input", "A", "B", "C", "K", "innovation_covariance",
// "seen_from": {"vo_position": {"A","B","C","K"}, "true_position": {…}}}}]}; matrices as arrays of rows.
nlohmann::json FlightTruthJson(const std::vector<sim::FlightRecord>& flights);

// The sidecar path of a CSV flight file: "F.csv" → "F.truth.json".
std::string TruthSidecarPath(const std::string& csv_path);
// Writes FlightTruthJson to TruthSidecarPath(csv_path); throws std::runtime_error naming the path.
void WriteFlightTruthSidecar(const std::string& csv_path, const std::vector<sim::FlightRecord>& flights);

}  // namespace vodoe::results
