// Files of simulated flights (`vodoe simulate --out`): one flight, or N replicates of one run,
// as CSV (one row per VO sample) or HDF5 (the VO table, the motion-capture series at its own
// rate, and the true generator parameters, so users can validate their own identification
// code against known truth). HDF5 is written with the C API in a layout h5py and MATLAB
// h5read read directly: row-major datasets, UTF-8 variable-length strings.
//
//   WriteFlightFile("flight.h5", records, {.scenario_name = "thesis", .run = 3});
//
// HDF5 layout (per replicate R, 1-based and zero-padded: "replicate_0001"):
//   /                         attrs format="vodoe-flight", version=1, scenario, run, seed, replicates
//   /replicate_R              attrs cell, design_point, replicate, status, status_message,
//                             duration, planned_duration, tracking_rms, tracking_peak,
//                             yaw_following_peak_error, height, tav, yaw_following
//   /replicate_R/vo/          t (N), reference, truth, position, error, error_noise,
//                             error_state_space, error_physical (N × 3), yaw (N)
//   /replicate_R/mocap/       t (M), position (M × 3), attitude (M × 4, w x y z); attr rate
//   /replicate_R/generator/   noise_coefficients (3 × 5: axes x y z × N K T_B Q_B R), attrs
//                             rate, components, seed; policy_adjustments (strings);
//                             state_space/ A B C K innovation_covariance (3 × 3), attrs tav,
//                             used, input (the generator's: vo_position | true_position);
//                             state_space/seen_from_vo_position/, seen_from_true_position/ A B C K:
//                             the true innovation model from that identification input;
//                             physical attrs distance_drift, yaw_drift, depth_coefficient
// CSV columns: replicate (1-based), t, ref_x, ref_y, ref_z, true_x, true_y, true_z, yaw, vo_x, vo_y, vo_z,
// err_x, err_y, err_z (err = vo − true at the VO time), full precision.
#pragma once

#include <string>
#include <vector>

#include "sim/flight_simulator.h"

namespace vodoe::results {

struct FlightFileInfo {
  std::string scenario_name;
  std::string scenario_text;  // stored in the HDF5 root for provenance (may be empty)
  int run = 0;                // 1-based run of the design
};

void WriteFlightCsv(const std::string& path, const std::vector<sim::FlightRecord>& flights);
void WriteFlightHdf5(const std::string& path, const std::vector<sim::FlightRecord>& flights,
                     const FlightFileInfo& info);
// By extension: .csv, or .h5/.hdf5; anything else is a std::invalid_argument naming the path.
void WriteFlightFile(const std::string& path, const std::vector<sim::FlightRecord>& flights,
                     const FlightFileInfo& info);

// A numeric dataset read back (row-major values and dimensions), for tests and tools.
struct Hdf5Dataset {
  std::vector<unsigned long long> dims;
  std::vector<double> values;
};
Hdf5Dataset ReadHdf5Dataset(const std::string& path, const std::string& dataset);
// A string attribute of a group or dataset (e.g. "/replicate_0000", "status").
std::string ReadHdf5StringAttribute(const std::string& path, const std::string& object, const std::string& name);

}  // namespace vodoe::results
