// The simulation sections of a scenario — `flight:` (vehicle, arena, trajectory, controller,
// sensors, disturbances, and which factors feed the height, TAV and yaw following) and
// `error_model:` (which VO error parts are summed, the noise-coefficient models and their
// non-positive policy, the state-space model, the physical model) — parsed into the option
// structs of sim/ with strict checks: unknown keys and wrong types are errors naming
// file:line:column and the key.
//
//   flight:
//     factors: {height: height, tav: tav, yaw_following: yf, yaw_following_on: "yes"}
//     trajectory: {circle_radius: 1.0, laps: 2, hover_time: 3}
//     vo: {rate: 15, jitter: 0}
//   error_model:
//     components: [noise]                 # any of noise, state_space, spectral, physical: their sum
//     noise: {source: thesis, non_positive_policy: thesis}
//     spectral:                           # the PSD model `vodoe fit` writes (sim/vo_error/spectral_error.h)
//       cells:                            # one per logged condition; levels: the factors it applies to
//         - {levels: {sequence: MH_04}, frequencies: [...], psd: {x: [...], y: [...], z: [...]},
//            flight_to_flight: {frequencies: [0.01, 0.3, 7.4], sd: {x: [...], y: [...], z: [...]}},
//            logged: {flights: 5, duration: 67.4, rate: 20}}
//
// Every key and its default is listed in scenarios/thesis.yaml. Without a `noise:` policy a
// model that evaluates to a non-positive value is an error naming the cell.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "sim/flight_simulator.h"
#include "sim/vo_error/coefficient_model.h"
#include "sim/vo_error/physical_error.h"
#include "sim/vo_error/spectral_error.h"
#include "sim/vo_error/state_space_error.h"

namespace vodoe::doe {

class YamlReader;

// Which scenario factor drives which simulator input; an empty name (or a factor that the
// scenario does not have) means the fixed value is used for every run.
struct FlightFactorNames {
  std::string height = "height";
  std::string tav = "tav";
  std::string yaw_following = "yf";
  std::string yaw_following_on = "yes";  // the level label that means "on" (qualitative factor)
  double fixed_height = 1.0;             // m, when no factor sets it
  double fixed_tav = 0.2;                // rad/s
  bool fixed_yaw_following = false;
};

// Noise coefficients given directly for one design point (error_model.noise.source: cells).
struct CellNoiseCoefficients {
  int design_point = 0;
  sim::AxisNoiseCoefficients coefficients{};
};

// One cell of error_model.spectral: the factor levels it applies to (a run matches when every
// factor named has the level given; no levels: every run) and its PSD model. `logged` is what it
// was fitted to (flights, median duration in s, median rate in Hz), for the reader and vodoe check.
struct SpectralCell {
  std::map<std::string, std::string> levels;
  sim::SpectralErrorModel model;
  int logged_flights = 0;
  double logged_duration = 0.0, logged_rate = 0.0;
};

struct ErrorModelSection {
  bool use_noise = true;
  bool use_state_space = false;
  bool use_physical = false;
  bool use_spectral = false;
  std::vector<SpectralCell> spectral_cells;
  enum class NoiseSource { kThesis, kModels, kCells };
  NoiseSource noise_source = NoiseSource::kThesis;
  sim::NoiseModelSet noise_models;  // thesis models unless `models:` is given
  std::vector<CellNoiseCoefficients> cells;
  sim::NonPositivePolicy policy = sim::NonPositivePolicy::kError;
  sim::StateSpaceErrorModel state_space;  // thesis eq. 4.71–4.74 unless `matrices` given
  bool state_space_input_is_truth = false;
  sim::PhysicalErrorOptions physical;
};

// Whether the replicates of a design point share their flight (flight.reuse, flight.reuse_block).
// With kCell the flight of stream replicate ρ of a design point (ρ = campaign · stride + the
// cell's replicate, doe/campaign_runner.h) is the flight of the first stream replicate of its
// block, ρ₀ = ρ − ρ mod block (ρ₀ = 0 for block 0), flown once; each replicate draws its own VO
// error on it from its own stream key. The VO error generator of the noise component does not
// read the trajectory, so every noise-term result is the same as without reuse; the
// identification's input (the VO position) then differs only by the error, so its statistics
// are conditional on ⌈replicates / block⌉ flights per design point (bench/RESULTS.md, issue 12).
enum class FlightReuse { kNone, kCell };
const char* FlightReuseName(FlightReuse r);  // "none" / "cell"

struct FlightReuseSettings {
  FlightReuse mode = FlightReuse::kNone;
  // Consecutive stream replicates of a design point that share one flight under kCell; 0 = one
  // flight per design point for the whole run. Smaller blocks fly more (one flight costs about
  // as much as six analyses) and condition less on one trajectory.
  int block = 100;
};

// One entry of `flight.cells`: the flight settings of every design cell whose levels match all the
// listed (factor, level) pairs — the scenario's flight section with the entry's own keys over it:
//   flight:
//     trajectory: {laps: 2}
//     cells:
//       - {levels: {tav: 0.6}, trajectory: {laps: 6}}   # 6 laps at TAV 0.6, 2 elsewhere
// The last entry that matches a cell gives its settings (as design.replicates.cells), the cells no
// entry matches fly the flight section. An entry may set what a flight is (trajectory, vehicle,
// controller, estimator, arena, disturbance, physics_rate, thrust_margin), not how the campaign
// flies (factors, reuse, reuse_block, record_mocap) nor the sensor rates (vo, mocap: the results
// file holds one of each). doe/flight_setup.h FlightOptionsOf
// gives a run's settings; run, power, plan, sweep and the search fly every run with them, and a
// shared path under flight.reuse is keyed by the entry too (doe/flight_reuse.h).
struct CellFlightSettings {
  std::vector<std::pair<int, int>> levels;  // (factor index, level index), as in the scenario's factors
  sim::FlightOptions flight;
};

struct SimulationSections {
  SimulationSections();
  sim::FlightOptions flight;
  std::vector<CellFlightSettings> cell_flights;  // flight.cells, in order
  FlightReuseSettings reuse;
  FlightFactorNames factors;
  ErrorModelSection error_model;
};

// Reads the `flight` and `error_model` keys of the scenario root (if present) into `sections`;
// flight.cells is read by ParseCellFlight once the factors are known (doe/scenario.cc).
void ParseSimulationSections(const YamlReader& root, SimulationSections& sections);

// The flight settings of one flight.cells entry (every key but `levels`) read over `flight`, the
// flight section's: unknown keys, keys an entry cannot set and bad values fail at their key.
sim::FlightOptions ParseCellFlight(const YamlReader& entry, const sim::FlightOptions& flight);

}  // namespace vodoe::doe
