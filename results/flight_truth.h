// The truth the generator used for simulated flights, for users who validate their own
// identification or noise-fitting code (`vodoe simulate --out F.csv` writes it beside the CSV as
// F.truth.json; the HDF5 flight file holds the same under /replicate_R/generator): per replicate
// the noise coefficients (3 axes × N, K, T_B, Q_B, R), and when the state-space component is used
// the matrices at the flight's TAV, Σe, the generator's input and the true innovation model seen
// from either identification input (doe::TrueModelForInput: u = VO position or true position),
// each with its Σe; and what the flights are: scenario, seed, and per flight its campaign, run,
// design point and replicate, labelled as in the HDF5 flight file and the results file (run
// 1-based, the rest 0-based: README, "Files and indices").
//
//   nlohmann::json truth = FlightTruthJson(records, info);   // {"scenario": …, "flights": [{"campaign": 0, …}, …]}
//   WriteFlightTruthSidecar("flight.csv", records, info);      // flight.truth.json
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "results/flight_file.h"
#include "sim/flight_simulator.h"

namespace vodoe::results {

// {"format": "vodoe-flight-truth", "version": 2, "scenario", "seed", "run", "design_point",
// "replicate", "units": {…: the unit of each quantity below}, "flights": [{"campaign", "run",
// "design_point", "replicate", "stream_replicate", "cell", "tav", "rate" (Hz), "components",
// "noise_coefficients": {"axes": ["x","y","z"], "terms": ["N","K","T_B","Q_B","R"], "units",
// "values": 3 × 5}, "state_space": {"used", "alone", "generator_input", "A", "B", "C", "K",
// "innovation_covariance", "K_min_phase", "innovation_covariance_min_phase" (the minimum-phase
// form of the same noise, the K and Σe a fitted predictor can reach), "seen_from": {"vo_position":
// {"A","B","C","K","innovation_covariance","K_min_phase","innovation_covariance_min_phase"},
// "true_position": {…}}}}]}; matrices as arrays of rows. Throws std::invalid_argument when
// info.campaigns does not hold one campaign per record.
nlohmann::json FlightTruthJson(const std::vector<sim::FlightRecord>& flights, const FlightFileInfo& info);

// The sidecar path of a CSV flight file: "F.csv" → "F.truth.json".
std::string TruthSidecarPath(const std::string& csv_path);
// Writes FlightTruthJson to TruthSidecarPath(csv_path); throws std::runtime_error naming the path.
void WriteFlightTruthSidecar(const std::string& csv_path, const std::vector<sim::FlightRecord>& flights,
                             const FlightFileInfo& info);

}  // namespace vodoe::results
