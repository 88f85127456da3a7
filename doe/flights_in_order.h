// Flights flown in parallel and handed on in a fixed order: a batch of units at a time over the
// threads, then each record to the caller on the calling thread, in the order of `units`, and
// freed — so that whatever the caller writes (`vodoe simulate --all-runs`'s flight file, `vodoe run
// --keep-series`'s series) is the same on any thread count and holds one batch of records at most.
//
//   FlyInOrder(design, units, threads, [&](const FlightUnit& u) { return FlyUnit(scenario, design, u); },
//              [&](const FlightUnit& u, const sim::FlightRecord& r) { file.Add(r, …); });
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "doe/campaign_runner.h"
#include "doe/design.h"
#include "sim/flight_simulator.h"

namespace vodoe::doe {

// The units flown at once on `threads` (≤ 0: the OpenMP default): the most records FlyInOrder holds.
std::size_t FlyInOrderBatch(int threads);

// `fly` is called from several threads at once (one unit each); `on_record` serially, in order.
// A unit whose `fly` throws stops the flights after its batch and is rethrown as a
// std::runtime_error "Run K of campaign C: <why>" before any later record is handed on.
// threads ≤ 0: the OpenMP default.
void FlyInOrder(const Design& design, const std::vector<FlightUnit>& units, int threads,
                const std::function<sim::FlightRecord(const FlightUnit&)>& fly,
                const std::function<void(const FlightUnit&, const sim::FlightRecord&)>& on_record);

}  // namespace vodoe::doe
