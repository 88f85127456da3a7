// The flight paths that the replicates of a design point share under `flight.reuse: cell`
// (doe/scenario_sections.h, FlightReuseSettings): each path is flown once, by the first thread
// that needs it, and handed to every replicate of its block, which then draws its own VO error
// on it (sim::DrawVoError) from its own stream key.
//
//   SharedFlightPaths paths(scenario.simulation.flight, scenario.simulation.reuse);
//   std::shared_ptr<const sim::FlightRecord> path = paths.PathOf(spec);   // spec of any replicate
//   sim::FlightRecord record = *path;
//   sim::DrawVoError(record, spec, scenario.simulation.flight);
//
// With flight.cells (per-cell flight settings, doe/scenario_sections.h) a path is also keyed by the
// entry that sets its flight (−1: the flight section): a cell with other settings never reuses
// another's path, whatever the design point numbers.
// A path is a pure function of (scenario, seed, design point, flight settings, base replicate ρ₀ =
// ReuseBase), so
// which thread flies it, and whether an evicted path is flown again, changes nothing: results
// stay bit-identical for any thread count, shard split or resume. Memory: one path (the VO-rate
// truth, reference and yaw of a flight, ~140 kB for a thesis flight) per design point and block
// in use; the paths of a design point two blocks behind the newest one asked for are dropped.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <tuple>
#include <utility>

#include "doe/scenario_sections.h"
#include "sim/flight_simulator.h"

namespace vodoe::doe {

// The stream replicate whose flight path replicate ρ uses: ρ − ρ mod block (0 for block 0).
std::uint32_t ReuseBase(const FlightReuseSettings& settings, std::uint32_t replicate);

class SharedFlightPaths {
 public:
  // `options` as the flights fly them (record_mocap is turned off: a shared path keeps no
  // motion-capture series).
  SharedFlightPaths(const sim::FlightOptions& options, const FlightReuseSettings& settings);

  // The path of the flight of spec.key.design_point at stream replicate ReuseBase(spec.key.replicate):
  // the same spec with that replicate, flown without its VO error (sim::SimulateFlightPath).
  // Thread-safe; concurrent callers for one path wait for the one that flies it. Throws what
  // sim::SimulateFlightPath throws (to every caller of that path).
  std::shared_ptr<const sim::FlightRecord> PathOf(const sim::FlightSpec& spec);
  // The same, flown with `options` (record_mocap turned off), the flight settings of flight.cells
  // entry `settings` (CellFlightIndex; −1: those given to the constructor).
  std::shared_ptr<const sim::FlightRecord> PathOf(const sim::FlightSpec& spec, const sim::FlightOptions& options,
                                                  int settings);

  // Paths flown so far (for tests and the bench).
  long long Flown() const;

 private:
  struct Entry {
    std::once_flag once;
    std::shared_ptr<const sim::FlightRecord> path;
  };
  sim::FlightOptions options_;
  FlightReuseSettings settings_;
  mutable std::mutex mutex_;
  std::map<std::tuple<std::uint32_t, int, std::uint32_t>, std::shared_ptr<Entry>> entries_;  // (design point, settings, ρ₀)
  long long flown_ = 0;
};

}  // namespace vodoe::doe
