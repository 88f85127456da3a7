// The reader of HDF5 flight files (results/flight_file.h, `vodoe simulate --out F.h5`, one run or
// every run with --all-runs): per flight its labels, the identification series — u = the VO
// position or the true position at the VO times, y = the VO error — and the generator's
// state-space truth, what `vodoe score` compares offline models with. One flight is read at a
// time, so a file of thousands of flights is scored in the memory of one.
//
//   FlightFileReader file("flights.h5");
//   for (const std::string& name : file.Flights()) {
//     doe::FlightWithTruth f = file.Read(name);   // f.vo_error: T × 3, f.truth.A …
//   }
//
// The truth is doe::StateSpaceTruthOf's for the generator the file records (its matrices,
// generator input and components: `alone` when the state-space component is the whole error),
// with the minimum-phase form computed again (doe::SetMinimumPhaseTruth) as the runner does.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "doe/offline_model_scoring.h"

namespace vodoe::results {

class FlightFileReader {
 public:
  // Throws std::runtime_error naming the path for a file that cannot be opened or is not a
  // vodoe flight file (attribute format "vodoe-flight"), or whose flights' names repeat.
  explicit FlightFileReader(const std::string& path);
  // The flights' names ("c0-r3"), in the file's group order.
  const std::vector<std::string>& Flights() const { return names_; }
  bool Has(const std::string& flight) const { return groups_.count(flight) != 0; }
  // Throws std::runtime_error naming the path and the group for a flight the file does not hold,
  // a dataset missing or of the wrong shape, or one that fails its checksum.
  doe::FlightWithTruth Read(const std::string& flight) const;

 private:
  std::string path_;
  std::vector<std::string> names_;
  std::map<std::string, std::string> groups_;  // flight name → group
};

}  // namespace vodoe::results
