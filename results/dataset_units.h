// The units and frame of every dataset vodoe writes into an HDF5 file — the results file of
// `vodoe run` (results/campaign_store.h) and the flight file of `vodoe simulate`
// (results/flight_file.h) — as one schema, so that each dataset's `units` attribute (and `frame`
// where it holds a position or a per-axis quantity) is written from one place and documented in
// one place (README, "Files and indices").
//
//   std::optional<DatasetUnits> u = CampaignDatasetUnits("/flights/noise/fit", factors);
//   u->units;   // "m s^0.5,m s^-0.5,s,m^2 s^-1,m s^-1": one per term (the last dimension)
//   u->frame;   // "world"
//
// Unit strings: SI symbols with powers written ^ ("m^2 s^-1"); "1" for a dimensionless number
// (counts, flags, indices, ratios, the matrices of the innovation models between positions in m);
// "n/a" for text; "rad/s", "deg", "%" as written. When the last dimension of a dataset mixes
// quantities (the noise terms N, K, T_B, Q_B, R; the factors of a run) `units` is a
// comma-separated list with one entry per element of that dimension, in its order. ANOVA sums of
// squares are in "response^2": the square of the unit of the response they decompose.
// Frame "world": x, y horizontal, z up, origin at the vehicle's rest position at take-off — the
// frame of the reference, the truth, the motion capture and the VO (the thesis' one room frame);
// "body->world" for an attitude quaternion (w, x, y, z) that turns body vectors into world vectors.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace vodoe::results {

struct DatasetUnits {
  std::string units;
  std::string frame;  // empty: not a position or per-axis quantity
};

// The units of the dataset at `path` (absolute, e.g. "/flights/ident_variants/po-moesp.vo_position/K")
// of a results file whose design has these factors (names and units, in order; a factor without
// a unit is "1"). nullopt for a path the schema does not know — a dataset added to the store
// without its units, which tests/results/dataset_units_test.cc and
// tests/cli/file_conventions_check.py fail on.
std::optional<DatasetUnits> CampaignDatasetUnits(const std::string& path, const std::vector<std::string>& factor_names,
                                                 const std::vector<std::string>& factor_units);

// The units of a dataset of a `vodoe simulate` flight file, by its path below the replicate's
// group ("vo/position", "generator/state_space/seen_from_vo_position/K"); nullopt when unknown.
std::optional<DatasetUnits> FlightFileDatasetUnits(const std::string& relative_path);

// The units of a dataset of an external identification method's input file
// (results/external_ident_method.h) by its name ("u", "y", "t", "true_position", "rate", "order",
// "level_values"); the series' own units for u and y, `level_units` (one per
// factor, "1" for none) for the level values. nullopt when unknown.
std::optional<DatasetUnits> IdentInputDatasetUnits(const std::string& name, const std::string& u_units,
                                                   const std::string& y_units,
                                                   const std::vector<std::string>& level_units);

// The noise terms N, K, T_B, Q_B, R of the Allan fit of a position error in m (thesis eq. 2.19):
// σ²(τ) = N²/τ, K²τ/3, (Q_B T_B² / τ)[…], R²τ²/2, so N in m s^0.5, K in m s^-0.5, T_B in s, Q_B in
// m^2 s^-1 (the stationary variance Q_B T_B / 2 is in m²), R in m s^-1.
inline constexpr const char* kNoiseTermUnits = "m s^0.5,m s^-0.5,s,m^2 s^-1,m s^-1";
inline constexpr const char* kWorldFrame = "world";

}  // namespace vodoe::results
