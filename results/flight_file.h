// Files of simulated flights (`vodoe simulate --out`): one flight, or N Monte Carlo replicates of
// one run, as CSV (one row per VO sample) or HDF5 (the VO table, the motion-capture series at its
// own rate, and the true generator parameters, so users can validate their own identification
// code against known truth). HDF5 is written with the C API in a layout h5py and MATLAB
// h5read read directly: row-major datasets, UTF-8 variable-length strings.
//
//   WriteFlightFile("flight.h5", records, {.scenario_name = "thesis", .run = 3, .campaigns = {0, 1}});
//
// Indices (README, "Files and indices"): run is the run sheet's 1-based number (`vodoe design`,
// `--run K`); design_point, replicate (of the cell in the design), campaign (the Monte Carlo
// replicate: flight c of `vodoe simulate --run K` is the flight `vodoe run` flies as campaign c,
// run K) and stream_replicate (the Philox key) are 0-based, as in the results file.
// HDF5 layout (per flight, the group of its campaign C, zero-padded: "campaign_0000"; in a file of
// every run of the design, `vodoe simulate --all-runs`, the group of campaign C and run K:
// "campaign_0000_run_0003"):
//   /                         attrs format="vodoe-flight", version=2, scenario, scenario_text, seed,
//                             runs ("one" | "all"), run, design_point, replicate (of the file's one
//                             run; 0, -1, -1 in a file of every run), flights (the count)
//   /campaign_C               attrs flight ("c0-r3", doe::FlightName: the name vodoe run's results
//                             and `vodoe score`'s MODELS.json give it), campaign, run, design_point,
//                             replicate, stream_replicate, cell,
//                             status, status_message, duration, planned_duration, tracking_rms,
//                             tracking_peak, yaw_following_peak_error, height, tav, yaw_following
//   /campaign_C/vo/           attr rate (Hz); t (N), reference, truth, position, error, error_noise,
//                             error_state_space, error_physical (N × 3), yaw (N)
//   /campaign_C/mocap/        attr rate (Hz); t (M), position (M × 3), attitude (M × 4, w x y z)
//   /campaign_C/generator/    noise_coefficients (3 × 5: axes x y z × N K T_B Q_B R), attrs
//                             rate, components, seed; policy_adjustments (strings);
//                             state_space/ A B C K innovation_covariance (3 × 3), attrs tav,
//                             used, input (the generator's: vo_position | true_position);
//                             state_space/seen_from_vo_position/, seen_from_true_position/ A B C K
//                             innovation_covariance: the true innovation model from that
//                             identification input (Σe is the generator's), and K_min_phase,
//                             innovation_covariance_min_phase: its minimum-phase form (the noise
//                             a fitted predictor can reach; the same where A − K C is stable);
//                             physical attrs distance_drift, yaw_drift, depth_coefficient
// Every dataset has an attribute units, and frame where it holds positions or per-axis values
// (results/dataset_units.h: "m", "s", "rad", "m^2", "1", frame "world" or "body->world").
// CSV columns: campaign (0-based, as the HDF5 groups), t, ref_x, ref_y, ref_z, true_x, true_y,
// true_z, yaw, vo_x, vo_y, vo_z, err_x, err_y, err_z (err = vo − true at the VO time), full
// precision; the truth and the indices go beside it in F.truth.json (results/flight_truth.h).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sim/flight_simulator.h"

namespace vodoe::results {

// What the records do not say themselves: where they come from and how they are labelled.
struct FlightFileInfo {
  std::string scenario_name;
  std::string scenario_text;  // stored in the HDF5 root for provenance (may be empty)
  int run = 0;                // 1-based run of the run sheet
  int replicate = 0;          // 0-based replicate of the run's design point in the design
  std::vector<int> campaigns; // 0-based campaign of each record (one per record)
  double mocap_rate_hz = 0.0; // the motion capture's sample rate (flight.mocap.rate)
  double vo_rate_hz = 0.0;    // the VO's sample rate (flight.vo.rate)
};

// Each throws std::invalid_argument when info.campaigns does not hold one campaign per record,
// std::runtime_error naming the path when the file cannot be written.
void WriteFlightCsv(const std::string& path, const std::vector<sim::FlightRecord>& flights, const FlightFileInfo& info);
void WriteFlightHdf5(const std::string& path, const std::vector<sim::FlightRecord>& flights,
                     const FlightFileInfo& info);
// The HDF5 group of a flight of campaign C: "campaign_0000" (zero-padded to four digits, more when needed).
std::string FlightGroupName(int campaign);
// By extension: .csv, or .h5/.hdf5; anything else is a std::invalid_argument naming the path.
void WriteFlightFile(const std::string& path, const std::vector<sim::FlightRecord>& flights,
                     const FlightFileInfo& info);

// The labels of one flight of a file (README, "Files and indices").
struct FlightFileEntry {
  int campaign = 0;   // 0-based
  int run = 0;        // 1-based run of the run sheet
  int replicate = 0;  // 0-based replicate of the run's design point in the design
};

// An HDF5 flight file built flight by flight in memory, then written in one checked write
// (results/hdf5_file_image.h): what `vodoe simulate --all-runs` uses, so that each record can be
// freed once it is in the file (the file's image is held once, not the records beside it).
// With `all_runs`, groups are named FlightGroupName(campaign, run) and the root's run is 0.
//   FlightHdf5Builder file(info, /*all_runs=*/true);
//   file.Add(record, {.campaign = 0, .run = 3, .replicate = 0});
//   file.Write("flights.h5");
class FlightHdf5Builder {
 public:
  // info.campaigns is not read (each Add says its flight's); throws std::runtime_error when HDF5 fails.
  FlightHdf5Builder(const FlightFileInfo& info, bool all_runs);
  ~FlightHdf5Builder();
  FlightHdf5Builder(const FlightHdf5Builder&) = delete;
  FlightHdf5Builder& operator=(const FlightHdf5Builder&) = delete;
  void Add(const sim::FlightRecord& record, const FlightFileEntry& entry);
  // The file at `path` directly (created exclusively: PreparePartialPath first), or through
  // `path`.partial and a rename (Write); std::runtime_error naming the path on failure.
  void WriteTo(const std::string& path);
  void Write(const std::string& path);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// The group of campaign C and run K in a file of every run: "campaign_0000_run_0003".
std::string FlightGroupName(int campaign, int run);

// A numeric dataset read back (row-major values and dimensions), for tests and tools.
struct Hdf5Dataset {
  std::vector<unsigned long long> dims;
  std::vector<double> values;
};
Hdf5Dataset ReadHdf5Dataset(const std::string& path, const std::string& dataset);
// A string attribute of a group or dataset (e.g. "/campaign_0000", "status").
std::string ReadHdf5StringAttribute(const std::string& path, const std::string& object, const std::string& name);

}  // namespace vodoe::results
